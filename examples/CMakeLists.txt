# Each example folder adds its own programs; `ampc_demo` builds them and `demo_run` (pendulum/)
# runs what the demo workflow shows.
add_custom_target(ampc_demo)

# The figures need a Python 3 that imports matplotlib: CMake's Python3 or, when that one lacks it
# (a pyenv or venv python first on PATH), Debian's. -DAMPC_PLOT_PYTHON=… chooses another; empty
# means no figures (the demo still runs and says so).
if(NOT DEFINED AMPC_PLOT_PYTHON)
  find_package(Python3 COMPONENTS Interpreter QUIET)
  set(ampc_plot_python "")
  foreach(candidate IN ITEMS ${Python3_EXECUTABLE} /usr/bin/python3)
    execute_process(COMMAND ${candidate} -c "import matplotlib" RESULT_VARIABLE no_matplotlib
                    OUTPUT_QUIET ERROR_QUIET)
    if(no_matplotlib EQUAL 0)
      set(ampc_plot_python ${candidate})
      break()
    endif()
  endforeach()
  if(NOT ampc_plot_python)
    message(STATUS "ampc: no Python 3 with matplotlib (Debian: python3-matplotlib): the demo "
                   "writes no figures")
  endif()
  set(AMPC_PLOT_PYTHON "${ampc_plot_python}" CACHE FILEPATH
      "Python 3 with matplotlib for the examples' figures (empty: none)")
endif()
add_subdirectory(quickstart)
add_subdirectory(own_plant)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pendulum/CMakeLists.txt)
  add_subdirectory(pendulum)
endif()
