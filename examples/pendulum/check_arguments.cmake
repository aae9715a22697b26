# `cmake -P` check of a command-line program's behaviour on bad and special input, used by the
# ctest cases pendulum_demo_arguments, pendulum_fuzzy_arguments and pendulum_tuning_arguments:
#   every command line in BAD_ARGUMENTS (a list; the words of one command line joined by
#   commas) must exit 2 with "usage: <NAME>" on stderr, and `--version` must exit 0 and print
#   "<NAME> <VERSION>".
# Optional:
#   BAD_MESSAGES   a list of "<comma-joined words>|<text>": each command line must exit 2 with
#                  the usage and <text> (a literal string, not a regex) on stderr;
#   HELP_TEXTS     a list of literal strings that `--help` must print (exit 0), e.g. the ranges;
#   GOOD_ARGUMENTS a list of comma-joined command lines that must exit 0 (each gets
#                  `--out <WORK_DIR>/<NAME>_good_<i>`);
#   OUT_ARGUMENTS  the other words of the output-directory command lines (comma-joined): `--out`
#                  below a regular file must exit 1 with "cannot create the output directory",
#                  and `--out /proc/self` (a directory where no file can be created) must exit 1
#                  naming it, within 1 s, i.e. before simulating (LONG_ARGUMENTS, when given,
#                  replace OUT_ARGUMENTS for that case: a command line that simulates for longer).
# Variables: PROGRAM (path), NAME, VERSION, BAD_ARGUMENTS, WORK_DIR (scratch directory).

# CMake does not split a list inside square brackets, and an unbalanced one (the half-open
# ranges "[0, 1.8e+19)", "(0, 3600]") upsets its count: the lists of texts are split with the
# brackets masked.
macro(mask_brackets list output)
  string(REPLACE "[" "<open>" ${output} "${${list}}")
  string(REPLACE "]" "<close>" ${output} "${${output}}")
endmacro()
macro(unmask_brackets variable)
  string(REPLACE "<open>" "[" ${variable} "${${variable}}")
  string(REPLACE "<close>" "]" ${variable} "${${variable}}")
endmacro()

foreach(arguments IN LISTS BAD_ARGUMENTS)
  string(REPLACE "," ";" words "${arguments}")
  execute_process(COMMAND ${PROGRAM} ${words} RESULT_VARIABLE code OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT code EQUAL 2 OR NOT err MATCHES "usage: ${NAME}")
    message(FATAL_ERROR "${NAME} ${words}: exit ${code}, expected 2 and the usage; stderr: ${err}")
  endif()
endforeach()

mask_brackets(BAD_MESSAGES messages)
foreach(entry IN LISTS messages)
  unmask_brackets(entry)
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

execute_process(COMMAND ${PROGRAM} --help RESULT_VARIABLE code OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(NOT code EQUAL 0 OR NOT out MATCHES "usage: ${NAME}")
  message(FATAL_ERROR "${NAME} --help: exit ${code}, expected 0 and the usage; stdout: ${out}")
endif()
mask_brackets(HELP_TEXTS texts)
foreach(expected IN LISTS texts)
  unmask_brackets(expected)
  string(FIND "${out}" "${expected}" found)
  if(found LESS 0)
    message(FATAL_ERROR "${NAME} --help does not show '${expected}'; stdout: ${out}")
  endif()
endforeach()

execute_process(COMMAND ${PROGRAM} --version RESULT_VARIABLE code OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
string(FIND "${out}" "${NAME} ${VERSION}" found)
if(NOT code EQUAL 0 OR found LESS 0)
  message(FATAL_ERROR "${NAME} --version: exit ${code}, expected 0 and '${NAME} ${VERSION}'; "
                      "stdout: ${out}")
endif()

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

if(DEFINED OUT_ARGUMENTS)
  file(WRITE ${WORK_DIR}/not_a_directory "")
  string(REPLACE "," ";" words "${OUT_ARGUMENTS}")
  execute_process(COMMAND ${PROGRAM} ${words} --out ${WORK_DIR}/not_a_directory/out
                  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL 1 OR NOT err MATCHES "cannot create the output directory")
    message(FATAL_ERROR "${NAME}: unwritable --out: exit ${code}, stderr: ${err}")
  endif()

  if(DEFINED LONG_ARGUMENTS)
    string(REPLACE "," ";" words "${LONG_ARGUMENTS}")
  endif()
  string(TIMESTAMP start "%s%f")
  execute_process(COMMAND ${PROGRAM} ${words} --out /proc/self TIMEOUT 60
                  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(TIMESTAMP end "%s%f")
  math(EXPR elapsed_ms "(${end} - ${start}) / 1000")
  string(FIND "${err}" "'/proc/self'" found)
  if(NOT code EQUAL 1 OR found LESS 0 OR elapsed_ms GREATER 1000)
    message(FATAL_ERROR "${NAME} --out /proc/self: exit ${code} after ${elapsed_ms} ms, expected "
                        "1 within 1000 ms, naming the directory; stderr: ${err}")
  endif()
endif()
