# The fuzzy-arithmetical study of the controllers (Figures 5 and 9, and the rod-length
# mismatch): pendulum_fuzzy.
# Included from examples/pendulum/CMakeLists.txt.
add_executable(pendulum_fuzzy pendulum_fuzzy.cpp)
target_link_libraries(pendulum_fuzzy PRIVATE pendulum_controllers pendulum_programs ampc::fuzzy
                                             ampc_warnings)
add_dependencies(ampc_demo pendulum_fuzzy)

# A short study (all three studies, m = 2, 1 s per run) must run through and write its CSV
# files.
add_test(NAME pendulum_fuzzy_short
         COMMAND pendulum_fuzzy --study all --levels 2 --duration 1
                 --out ${CMAKE_CURRENT_BINARY_DIR}/fuzzy_short)
set_tests_properties(pendulum_fuzzy_short PROPERTIES TIMEOUT 300)
# Wrong arguments exit 2 with the usage and the accepted range, an unwritable --out exits 1
# before any simulation (check_arguments.cmake).
add_test(NAME pendulum_fuzzy_arguments
         COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:pendulum_fuzzy> -DNAME=pendulum_fuzzy
                 -DVERSION=${PROJECT_VERSION}
                 "-DBAD_ARGUMENTS=--levels,5;--study,circle;--study,pulse,--levels,0;--study,pulse,--levels,2.5;--study,pulse,--threads,-1;--study,pulse,--controller,pid;--study,pulse,--duration,0;--study,pulse,--frobnicate,1;--study,pulse,--levels;--study,mismatch,--levels,0;--study,pulse,stray"
                 "-DBAD_MESSAGES=--levels,5|--study is required;--study,pulse,--frobnicate,1|unknown option --frobnicate;--study,pulse,stray|unexpected positional argument 'stray';--study,pulse,--levels,2.5|--levels must be an integer in [1, 100], got 2.5;--study,pulse,--threads,-1|--threads must be an integer in [0, 1024], got -1;--study,pulse,--duration,nan|--duration must be in [0.01, 3600], got nan;--study,pulse,--duration,0|--duration must be in [0.01, 3600], got 0"
                 "-DHELP_TEXTS=an integer in [1, 100];an integer in [0, 1024];in [0.01, 3600]"
                 -DOUT_ARGUMENTS=--study,pulse -DLONG_ARGUMENTS=--study,all,--levels,50
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_arguments.cmake)
# All three studies with m = 5 levels (Figures 5 and 9, the mismatch) are what the demo
# workflow shows.
add_test(NAME pendulum_fuzzy
         COMMAND pendulum_fuzzy --study all --levels 5
                 --out ${CMAKE_CURRENT_BINARY_DIR}/fuzzy_results)
set_tests_properties(pendulum_fuzzy PROPERTIES LABELS demo TIMEOUT 600)
