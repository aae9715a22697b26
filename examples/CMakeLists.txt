# Each example folder adds its own programs; `ampc_demo` is what the demo workflow runs.
add_custom_target(ampc_demo)
add_subdirectory(quickstart)
add_subdirectory(own_plant)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pendulum/CMakeLists.txt)
  add_subdirectory(pendulum)
endif()
