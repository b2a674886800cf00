# Runs CANARY with DEFECT and passes only when the process fails (non-zero exit) and its output
# holds the sanitizer's report REPORT (a regular expression).
execute_process(COMMAND ${CANARY} ${DEFECT} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "${DEFECT}: exited 0, the sanitizer did not stop it\n${out}${err}")
endif()
if(NOT "${out}${err}" MATCHES "${REPORT}")
  message(FATAL_ERROR "${DEFECT}: exit ${rc} without the report '${REPORT}'\n${out}${err}")
endif()
message(STATUS "${DEFECT}: exit ${rc} with the report '${REPORT}'")
