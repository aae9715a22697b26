# "Bring your own plant" (docs/getting-started.md): a DC motor turning an arm, from its equations
# to LinearMpc and OffsetFreeMpc on the simulated nonlinear plant.
add_executable(own_plant_dc_motor dc_motor.cpp)
set_target_properties(own_plant_dc_motor PROPERTIES OUTPUT_NAME dc_motor)
target_link_libraries(own_plant_dc_motor PRIVATE ampc::sim ampc_warnings)
add_dependencies(ampc_demo own_plant_dc_motor)

# The program checks its own claims (exit 1 if one fails); bad command lines exit 2.
set(own_plant_results ${CMAKE_CURRENT_BINARY_DIR}/own_plant_results)
add_test(NAME example_own_plant COMMAND own_plant_dc_motor --out ${own_plant_results})
set_tests_properties(example_own_plant PROPERTIES TIMEOUT 60 FIXTURES_SETUP own_plant_csv)
add_test(NAME example_own_plant_arguments
         COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:own_plant_dc_motor>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_usage.cmake)
# The plot of what example_own_plant wrote, with the Python that has matplotlib
# (examples/CMakeLists.txt); skipped without one.
if(AMPC_PLOT_PYTHON)
  add_test(NAME example_own_plant_plot
           COMMAND ${AMPC_PLOT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plot_own_plant.py
                   ${own_plant_results})
  set_tests_properties(example_own_plant_plot PROPERTIES FIXTURES_REQUIRED own_plant_csv
                       SKIP_RETURN_CODE 77)
else()
  add_test(NAME example_own_plant_plot COMMAND ${CMAKE_COMMAND} -E echo
           "example_own_plant_plot skipped: no Python 3 with matplotlib (python3-matplotlib)")
  set_tests_properties(example_own_plant_plot PROPERTIES SKIP_REGULAR_EXPRESSION "skipped")
endif()
