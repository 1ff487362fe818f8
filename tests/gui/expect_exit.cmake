# Runs COMMAND (a ;-list) and fails unless it exits with EXIT_CODE and its stderr matches
# STDERR_REGEX: a station command-line test checks the status and the reason together.
#   cmake -DCOMMAND="prog;arg" -DEXIT_CODE=2 -DSTDERR_REGEX="..." -P expect_exit.cmake
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE code ERROR_VARIABLE stderr OUTPUT_VARIABLE stdout
                TIMEOUT 60)
if(NOT "${code}" STREQUAL "${EXIT_CODE}")
  message(FATAL_ERROR "exit status ${code}, expected ${EXIT_CODE}\nstderr: ${stderr}")
endif()
if(NOT stderr MATCHES "${STDERR_REGEX}")
  message(FATAL_ERROR "stderr does not match '${STDERR_REGEX}':\n${stderr}")
endif()
