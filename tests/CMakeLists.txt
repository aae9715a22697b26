# One doctest main, compiled once and shared by every suite.
add_library(ampc_doctest_main OBJECT doctest_main.cpp)
target_link_libraries(ampc_doctest_main PUBLIC doctest::doctest ampc::ampc)

# Test sources to leave out (a regex on their paths), e.g. the sanitizer preset skips the pure
# dense-algebra cross-checks whose code paths the other suites already run.
set(AMPC_TEST_EXCLUDE "" CACHE STRING "Regex of test sources to leave out")
option(AMPC_TEST_UNITY_BUILD "Compile the largest test suites as unity batches" ON)

# One executable per module: tests/<module>/*.cpp mirrors include/ampc/<module>/.
# A module folder needs no CMake edits; add a .cpp and re-run cmake.
file(GLOB AMPC_TEST_MODULES LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(module IN LISTS AMPC_TEST_MODULES)
  if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${module}
     OR module MATCHES "^(consumer|support|compile_fail|no_exceptions|fuzzy_mpi)$")
    continue()
  endif()
  # The pendulum example's tests come with the example.
  if(module STREQUAL "pendulum" AND NOT AMPC_BUILD_EXAMPLES)
    continue()
  endif()
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(AMPC_TEST_EXCLUDE)
    list(FILTER sources EXCLUDE REGEX "${AMPC_TEST_EXCLUDE}")
  endif()
  if(NOT sources)
    continue()
  endif()
  set(target ampc_test_${module})
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ampc_doctest_main ampc::sim ampc_warnings)
  # The suites whose files share fixed-size instantiations (the same solver, MPC and plant
  # sizes, Eigen's kernels) compile as two unity batches each: a template is instantiated and
  # optimized once per batch instead of once per file (measured, clang -O2, the files' summed
  # compile time against the batches': qp 3.2x less, mpc 1.5x, pendulum 2.4x; clang -O1:
  # estimation 233 -> 187 CPU-s; the core suite shares too little to gain; docs/architecture.md,
  # "Build cost") and
  # the two batches keep both cores busy. So that any files can share a translation unit, every
  # test file keeps its names in a namespace named after it (<module>_<file>_test); the
  # allocation counters (a replaced global operator new) and the mpc suite's shared models stay
  # out of the batches.
  if(AMPC_TEST_UNITY_BUILD AND module MATCHES "^(qp|mpc|pendulum|scalar_kernels|estimation)$")
    list(LENGTH sources count)
    math(EXPR batch "(${count} + 1) / 2")
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${batch})
  endif()
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/${module}/allocation_counter.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/mpc/mpc_test_models.cpp
                              TARGET_DIRECTORY ${target} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  if(module MATCHES "^(mpc|qp|estimation)$")
    # Eigen aborts on a heap allocation while it is disallowed (the allocation tests); defined
    # for the whole executable so that every translation unit sees the same inline code.
    target_compile_definitions(${target} PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  endif()
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support
                                               ${PROJECT_SOURCE_DIR}/examples)
  if(module STREQUAL "pendulum")
    target_link_libraries(${target} PRIVATE pendulum_controllers)
    # The firmware's replay input (float_controllers.cpp checks the host float run against it).
    target_compile_definitions(${target} PRIVATE
      "AMPC_REPLAY_DATA=\"${CMAKE_CURRENT_SOURCE_DIR}/data/pendulum_replay.bin\"")
  elseif(module STREQUAL "fuzzy")
    target_link_libraries(${target} PRIVATE ampc::fuzzy)
  elseif(module STREQUAL "scalar_kernels")
    # The kernels as a target without SIMD compiles them (their scalar branches).
    target_compile_definitions(${target} PRIVATE EIGEN_DONT_VECTORIZE)
  endif()
  add_test(NAME ${module} COMMAND ${target})
  set_tests_properties(${module} PROPERTIES TIMEOUT 600)
endforeach()

# The MPI executor on 2 ranks against the serial one (tests/fuzzy_mpi), when MPI is installed.
if(TARGET ampc::fuzzy_mpi)
  add_executable(ampc_test_fuzzy_mpi fuzzy_mpi/mpi_executor.cpp)
  target_link_libraries(ampc_test_fuzzy_mpi PRIVATE ampc::fuzzy_mpi ampc_warnings)
  add_test(NAME fuzzy_mpi
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${AMPC_MPIEXEC_TEST_FLAGS}
                   ${MPIEXEC_PREFLAGS} $<TARGET_FILE:ampc_test_fuzzy_mpi> ${MPIEXEC_POSTFLAGS})
  # Under the asan preset: OpenMPI's own allocations outlive MPI_Finalize (LeakSanitizer would
  # fail every rank); address and UB checks stay on.
  set_tests_properties(fuzzy_mpi PROPERTIES TIMEOUT 120 ENVIRONMENT ASAN_OPTIONS=detect_leaks=0)
else()
  add_test(NAME fuzzy_mpi COMMAND sh -c
           "echo 'fuzzy_mpi skipped: MPI not found (install libopenmpi-dev openmpi-bin)'; exit 77")
  set_tests_properties(fuzzy_mpi PROPERTIES SKIP_RETURN_CODE 77)
endif()

# Every relative link of README.md and docs/ resolves.
add_test(NAME docs_links COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                                 -P ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_links.cmake)

if(NOT AMPC_BUILD_PACKAGING_CHECKS)
  return()
endif()

# Every public header compiles on its own.
file(GLOB_RECURSE AMPC_PUBLIC_HEADERS CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include
     ${PROJECT_SOURCE_DIR}/include/ampc/*.hpp)
if(NOT TARGET ampc::fuzzy_mpi)
  list(FILTER AMPC_PUBLIC_HEADERS EXCLUDE REGEX "^ampc/fuzzy_mpi/")  # needs <mpi.h>
endif()
set(header_sources "")
foreach(header IN LISTS AMPC_PUBLIC_HEADERS)
  string(MAKE_C_IDENTIFIER ${header} stem)
  set(source ${CMAKE_CURRENT_BINARY_DIR}/self_contained/${stem}.cpp)
  file(CONFIGURE OUTPUT ${source} CONTENT "#include <${header}>\n")
  list(APPEND header_sources ${source})
endforeach()
add_library(ampc_headers_self_contained OBJECT EXCLUDE_FROM_ALL ${header_sources})
target_link_libraries(ampc_headers_self_contained PRIVATE ampc::sim ampc::fuzzy ampc_warnings
                                                          $<TARGET_NAME_IF_EXISTS:ampc_fuzzy_mpi>)
# Parsing is the check; code generation would add a third to its time (measured, GCC).
target_compile_options(ampc_headers_self_contained PRIVATE -fsyntax-only)
add_test(NAME headers_self_contained
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR}
                 --target ampc_headers_self_contained --parallel 2)
set_tests_properties(headers_self_contained PROPERTIES LABELS install)

# Consumers: an installed ampc found with find_package, and add_subdirectory. They compile with
# GCC (the test preset compiles the suites with clang), so CI compiles ampc with both.
find_program(AMPC_CONSUMER_CXX_COMPILER NAMES g++ DOC "compiler of the consumer projects")
if(NOT AMPC_CONSUMER_CXX_COMPILER)
  set(AMPC_CONSUMER_CXX_COMPILER ${CMAKE_CXX_COMPILER})
endif()
foreach(mode IN ITEMS find_package add_subdirectory)
  add_test(NAME consumer_${mode}
    COMMAND ${CMAKE_COMMAND}
      -DMODE=${mode}
      -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_${mode}
      -DGENERATOR=${CMAKE_GENERATOR}
      -DCXX_COMPILER=${AMPC_CONSUMER_CXX_COMPILER}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
  set_tests_properties(consumer_${mode} PROPERTIES LABELS install TIMEOUT 600)
endforeach()

# A missing compiler or dependency stops the configuration with the Debian package to install.
add_test(NAME configure_without_compiler
         COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR}
                 -B ${CMAKE_CURRENT_BINARY_DIR}/configure_without_compiler
                 -DCMAKE_CXX_COMPILER=ampc-no-such-compiler++)
add_test(NAME configure_without_eigen
         COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR}
                 -B ${CMAKE_CURRENT_BINARY_DIR}/configure_without_eigen
                 -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} -DCMAKE_DISABLE_FIND_PACKAGE_Eigen3=ON)
set_tests_properties(configure_without_compiler PROPERTIES LABELS install
  PASS_REGULAR_EXPRESSION "sudo apt-get install -y clang")
set_tests_properties(configure_without_eigen PROPERTIES LABELS install
  PASS_REGULAR_EXPRESSION "sudo apt-get install -y libeigen3-dev")

# The real-time headers build without exception support, and the control umbrella header
# pulls in no threading header (the fuzzy module has its own target).
add_library(ampc_no_exceptions OBJECT no_exceptions/runtime_headers.cpp
                                      no_exceptions/control_without_threads.cpp)
target_link_libraries(ampc_no_exceptions PRIVATE ampc::sim ampc_warnings)
target_compile_options(ampc_no_exceptions PRIVATE -fno-exceptions)

# Compile-fail tests: each file must be rejected with the message on its `// expect:` line.
file(GLOB AMPC_COMPILE_FAIL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/*.cpp)
get_target_property(eigen_includes Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
foreach(source IN LISTS AMPC_COMPILE_FAIL_SOURCES)
  get_filename_component(name ${source} NAME_WE)
  file(STRINGS ${source} expect_line REGEX "^// expect: " LIMIT_COUNT 1)
  string(REGEX REPLACE "^// expect: " "" expected "${expect_line}")
  set(include_flags -I${PROJECT_SOURCE_DIR}/include)
  foreach(dir IN LISTS eigen_includes)
    list(APPEND include_flags -isystem ${dir})
  endforeach()
  add_test(NAME compile_fail_${name}
           COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only ${include_flags} ${source})
  set_tests_properties(compile_fail_${name} PROPERTIES
    PASS_REGULAR_EXPRESSION "${expected}" LABELS compile_fail)
endforeach()
