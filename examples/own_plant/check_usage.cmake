# Bad command lines of dc_motor exit 2 with the usage on stderr and write nothing
# (`cmake -DPROGRAM=<dc_motor> -P check_usage.cmake`).
set(failures "")
foreach(arguments IN ITEMS "--frobnicate" "--out" "--out;" "stray" "--out;a;b")
  execute_process(COMMAND ${PROGRAM} ${arguments} RESULT_VARIABLE code OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT code EQUAL 2 OR NOT err MATCHES "usage: dc_motor \\[--out DIR\\]" OR NOT out STREQUAL "")
    string(REPLACE ";" " " shown "${arguments}")
    list(APPEND failures "'${shown}': exit ${code}, stderr '${err}'")
  endif()
endforeach()
if(failures)
  list(JOIN failures "\n  " lines)
  message(FATAL_ERROR "dc_motor accepted a bad command line:\n  ${lines}")
endif()
