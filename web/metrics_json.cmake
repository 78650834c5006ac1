# cmake -DMCBENCH=<binary> -DOUT=<file> -P metrics_json.cmake: writes `mcbench metrics --json`.
execute_process(COMMAND ${MCBENCH} metrics --json OUTPUT_FILE ${OUT}.tmp RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${MCBENCH} metrics --json failed (${rc})")
endif()
file(RENAME ${OUT}.tmp ${OUT})
