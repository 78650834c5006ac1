# Runner, spec and sweep tests (no robot needed).
mcb_add_test(mcb_runner_tests
  engine/runner/sweep_test.cpp
  engine/runner/job_spec_test.cpp
  engine/runner/filter_listing_test.cpp
  engine/runner/spec_input_test.cpp
)
mcb_add_test(mcb_runner_e2e_tests
  engine/runner/monte_carlo_test.cpp
  LABELS e2e
)
mcb_add_test(mcb_cli_tests
  cli/cli_test.cpp
  cli/cli_input_test.cpp
  LABELS e2e
)
add_dependencies(mcb_cli_tests mcbench)
