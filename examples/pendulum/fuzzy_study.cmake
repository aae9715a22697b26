# The fuzzy-arithmetical study of the three controllers (Figures 5 and 9): pendulum_fuzzy.
# Included from examples/pendulum/CMakeLists.txt. The same file is the `cmake -P` script of the
# argument test (PENDULUM_FUZZY set): wrong arguments must exit 2 with the usage text, an
# unwritable --out must exit 1 with a message.
if(CMAKE_SCRIPT_MODE_FILE)
  set(bad_arguments
      "--levels,5"  # no --study
      "--study,circle"
      "--study,pulse,--levels,0"
      "--study,pulse,--levels,2.5"
      "--study,pulse,--threads,-1"
      "--study,pulse,--controller,pid"
      "--study,pulse,--duration,0"
      "--study,pulse,--frobnicate,1"
      "--study,pulse,--levels")
  foreach(arguments IN LISTS bad_arguments)
    string(REPLACE "," ";" arguments "${arguments}")
    execute_process(COMMAND ${PENDULUM_FUZZY} ${arguments} RESULT_VARIABLE code
                    OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT code EQUAL 2 OR NOT err MATCHES "usage: pendulum_fuzzy")
      message(FATAL_ERROR "pendulum_fuzzy ${arguments}: exit ${code}, expected 2 and the usage; "
                          "stderr: ${err}")
    endif()
  endforeach()
  # An --out below a regular file cannot be created.
  file(WRITE ${WORK_DIR}/not_a_directory "")
  execute_process(COMMAND ${PENDULUM_FUZZY} --study pulse --out ${WORK_DIR}/not_a_directory/out
                  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL 1 OR NOT err MATCHES "cannot create the output directory")
    message(FATAL_ERROR "unwritable --out: exit ${code}, stderr: ${err}")
  endif()
  return()
endif()

add_executable(pendulum_fuzzy pendulum_fuzzy.cpp)
target_link_libraries(pendulum_fuzzy PRIVATE pendulum_example ampc::sim ampc_warnings)
add_dependencies(ampc_demo pendulum_fuzzy)

# A short study (m = 2, 1 s per run) must run through and write its CSV files.
add_test(NAME pendulum_fuzzy_short
         COMMAND pendulum_fuzzy --study all --levels 2 --duration 1
                 --out ${CMAKE_CURRENT_BINARY_DIR}/fuzzy_short)
set_tests_properties(pendulum_fuzzy_short PROPERTIES TIMEOUT 300)
add_test(NAME pendulum_fuzzy_arguments
         COMMAND ${CMAKE_COMMAND} -DPENDULUM_FUZZY=$<TARGET_FILE:pendulum_fuzzy>
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_LIST_FILE})
# Both studies with m = 5 levels (Figures 5 and 9) are what the demo workflow shows.
add_test(NAME pendulum_fuzzy
         COMMAND pendulum_fuzzy --study all --levels 5
                 --out ${CMAKE_CURRENT_BINARY_DIR}/fuzzy_results)
set_tests_properties(pendulum_fuzzy PROPERTIES LABELS demo TIMEOUT 600)
