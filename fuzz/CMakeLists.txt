# Each fuzz/<name>.cpp is a fuzz target, built in one or both of two ways:
# - AMPC_BUILD_FUZZERS (the `fuzz` preset, clang): fuzz_<name> with libFuzzer; ctest explores
#   for AMPC_FUZZ_SECONDS on a build-tree corpus seeded from fuzz/corpus/<name>/ (the repo's
#   seeds are read, never rewritten).
# - AMPC_BUILD_FUZZ_REPLAY (the `asan` preset): fuzz_replay_<name> with replay_main.cpp; ctest
#   runs every seed in fuzz/corpus/<name>/ once, so an input that once broke the contract fails
#   the suite if it breaks it again.
set(AMPC_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzz target runs under ctest")
file(GLOB AMPC_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER AMPC_FUZZ_SOURCES EXCLUDE REGEX "/replay_main\\.cpp$")
if(AMPC_BUILD_FUZZ_REPLAY)
  add_library(ampc_fuzz_replay_main OBJECT replay_main.cpp)
  target_link_libraries(ampc_fuzz_replay_main PRIVATE ampc_warnings)
  target_compile_features(ampc_fuzz_replay_main PRIVATE cxx_std_20)
endif()

function(ampc_add_fuzz_executable target source)
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE ampc::fuzzy ampc_warnings)
  # tests/support: the allocation count the fuzz targets share with the tests.
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                               ${PROJECT_SOURCE_DIR}/tests/support)
endfunction()

foreach(source IN LISTS AMPC_FUZZ_SOURCES)
  get_filename_component(name ${source} NAME_WE)
  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(AMPC_BUILD_FUZZERS)
    ampc_add_fuzz_executable(fuzz_${name} ${source})
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
    file(MAKE_DIRECTORY ${corpus})
    add_test(NAME fuzz_${name}
             COMMAND fuzz_${name} -max_total_time=${AMPC_FUZZ_SECONDS} -print_final_stats=1
                     ${corpus} ${seeds})
    set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 900)
  endif()
  if(AMPC_BUILD_FUZZ_REPLAY)
    ampc_add_fuzz_executable(fuzz_replay_${name} ${source})
    target_link_libraries(fuzz_replay_${name} PRIVATE ampc_fuzz_replay_main)
    add_test(NAME fuzz_replay_${name} COMMAND fuzz_replay_${name} ${seeds})
    set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS fuzz_replay)
  endif()
endforeach()
