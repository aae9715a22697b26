# The fuzzy-arithmetical study of the controllers (Figures 5 and 9, and the rod-length
# mismatch): pendulum_fuzzy.
# Included from examples/pendulum/CMakeLists.txt.
add_executable(pendulum_fuzzy pendulum_fuzzy.cpp)
target_link_libraries(pendulum_fuzzy PRIVATE pendulum_controllers pendulum_programs ampc::fuzzy
                                             ampc_warnings)
add_dependencies(ampc_demo pendulum_fuzzy)
# --executor mpi where MPI is installed (ampc::fuzzy_mpi); without it the option says so.
if(TARGET ampc::fuzzy_mpi)
  target_link_libraries(pendulum_fuzzy PRIVATE ampc::fuzzy_mpi)
  target_compile_definitions(pendulum_fuzzy PRIVATE AMPC_FUZZY_HAVE_MPI)
endif()

# A short study (all three studies, m = 2, 1 s per run) must run through and write its CSV
# files.
add_test(NAME pendulum_fuzzy_short
         COMMAND pendulum_fuzzy --study all --levels 2 --duration 1
                 --out ${CMAKE_CURRENT_BINARY_DIR}/fuzzy_short)
set_tests_properties(pendulum_fuzzy_short PROPERTIES TIMEOUT 300)
# A tiny robustness study (m = 1, three fuzzy parameters, 0.5 s: 9 runs per controller) on
# 2 MPI ranks writes byte for byte what the serial run writes; killed part-way and resumed from
# its checkpoint it writes the same again (check_fuzzy_runs.cmake).
set(ampc_tiny_study --study,robustness,--levels,1,--parameters,3,--duration,0.5)
if(TARGET ampc::fuzzy_mpi)
  set(ampc_mpiexec ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${AMPC_MPIEXEC_TEST_FLAGS}
                   ${MPIEXEC_PREFLAGS})
  string(REPLACE ";" "," ampc_mpiexec "${ampc_mpiexec}")
  add_test(NAME pendulum_fuzzy_mpi
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:pendulum_fuzzy> -DMODE=mpi
                   -DARGUMENTS=${ampc_tiny_study} -DMPIEXEC=${ampc_mpiexec}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/fuzzy_mpi
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_fuzzy_runs.cmake)
else()
  add_test(NAME pendulum_fuzzy_mpi COMMAND sh -c
           "echo 'pendulum_fuzzy_mpi skipped: MPI not found (libopenmpi-dev openmpi-bin)'; exit 77")
  set_tests_properties(pendulum_fuzzy_mpi PROPERTIES SKIP_RETURN_CODE 77)
endif()
set_tests_properties(pendulum_fuzzy_mpi PROPERTIES TIMEOUT 120)
add_test(NAME pendulum_fuzzy_resume
         COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:pendulum_fuzzy> -DMODE=resume
                 -DARGUMENTS=${ampc_tiny_study} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/fuzzy_resume
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_fuzzy_runs.cmake)
set_tests_properties(pendulum_fuzzy_resume PROPERTIES TIMEOUT 120)
# Wrong arguments exit 2 with the usage and the accepted range, an unwritable --out exits 1
# before any simulation (check_arguments.cmake).
add_test(NAME pendulum_fuzzy_arguments
         COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:pendulum_fuzzy> -DNAME=pendulum_fuzzy
                 -DVERSION=${PROJECT_VERSION}
                 "-DBAD_ARGUMENTS=--levels,5;--study,circle;--study,pulse,--levels,0;--study,pulse,--levels,2.5;--study,pulse,--threads,-1;--study,pulse,--controller,pid;--study,pulse,--duration,0;--study,pulse,--frobnicate,1;--study,pulse,--levels;--study,mismatch,--levels,0;--study,pulse,stray;--study,pulse,--executor,gpu;--study,robustness,--parameters,7;--study,robustness,--form,exact;--study,pulse,--checkpoint"
                 "-DBAD_MESSAGES=--levels,5|--study is required;--study,pulse,--frobnicate,1|unknown option --frobnicate;--study,pulse,stray|unexpected positional argument 'stray';--study,pulse,--levels,2.5|--levels must be an integer in [1, 100], got 2.5;--study,pulse,--threads,-1|--threads must be an integer in [0, 1024], got -1;--study,pulse,--duration,nan|--duration must be in [0.01, 3600], got nan;--study,pulse,--duration,0|--duration must be in [0.01, 3600], got 0"
                 "-DHELP_TEXTS=an integer in [1, 100];an integer in [0, 1024];in [0.01, 3600];--executor TEXT:{serial,threads,mpi};--checkpoint FILE;robustness;an integer in [1, 6]"
                 -DOUT_ARGUMENTS=--study,pulse -DLONG_ARGUMENTS=--study,all,--levels,50
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_arguments.cmake)
