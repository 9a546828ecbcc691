# Runs CMD (a |-separated list) and checks its exit status is EXPECT; if NO_FILE is given,
# checks that the file does not exist afterwards.
string(REPLACE "|" ";" args "${CMD}")
execute_process(COMMAND ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL ${EXPECT})
  message(FATAL_ERROR "expected exit status ${EXPECT}, got ${rc}\n${out}\n${err}")
endif()
if(DEFINED NO_FILE AND EXISTS "${NO_FILE}")
  message(FATAL_ERROR "expected no output file, got ${NO_FILE}")
endif()
message(STATUS "exit ${rc} as expected: ${err}")
