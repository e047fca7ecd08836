# Run wham-planner and check its exit code and output:
#   cmake -DTOOL=... -DINPUT=... [-DARGS=...] -DEXPECT_RC=N [-DEXPECT_ERR=TEXT]
#         [-DEXPECT_OUT_REGEX=RE] -P expect_exit.cmake
separate_arguments(_args UNIX_COMMAND "${ARGS}")
execute_process(COMMAND ${TOOL} ${INPUT} ${_args}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
if(NOT rc STREQUAL "${EXPECT_RC}")
  message(FATAL_ERROR "exit code ${rc}, expected ${EXPECT_RC}\nstdout: ${out}\nstderr: ${err}")
endif()
if(DEFINED EXPECT_ERR AND NOT EXPECT_ERR STREQUAL "")
  string(FIND "${err}" "${EXPECT_ERR}" pos)
  if(pos LESS 0)
    message(FATAL_ERROR "stderr lacks '${EXPECT_ERR}': ${err}")
  endif()
endif()
if(DEFINED EXPECT_OUT_REGEX AND NOT EXPECT_OUT_REGEX STREQUAL "")
  if(NOT out MATCHES "${EXPECT_OUT_REGEX}")
    message(FATAL_ERROR "stdout does not match '${EXPECT_OUT_REGEX}': ${out}")
  endif()
endif()
