cmake_minimum_required(VERSION 3.25)
# The test and asan presets name clang++; if it is missing, say which package provides it
# instead of leaving the user with CMake's compiler-detection error.
if(DEFINED CMAKE_CXX_COMPILER AND NOT IS_ABSOLUTE "${CMAKE_CXX_COMPILER}")
  find_program(ampc_requested_compiler "${CMAKE_CXX_COMPILER}" NO_CACHE)
  if(NOT ampc_requested_compiler)
    message(FATAL_ERROR
      "ampc: the C++ compiler '${CMAKE_CXX_COMPILER}' was not found.\n"
      "The test and asan presets compile with clang; on Debian/Ubuntu install it with:\n"
      "  sudo apt-get install -y clang\n"
      "(or build the tests with GCC: cmake --workflow --preset test-gcc)")
  endif()
endif()
project(ampc VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only, compile-time-sized adaptive MPC toolkit")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(AMPC_IS_TOP_LEVEL ON)
else()
  set(AMPC_IS_TOP_LEVEL OFF)
endif()

option(AMPC_BUILD_TESTS "Build the ampc unit tests" ${AMPC_IS_TOP_LEVEL})
option(AMPC_BUILD_EXAMPLES "Build the ampc examples" ${AMPC_IS_TOP_LEVEL})
option(AMPC_BUILD_BENCHMARKS "Build the ampc benchmarks" ${AMPC_IS_TOP_LEVEL})
option(AMPC_BENCH_SCALING
       "With the benchmarks: also the P/M scaling benchmark (18 MPC instantiations, slow build)"
       OFF)
option(AMPC_BUILD_PACKAGING_CHECKS
       "With the tests: consumers, self-contained headers, -fno-exceptions and compile-fail checks"
       ON)
option(AMPC_BUILD_FUZZERS "Build the libFuzzer targets (clang; use the fuzz preset)" OFF)
option(AMPC_BUILD_FUZZ_REPLAY
       "Build the fuzz targets without libFuzzer as ctests that replay fuzz/corpus (needs ASan)"
       OFF)
option(AMPC_INSTALL "Generate the install and export rules" ON)

# One clear message instead of a wall of CMake errors when a dependency is missing.
set(AMPC_DEBIAN_PACKAGES "libeigen3-dev libboost-dev doctest-dev libbenchmark-dev libcli11-dev")
macro(ampc_require_package name)
  find_package(${name} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR
      "ampc: dependency '${name}' was not found.\n"
      "On Debian/Ubuntu install the dependencies with:\n"
      "  sudo apt-get install -y ${AMPC_DEBIAN_PACKAGES}")
  endif()
endmacro()

ampc_require_package(Eigen3 3.4 NO_MODULE)

add_library(ampc INTERFACE)
add_library(ampc::ampc ALIAS ampc)
target_compile_features(ampc INTERFACE cxx_std_20)
target_include_directories(ampc INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ampc INTERFACE Eigen3::Eigen)

# A bare-metal build (the cortex-m4 preset, cmake/arm-none-eabi-cortex-m4.cmake) is the pendulum
# firmware alone: no threads, no Boost, no host programs, no install rules.
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  enable_testing()
  add_subdirectory(examples/pendulum/embedded/firmware)
  return()
endif()

find_package(Threads REQUIRED)  # ampc::fuzzy evaluates the transformation method in parallel

# ampc::fuzzy: the offline uncertainty analysis (threads), kept out of the control programs.
add_library(ampc_fuzzy INTERFACE)
add_library(ampc::fuzzy ALIAS ampc_fuzzy)
set_target_properties(ampc_fuzzy PROPERTIES EXPORT_NAME fuzzy)
target_link_libraries(ampc_fuzzy INTERFACE ampc Threads::Threads)

# ampc::fuzzy_mpi: the transformation method on the ranks of an MPI job, only where MPI is
# installed (Debian: libopenmpi-dev openmpi-bin); nothing else depends on it.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  add_library(ampc_fuzzy_mpi INTERFACE)
  add_library(ampc::fuzzy_mpi ALIAS ampc_fuzzy_mpi)
  set_target_properties(ampc_fuzzy_mpi PROPERTIES EXPORT_NAME fuzzy_mpi)
  target_link_libraries(ampc_fuzzy_mpi INTERFACE ampc_fuzzy MPI::MPI_CXX)
  # For our ctests: OpenMPI refuses to run as root (CI containers) and more ranks than cores.
  execute_process(COMMAND ${MPIEXEC_EXECUTABLE} --version OUTPUT_VARIABLE ampc_mpiexec_version
                  ERROR_QUIET)
  if(ampc_mpiexec_version MATCHES "Open MPI|OpenRTE")
    set(AMPC_MPIEXEC_TEST_FLAGS --allow-run-as-root --oversubscribe)
  endif()
else()
  message(STATUS "ampc: MPI not found, no ampc::fuzzy_mpi (install libopenmpi-dev openmpi-bin)")
endif()

# ampc::sim: the Boost.Odeint part. Only users who simulate need Boost.
find_package(Boost 1.74 QUIET)
if(Boost_FOUND)
  add_library(ampc_sim INTERFACE)
  add_library(ampc::sim ALIAS ampc_sim)
  set_target_properties(ampc_sim PROPERTIES EXPORT_NAME sim)
  target_link_libraries(ampc_sim INTERFACE ampc Boost::headers)
elseif(AMPC_BUILD_TESTS OR AMPC_BUILD_EXAMPLES OR AMPC_BUILD_BENCHMARKS)
  ampc_require_package(Boost 1.74)
endif()

if(AMPC_INSTALL)
  set(AMPC_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/ampc)
  set(AMPC_TARGETS ampc ampc_fuzzy)
  if(TARGET ampc_sim)
    list(APPEND AMPC_TARGETS ampc_sim)
  endif()
  set(AMPC_EXPORTS_FUZZY_MPI FALSE)  # read by ampcConfig.cmake.in: find MPI for the consumer
  if(TARGET ampc_fuzzy_mpi)
    list(APPEND AMPC_TARGETS ampc_fuzzy_mpi)
    set(AMPC_EXPORTS_FUZZY_MPI TRUE)
  endif()
  install(TARGETS ${AMPC_TARGETS} EXPORT ampcTargets)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT ampcTargets NAMESPACE ampc:: DESTINATION ${AMPC_CMAKE_DIR})
  export(EXPORT ampcTargets NAMESPACE ampc::
         FILE ${PROJECT_BINARY_DIR}/ampcTargets.cmake)
  configure_package_config_file(cmake/ampcConfig.cmake.in
    ${PROJECT_BINARY_DIR}/ampcConfig.cmake INSTALL_DESTINATION ${AMPC_CMAKE_DIR})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/ampcConfigVersion.cmake
    COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
  install(FILES ${PROJECT_BINARY_DIR}/ampcConfig.cmake
                ${PROJECT_BINARY_DIR}/ampcConfigVersion.cmake
          DESTINATION ${AMPC_CMAKE_DIR})
endif()

# Warnings for our own targets only; never pushed onto users. -Werror only where the developers
# ask for it (the test and asan presets): a user's compiler may warn where ours does not.
option(AMPC_WARNINGS_AS_ERRORS "Treat warnings in ampc's own targets as errors" OFF)
add_library(ampc_warnings INTERFACE)
target_compile_options(ampc_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  $<$<BOOL:${AMPC_WARNINGS_AS_ERRORS}>:-Werror>
  # GCC 12 reports Eigen's vectorized loads of members it cannot see initialized (results
  # held by a controller) as maybe-uninitialized at -O2 and above: false positives.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)

if(AMPC_BUILD_TESTS OR AMPC_BUILD_EXAMPLES OR AMPC_BUILD_BENCHMARKS OR AMPC_BUILD_FUZZERS
   OR AMPC_BUILD_FUZZ_REPLAY)
  enable_testing()
endif()
# API reference: `--target docs` (HTML in <build>/docs/html); undocumented public entities fail.
# Its main page is README.md. Every top-level build tree has the target; without Doxygen it fails
# with the package to install.
if(AMPC_IS_TOP_LEVEL)
  find_package(Doxygen QUIET)
  if(DOXYGEN_FOUND)
    set(DOXYGEN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/docs)
    # The main page is README.md with its relative links made absolute: Doxygen would take a link
    # to docs/*.md for a reference to a page of its own and fail on it.
    file(READ README.md ampc_readme)
    string(REGEX REPLACE "\\]\\(([^):#]+)\\)" "](file://${PROJECT_SOURCE_DIR}/\\1)" ampc_readme
           "${ampc_readme}")
    set(DOXYGEN_MAIN_PAGE ${PROJECT_BINARY_DIR}/doxygen_main_page.md)
    file(WRITE ${DOXYGEN_MAIN_PAGE} "${ampc_readme}")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS README.md)
    configure_file(docs/Doxyfile.in ${PROJECT_BINARY_DIR}/Doxyfile @ONLY)
    add_custom_target(docs COMMAND Doxygen::doxygen ${PROJECT_BINARY_DIR}/Doxyfile
                      COMMAND ${CMAKE_COMMAND} -E echo
                              "API reference: ${PROJECT_BINARY_DIR}/docs/html/index.html"
                      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} COMMENT "Doxygen API reference"
                      VERBATIM)
  else()
    add_custom_target(docs COMMAND ${CMAKE_COMMAND} -E echo
                              "docs: Doxygen was not found (Debian: apt-get install doxygen; then configure again)"
                      COMMAND ${CMAKE_COMMAND} -E false VERBATIM)
  endif()
endif()

if(AMPC_BUILD_TESTS)
  ampc_require_package(doctest)
  add_subdirectory(tests)
endif()
if(AMPC_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(AMPC_BUILD_BENCHMARKS)
  ampc_require_package(benchmark)
  add_subdirectory(benchmarks)
endif()
if(AMPC_BUILD_FUZZERS OR AMPC_BUILD_FUZZ_REPLAY)
  add_subdirectory(fuzz)
endif()
