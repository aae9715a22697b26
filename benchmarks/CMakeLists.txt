# One Google Benchmark executable per benchmarks/*.cpp; `ampc_benchmarks` builds them all and
# each runs as a ctest test labelled `bench`, writing JSON into the build directory.
add_custom_target(ampc_benchmarks)
file(GLOB AMPC_BENCHMARK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# mpc_scaling.cpp instantiates two controllers at 9 horizon sizes each: built only with
# AMPC_BENCH_SCALING (the release preset), so the test and asan builds skip its compile time.
if(NOT AMPC_BENCH_SCALING)
  list(REMOVE_ITEM AMPC_BENCHMARK_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mpc_scaling.cpp)
endif()
# benchmarks/pendulum_*.cpp measure the pendulum example, and the MPC and QP benchmarks run on its
# prediction model: they need its library.
set(ampc_pendulum_benchmarks "/(pendulum_[^/]*|mpc_controllers|mpc_scaling|qp_pendulum)\\.cpp$")
if(NOT TARGET pendulum_controllers)
  list(FILTER AMPC_BENCHMARK_SOURCES EXCLUDE REGEX "${ampc_pendulum_benchmarks}")
endif()
foreach(source IN LISTS AMPC_BENCHMARK_SOURCES)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ampc::sim ampc::fuzzy benchmark::benchmark ampc_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/examples)
  if(source MATCHES "${ampc_pendulum_benchmarks}")
    target_link_libraries(${name} PRIVATE pendulum_controllers)
  endif()
  add_dependencies(ampc_benchmarks ${name})
  add_test(NAME ${name}
           COMMAND ${name} --benchmark_out=${CMAKE_CURRENT_BINARY_DIR}/${name}.json
                   --benchmark_out_format=json)
  set_tests_properties(${name} PROPERTIES LABELS bench TIMEOUT 1800 RUN_SERIAL TRUE)
endforeach()
