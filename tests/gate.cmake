# The regression gate (engine/include/mcb/gate) on real results, and `mcbench gate` end to end.
mcb_add_test(mcb_gate_tests
  engine/gate/gate_options_test.cpp
  engine/gate/two_sample_test.cpp
  engine/gate/gate_test.cpp
  engine/gate/gate_report_test.cpp
  engine/gate/gate_cli_test.cpp
  LIBS nlohmann_json::nlohmann_json
)
add_dependencies(mcb_gate_tests mcbench)
