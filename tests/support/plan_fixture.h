#pragma once
// The data root and bundled scenarios every runner-level test plans jobs against.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "mcb/runner/job_spec.h"
#include "mcb/runner/monte_carlo.h"
#include "support/build_context.h"

namespace mcb::testing {

// Plans with the test binary's one DataCache (support/build_context.h), as the service plans
// every job with one: each bundled input is read and fitted once for all the binary's tests.
class PlanFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    auto root = DataRoot::Find("");
    ASSERT_TRUE(root.ok()) << Describe(root.error());
    data_ = std::make_unique<DataRoot>(*root);
    auto catalog = ScenarioCatalog::Load(ScenarioCatalog::DefaultDir());
    ASSERT_TRUE(catalog.ok()) << Describe(catalog.error());
    catalog_ = std::make_unique<ScenarioCatalog>(*catalog);
  }
  Expected<JobPlan> TryPlan(const std::string& spec, const JobLimits& limits = {}) const {
    return PlanJob(spec, *data_, *catalog_, limits, TestDataCache());
  }
  // SPEC planned (a failure is a test failure, and an empty result) and run on THREADS threads.
  JobResult PlanAndRun(const std::string& spec, int threads = 2) const {
    auto plan = TryPlan(spec);
    EXPECT_TRUE(plan.ok()) << Describe(plan.error());
    if (!plan.ok()) return {};
    RunOptions o;
    o.threads = threads;
    return RunJob(*plan, o);
  }
  // The error SPEC is refused with (that it plans is a test failure).
  InputError PlanError(const std::string& spec) const {
    auto plan = TryPlan(spec);
    EXPECT_FALSE(plan.ok());
    return plan.ok() ? InputError{} : plan.error();
  }
  std::unique_ptr<DataRoot> data_;
  std::unique_ptr<ScenarioCatalog> catalog_;
};

}  // namespace mcb::testing
