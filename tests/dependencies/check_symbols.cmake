# cmake -DBINARY=... -DPATTERN=<regex over demangled symbols> -DEXPECT=absent|present -P ...
# Lists the binary's defined symbols with nm and checks that none (absent) or some (present)
# match the pattern.
find_program(NM nm REQUIRED)
execute_process(COMMAND ${NM} -C --defined-only ${BINARY} RESULT_VARIABLE result
                OUTPUT_VARIABLE symbols ERROR_VARIABLE error)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "nm ${BINARY} failed: ${error}")
endif()
string(REGEX MATCHALL "[^\n]*${PATTERN}[^\n]*" matches "${symbols}")
list(LENGTH matches count)
if(EXPECT STREQUAL "absent" AND count GREATER 0)
  list(SUBLIST matches 0 5 first)
  list(JOIN first "\n  " shown)
  message(FATAL_ERROR "${BINARY}: ${count} symbols match '${PATTERN}', e.g.\n  ${shown}")
elseif(EXPECT STREQUAL "present" AND count EQUAL 0)
  message(FATAL_ERROR "${BINARY}: no symbol matches '${PATTERN}' (the check would prove nothing)")
endif()
message(STATUS "${BINARY}: ${count} symbols match '${PATTERN}' (expected ${EXPECT})")
