# `cmake -P` checks of pendulum_fuzzy's executors and checkpoints, used by the ctest cases
# pendulum_fuzzy_mpi and pendulum_fuzzy_resume. Every run gets ARGUMENTS (a comma-joined tiny
# study) and its own --out; "equal" means every CSV file byte for byte.
#   MODE=mpi     `MPIEXEC … --executor mpi` (2 ranks) writes what `--executor serial` writes;
#   MODE=resume  a run killed part-way (AMPC_FUZZY_TEST_KILL_AFTER: SIGKILL after that many
#                runs) and run again with the same --checkpoint writes what an uninterrupted run
#                writes, running only what was missing; a truncated, a foreign (other --form)
#                and a non-checkpoint file each make it exit 1 naming the file.
# Variables: PROGRAM, ARGUMENTS, WORK_DIR, MODE; MPIEXEC (a comma-joined command) for MODE=mpi.
string(REPLACE "," ";" arguments "${ARGUMENTS}")
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

# Runs `<launcher> PROGRAM ARGUMENTS <ARGN> --out WORK_DIR/<name>`; sets code, out and err.
macro(run_fuzzy name)
  execute_process(COMMAND ${launcher} ${PROGRAM} ${arguments} ${ARGN} --out ${WORK_DIR}/${name}
                  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
endmacro()
macro(expect_success what)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "${what}: exit ${code}\n${out}\n${err}")
  endif()
endmacro()

function(expect_equal_outputs a b)
  file(GLOB files RELATIVE ${WORK_DIR}/${a} ${WORK_DIR}/${a}/*.csv)
  file(GLOB other RELATIVE ${WORK_DIR}/${b} ${WORK_DIR}/${b}/*.csv)
  if(NOT files OR NOT files STREQUAL other)
    message(FATAL_ERROR "${a} and ${b} wrote different files: '${files}' vs '${other}'")
  endif()
  foreach(f IN LISTS files)
    execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK_DIR}/${a}/${f}
                            ${WORK_DIR}/${b}/${f} RESULT_VARIABLE differ)
    if(differ)
      message(FATAL_ERROR "${a}/${f} and ${b}/${f} differ")
    endif()
  endforeach()
  list(LENGTH files count)
  message(STATUS "${a} and ${b}: ${count} identical CSV files")
endfunction()

set(launcher "")
run_fuzzy(serial --executor serial)
expect_success("serial run")

if(MODE STREQUAL "mpi")
  string(REPLACE "," ";" launcher "${MPIEXEC}")
  run_fuzzy(mpi --executor mpi)
  expect_success("mpi run")
  if(NOT out MATCHES "on 2 MPI ranks")
    message(FATAL_ERROR "the mpi run did not run on 2 ranks:\n${out}")
  endif()
  expect_equal_outputs(serial mpi)
  return()
endif()

set(checkpoint ${WORK_DIR}/study.ckpt)
set(launcher ${CMAKE_COMMAND} -E env AMPC_FUZZY_TEST_KILL_AFTER=7)
run_fuzzy(resumed --checkpoint ${checkpoint})
if(code EQUAL 0 OR NOT EXISTS ${checkpoint})
  message(FATAL_ERROR "the run to be killed was not killed: exit ${code}\n${out}\n${err}")
endif()
set(launcher "")
run_fuzzy(resumed --checkpoint ${checkpoint})
expect_success("resumed run")
if(NOT out MATCHES "\\(([0-9]+) closed-loop runs, ([0-9]+) restored from the checkpoint")
  message(FATAL_ERROR "no restore count in the output:\n${out}")
endif()
if(CMAKE_MATCH_2 LESS 6)
  message(FATAL_ERROR "the resumed run restored ${CMAKE_MATCH_2} runs, expected at least 6")
endif()
message(STATUS "resumed: ${CMAKE_MATCH_1} runs, ${CMAKE_MATCH_2} restored")
expect_equal_outputs(serial resumed)

# Bad checkpoints: exit 1 with a message naming the file.
file(SIZE ${checkpoint} size)
math(EXPR size "${size} - 3")
file(COPY_FILE ${checkpoint} ${WORK_DIR}/truncated.ckpt)
execute_process(COMMAND truncate -s ${size} ${WORK_DIR}/truncated.ckpt)
file(WRITE ${WORK_DIR}/text.ckpt "t,r_x\n0,0\n")
foreach(case IN ITEMS "truncated.ckpt|truncated record" "text.ckpt|not an ampc fuzzy checkpoint"
                      "study.ckpt|belongs to another study")
  string(REPLACE "|" ";" case "${case}")
  list(GET case 0 file)
  list(GET case 1 expected)
  set(extra "")
  if(file STREQUAL "study.ckpt")
    set(extra --form general)  # another study
  endif()
  run_fuzzy(bad --checkpoint ${WORK_DIR}/${file} ${extra})
  string(FIND "${err}" "${WORK_DIR}/${file}" names_file)
  string(FIND "${err}" "${expected}" says_why)
  if(NOT code EQUAL 1 OR names_file LESS 0 OR says_why LESS 0)
    message(FATAL_ERROR
            "${file}: exit ${code}, expected 1 naming the file and '${expected}':\n${err}")
  endif()
endforeach()
message(STATUS "truncated, non-checkpoint and foreign checkpoints refused")
