# Plots and offline reports (engine/include/mcb/report) on real results and traces.
mcb_add_test(mcb_report_tests
  engine/report/result_plots_test.cpp
  engine/report/trace_plots_test.cpp
  engine/report/report_html_test.cpp
  LIBS nlohmann_json::nlohmann_json
)

# `mcbench report`, `mcbench gate --html` and the command-line fixes of issue #11, end to end.
mcb_add_test(mcb_report_cli_tests
  cli/report_cli_test.cpp
  cli/newcomer_cli_test.cpp
  LIBS nlohmann_json::nlohmann_json
)
add_dependencies(mcb_report_cli_tests mcbench)
