# The paper's 3D pendulum: the nonlinear model, the cascade's inner loop, the prediction model
# (headers, used by tests/pendulum and benchmarks/pendulum_*), and the demo program.
add_library(pendulum_example INTERFACE)
target_include_directories(pendulum_example INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(pendulum_example INTERFACE ampc::sim)

# The prediction model (prediction_model.hpp), the controllers in double and float and
# run_closed_loop (controllers.hpp), compiled once: instantiating the MPCs, filters and plant at
# the pendulum's sizes is the costliest compile of the project, and the demo, the fuzzy study,
# tests/pendulum and benchmarks/pendulum_* all need it.
add_library(pendulum_controllers STATIC controllers.cpp controllers_float.cpp prediction_model.cpp)
target_link_libraries(pendulum_controllers PUBLIC pendulum_example PRIVATE ampc_warnings)

# The programs' command lines use CLI11 (why: cli.hpp), only here: the library and the headers
# above do not depend on it.
find_package(CLI11 CONFIG QUIET)
if(NOT TARGET CLI11::CLI11)
  find_path(AMPC_CLI11_INCLUDE_DIR CLI/CLI.hpp DOC "CLI11's include directory")
  if(NOT AMPC_CLI11_INCLUDE_DIR)
    message(FATAL_ERROR
      "ampc: dependency 'CLI11' (the example programs' command lines) was not found.\n"
      "On Debian/Ubuntu install it with:\n"
      "  sudo apt-get install -y libcli11-dev\n"
      "(or configure with -DAMPC_BUILD_EXAMPLES=OFF)")
  endif()
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 INTERFACE ${AMPC_CLI11_INCLUDE_DIR})
endif()

# Without CLI11 the configuration stops with the package to install (as for Eigen and clang,
# tests/CMakeLists.txt): the test hides CLI11's config file and the directory of its header.
get_target_property(ampc_cli11_include_dirs CLI11::CLI11 INTERFACE_INCLUDE_DIRECTORIES)
add_test(NAME configure_without_cli11
         COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR}
                 -B ${CMAKE_CURRENT_BINARY_DIR}/configure_without_cli11
                 -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} -DCMAKE_DISABLE_FIND_PACKAGE_CLI11=ON
                 "-DCMAKE_IGNORE_PATH=${ampc_cli11_include_dirs}")
set_tests_properties(configure_without_cli11 PROPERTIES LABELS install
  PASS_REGULAR_EXPRESSION "sudo apt-get install -y libcli11-dev")

# What the programs share, compiled once: the command line (cli.hpp, the only file that includes
# CLI11, hence PRIVATE) and the output directory, CSV files and progress bar (io.hpp).
add_library(pendulum_programs STATIC cli.cpp io.cpp)
target_link_libraries(pendulum_programs PRIVATE CLI11::CLI11 ampc_warnings)
target_compile_features(pendulum_programs PUBLIC cxx_std_20)
target_include_directories(pendulum_programs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(pendulum_programs PRIVATE AMPC_VERSION="${PROJECT_VERSION}")

# The demo: three scenarios × three controllers, one comparison table, one CSV per run.
add_executable(pendulum_demo pendulum_demo.cpp)
target_link_libraries(pendulum_demo PRIVATE pendulum_controllers pendulum_programs ampc_warnings)
add_dependencies(ampc_demo pendulum_demo)

# What the demo workflow shows (run_demo.cmake): the table on stdout, the fuzzy study, and the
# CSVs and figures in build/<preset>/demo; a build target, so that the table is printed as the
# programs write it rather than inside ctest's log. The workflow's test step checks the files.
set(AMPC_DEMO_DIR ${PROJECT_BINARY_DIR}/demo)
add_custom_target(demo_run
  COMMAND ${CMAKE_COMMAND} -DMODE=run -DDEMO=$<TARGET_FILE:pendulum_demo>
          -DFUZZY=$<TARGET_FILE:pendulum_fuzzy> -DPYTHON=${AMPC_PLOT_PYTHON}
          -DSCRIPTS=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${AMPC_DEMO_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/run_demo.cmake
  VERBATIM)
add_dependencies(demo_run ampc_demo)
add_test(NAME demo_outputs
         COMMAND ${CMAKE_COMMAND} -DMODE=check -DPYTHON=${AMPC_PLOT_PYTHON} -DOUT=${AMPC_DEMO_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_demo.cmake)
set_tests_properties(demo_outputs PROPERTIES LABELS demo)
# Wrong arguments exit 2 with the usage, an unknown option or stray argument is named as such,
# every numeric range is in --help and in the message of a value outside it (NaN and ∞ too), the
# range's ends run (0.2 s), an unwritable --out exits 1 before any simulation
# (check_arguments.cmake).
add_test(NAME pendulum_demo_arguments
         COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:pendulum_demo> -DNAME=pendulum_demo
                 -DVERSION=${PROJECT_VERSION}
                 "-DBAD_ARGUMENTS=--scenario,square;--controller,pid;--duration,0;--duration,-1;--duration,1e9;--pulse-amplitude,nan;--pulse-amplitude,1e300;--added-mass,0;--added-mass,inf;--friction,maybe;--seed,-3;--seed,1.5;--out,;--frobnicate,1;stray;--scenario;--rod-length-error"
                 "-DBAD_MESSAGES=--rod-length-error,0.5|--rod-length-error must be in [-0.3, 0.3], got 0.5;--rod-length-error,-0.31|--rod-length-error must be in [-0.3, 0.3], got -0.31;--rod-length-error,abc|--rod-length-error must be in [-0.3, 0.3], got abc;--rod-length-error,nan|--rod-length-error must be in [-0.3, 0.3], got nan;--rod-length-error,inf|--rod-length-error must be in [-0.3, 0.3], got inf;--frobnicate,1|unknown option --frobnicate;stray|unexpected positional argument 'stray';--duration,100000|--duration must be in (0, 3600], got 100000;--duration,inf|--duration must be in (0, 3600], got inf;--pulse-amplitude,nan|--pulse-amplitude must be in [-100, 100], got nan;--added-mass,0|--added-mass must be in (0, 10], got 0;--seed,1.5|--seed must be an integer in [0, 1.8e+19), got 1.5"
                 "-DHELP_TEXTS=in (0, 3600];in [-100, 100];in (0, 10];in [-0.3, 0.3];an integer in [0, 1.8e+19)"
                 "-DGOOD_ARGUMENTS=--scenario,circle,--controller,mpc,--duration,0.2,--rod-length-error,0.3;--scenario,pulse,--controller,dr,--duration,0.2,--rod-length-error,-0.3"
                 -DOUT_ARGUMENTS=--scenario,circle,--controller,mpc,--duration,0.1
                 -DLONG_ARGUMENTS=--scenario,added-mass,--controller,all,--duration,3600
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_arguments.cmake)

include(${CMAKE_CURRENT_SOURCE_DIR}/fuzzy_study.cmake OPTIONAL)

# The controllers on a Cortex-M4F (docs/embedded.md): the replay-data recorder and the QEMU check.
add_subdirectory(embedded)

# The estimator tuning chosen by a program (docs/pendulum.md, "Estimator tuning"): a training
# set disjoint from the evaluation scenarios, worst-case score against mpc. The ctest (in the test
# preset, ≈ 20 s) fails when EstimatorTuning's defaults are not the program's choice.
add_executable(pendulum_tuning pendulum_tuning.cpp)
target_link_libraries(pendulum_tuning PRIVATE pendulum_controllers pendulum_programs ampc_warnings
                                              Threads::Threads)
add_dependencies(ampc_demo pendulum_tuning)
add_test(NAME pendulum_tuning COMMAND pendulum_tuning --check)
set_tests_properties(pendulum_tuning PROPERTIES TIMEOUT 600)
add_test(NAME pendulum_tuning_arguments
         COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:pendulum_tuning> -DNAME=pendulum_tuning
                 -DVERSION=${PROJECT_VERSION} "-DBAD_ARGUMENTS=--frobnicate;stray;--check,1"
                 "-DBAD_MESSAGES=--frobnicate|unknown option --frobnicate"
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_arguments.cmake)
