# Builds tests/consumer/project against ampc, either installed into a temporary
# prefix (MODE=find_package) or pulled in with add_subdirectory, then runs it.
file(REMOVE_RECURSE ${WORK_DIR})
set(consumer_source ${SOURCE_DIR}/tests/consumer/project)
# Optimized, as users ship it: GCC's flow-based warnings only run with the optimizer.
set(consumer_flags -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_BUILD_TYPE=Release)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer step failed (${rc}): ${ARGN}")
  endif()
endfunction()

if(MODE STREQUAL "find_package")
  set(prefix ${WORK_DIR}/prefix)
  run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/ampc -G ${GENERATOR}
      -DAMPC_BUILD_TESTS=OFF -DAMPC_BUILD_EXAMPLES=OFF -DAMPC_BUILD_BENCHMARKS=OFF
      -DCMAKE_INSTALL_PREFIX=${prefix})
  run(${CMAKE_COMMAND} --install ${WORK_DIR}/ampc)
  run(${CMAKE_COMMAND} -S ${consumer_source} -B ${WORK_DIR}/build -G ${GENERATOR} ${consumer_flags}
      -DAMPC_CONSUMER_MODE=find_package -DCMAKE_PREFIX_PATH=${prefix})
else()
  run(${CMAKE_COMMAND} -S ${consumer_source} -B ${WORK_DIR}/build -G ${GENERATOR} ${consumer_flags}
      -DAMPC_CONSUMER_MODE=add_subdirectory -DAMPC_SOURCE_DIR=${SOURCE_DIR})
endif()
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${WORK_DIR}/build/ampc_consumer)
