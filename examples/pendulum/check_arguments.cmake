# `cmake -P` check of a command-line program's bad-input behaviour, used by the ctest cases
# pendulum_demo_arguments and pendulum_fuzzy_arguments:
#   every command line in BAD_ARGUMENTS (a list; the words of one command line joined by
#   commas) must exit 2 with "usage: <NAME>" on stderr, and `--out` below a regular file must
#   exit 1 with "cannot create the output directory".
# Optional:
#   BAD_MESSAGES   a list of "<comma-joined words>|<text>": each command line must exit 2 with
#                  the usage and <text> (a literal string, not a regex) on stderr;
#   GOOD_ARGUMENTS a list of comma-joined command lines that must exit 0 (each gets
#                  `--out <WORK_DIR>/<NAME>_good_<i>`).
# Variables: PROGRAM (path), NAME, BAD_ARGUMENTS, WORK_DIR (scratch directory),
# OUT_ARGUMENTS (the other words of the unwritable-output command line, comma-joined).
foreach(arguments IN LISTS BAD_ARGUMENTS)
  string(REPLACE "," ";" words "${arguments}")
  execute_process(COMMAND ${PROGRAM} ${words} RESULT_VARIABLE code OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT code EQUAL 2 OR NOT err MATCHES "usage: ${NAME}")
    message(FATAL_ERROR "${NAME} ${words}: exit ${code}, expected 2 and the usage; stderr: ${err}")
  endif()
endforeach()

foreach(entry IN LISTS BAD_MESSAGES)
  string(FIND "${entry}" "|" bar)
  if(bar LESS 0)
    message(FATAL_ERROR "check_arguments.cmake: BAD_MESSAGES entry without '|': ${entry}")
  endif()
  string(SUBSTRING "${entry}" 0 ${bar} arguments)
  math(EXPR text_start "${bar} + 1")
  string(SUBSTRING "${entry}" ${text_start} -1 expected)
  string(REPLACE "," ";" words "${arguments}")
  execute_process(COMMAND ${PROGRAM} ${words} RESULT_VARIABLE code OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  string(FIND "${err}" "${expected}" found)
  if(NOT code EQUAL 2 OR NOT err MATCHES "usage: ${NAME}" OR found LESS 0)
    message(FATAL_ERROR "${NAME} ${words}: exit ${code}, expected 2, the usage and "
                        "'${expected}'; stderr: ${err}")
  endif()
endforeach()

set(index 0)
foreach(arguments IN LISTS GOOD_ARGUMENTS)
  string(REPLACE "," ";" words "${arguments}")
  execute_process(COMMAND ${PROGRAM} ${words} --out ${WORK_DIR}/${NAME}_good_${index}
                  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "${NAME} ${words}: exit ${code}, expected 0; stderr: ${err}")
  endif()
  math(EXPR index "${index} + 1")
endforeach()

file(WRITE ${WORK_DIR}/not_a_directory "")
string(REPLACE "," ";" words "${OUT_ARGUMENTS}")
execute_process(COMMAND ${PROGRAM} ${words} --out ${WORK_DIR}/not_a_directory/out
                RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT code EQUAL 1 OR NOT err MATCHES "cannot create the output directory")
  message(FATAL_ERROR "${NAME}: unwritable --out: exit ${code}, stderr: ${err}")
endif()
