# Runner, spec and sweep tests (no robot needed).
mcb_add_test(mcb_runner_tests
  engine/spec/sweep_test.cpp
  engine/runner/job_spec_test.cpp
)
