#pragma once
// The data root and bundled scenarios every runner-level test plans jobs against.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "mcb/runner/job_spec.h"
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
  std::unique_ptr<DataRoot> data_;
  std::unique_ptr<ScenarioCatalog> catalog_;
};

}  // namespace mcb::testing
