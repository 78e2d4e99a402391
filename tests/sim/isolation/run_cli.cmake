# run_cli.cmake - runs EXE with ARGS (a ;-list), checks the exit code and that the output matches EXPECT_REGEX.
execute_process(COMMAND ${EXE} ${ARGS} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err
                TIMEOUT 120)
set(all "${out}${err}")
message("${all}")
if(NOT code STREQUAL "${EXPECT_CODE}")
  message(FATAL_ERROR "kobuki-studio ${ARGS} exited with ${code}, expected ${EXPECT_CODE}")
endif()
if(NOT all MATCHES "${EXPECT_REGEX}")
  message(FATAL_ERROR "the output of kobuki-studio ${ARGS} does not match '${EXPECT_REGEX}'")
endif()
