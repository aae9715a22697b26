# The host side of the embedded target (docs/embedded.md): the program that records the
# firmware's replay input, and a ctest that builds and runs the firmware (the cortex-m4 workflow:
# cross build, QEMU runs) when the Arm toolchain and QEMU are installed, and is skipped otherwise.
# Label embedded: the test preset leaves it out, because CI runs the workflow itself (.ci/run).
add_executable(pendulum_make_replay_data make_replay_data.cpp)
target_link_libraries(pendulum_make_replay_data PRIVATE pendulum_controllers ampc_warnings)

add_test(NAME cortex_m4_firmware
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cortex_m4.cmake)
set_tests_properties(cortex_m4_firmware PROPERTIES TIMEOUT 1200 LABELS embedded
                     SKIP_REGULAR_EXPRESSION "ampc: skipped")
