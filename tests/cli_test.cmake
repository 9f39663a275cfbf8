# Runs the `ikopt` program once and checks what it did and did NOT write (cmake -P script, used
# by every CLI test of tests/extra_tests.cmake).
#   -DIKOPT=<path to the ikopt binary>
#   -DARGS=<arguments separated by '|'>; the token @INPUT@ is replaced by INPUT_FILE
#   -DINPUT_FILE=<path> -DINPUT_TEXT=<text>  optional: write TEXT to FILE before running
#   -DMODELS=<files separated by '|'>         optional: shared models the run needs; if one is
#                                             absent the script prints "SKIPPED: models not
#                                             found: <path> (set IKOPT_MODELS_DIR)" and runs
#                                             nothing (the test's SKIP_REGULAR_EXPRESSION
#                                             makes CTest report it as skipped)
#   -DEXPECT_RC=<exit code>                   default 0
#   -DSTDOUT_REGEX=<regex>                    optional: stdout must match
#   -DSTDERR_ONE_LINE=<regex>                 optional: stderr must be exactly one line matching
#   -DWRITTEN=<files separated by '|'>        must exist after the run (removed before it)
#   -DABSENT=<files separated by '|'>         must NOT exist after the run (removed before it)
#   -DOUT_FILE=<path> -DOUT_REGEX=<regex>     optional: a file the run writes (removed before
#                                             it) must exist and match
cmake_minimum_required(VERSION 3.16)
string(REPLACE "|" ";" models "${MODELS}")
foreach(m ${models})
  if(NOT EXISTS "${m}")
    message("SKIPPED: models not found: ${m} (set IKOPT_MODELS_DIR)")
    return()
  endif()
endforeach()
if(NOT DEFINED EXPECT_RC)
  set(EXPECT_RC 0)
endif()
if(DEFINED INPUT_FILE AND DEFINED INPUT_TEXT)
  file(WRITE "${INPUT_FILE}" "${INPUT_TEXT}")
endif()
string(REPLACE "|" ";" written_files "${WRITTEN}")
string(REPLACE "|" ";" absent_files "${ABSENT}")
foreach(f ${written_files} ${absent_files} ${OUT_FILE})
  file(REMOVE "${f}")
endforeach()
string(REPLACE "|" ";" args "${ARGS}")
if(DEFINED INPUT_FILE)
  string(REPLACE "@INPUT@" "${INPUT_FILE}" args "${args}")
endif()

execute_process(COMMAND "${IKOPT}" ${args}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "ikopt ${args}\n--- exit code: ${rc}\n--- stdout:\n${out}--- stderr:\n${err}---")

if(NOT rc STREQUAL "${EXPECT_RC}")
  message(FATAL_ERROR "exit code ${rc}, expected ${EXPECT_RC}")
endif()
if(DEFINED STDOUT_REGEX AND NOT out MATCHES "${STDOUT_REGEX}")
  message(FATAL_ERROR "stdout does not match: ${STDOUT_REGEX}")
endif()
if(DEFINED STDERR_ONE_LINE)
  string(REGEX MATCHALL "\n" breaks "${err}")
  list(LENGTH breaks n)
  if(NOT n EQUAL 1 OR NOT err MATCHES "\n$")
    message(FATAL_ERROR "stderr is not exactly one line (${n} line breaks)")
  endif()
  if(NOT err MATCHES "${STDERR_ONE_LINE}")
    message(FATAL_ERROR "stderr does not match: ${STDERR_ONE_LINE}")
  endif()
endif()
foreach(f ${written_files})
  if(NOT EXISTS "${f}")
    message(FATAL_ERROR "${f} was not written")
  endif()
endforeach()
foreach(f ${absent_files})
  if(EXISTS "${f}")
    message(FATAL_ERROR "${f} was written although the run failed")
  endif()
endforeach()
if(DEFINED OUT_FILE)
  if(NOT EXISTS "${OUT_FILE}")
    message(FATAL_ERROR "${OUT_FILE} was not written")
  endif()
  file(READ "${OUT_FILE}" written)
  if(DEFINED OUT_REGEX AND NOT written MATCHES "${OUT_REGEX}")
    message(FATAL_ERROR "${OUT_FILE} does not match: ${OUT_REGEX}")
  endif()
endif()
