#pragma once
// Real results for the gate tests: small rail-sim EKF jobs planned and run through
// PlanJob/RunJob and round-tripped through ResultToJson/ResultFromJson exactly as `mcbench gate`
// reads them from files. Each spec runs once per test binary (cached by spec text).
#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <string>

#include "mcb/core/data_cache.h"
#include "mcb/runner/job_spec.h"
#include "mcb/runner/monte_carlo.h"
#include "mcb/runner/result_json.h"

namespace mcb::testing {

// A rail-sim EKF spec with `filter_extra` spliced into the filter object (", \"sigma_scale\": 4").
inline std::string RailSpec(std::uint64_t seed, const std::string& filter_extra = "",
                            const std::string& sweep = "", int trials = 20) {
  return R"({"version": 1, "name": "gate-test", "scenario": {"robot": "rail", "source":
            {"type": "simulated", "profile": "enmt482/rail/training1.csv"}},
            "filter": {"type": "ekf")" + filter_extra + R"(}, "trials": )" + std::to_string(trials) +
         R"(, "seed": )" + std::to_string(seed) + sweep + "}";
}

// The result document (JSON text) of `spec`; fails the test when the spec does not plan.
inline const std::string& ResultText(const std::string& spec) {
  static std::map<std::string, std::string> done;
  static DataCache cache;
  if (auto it = done.find(spec); it != done.end()) return it->second;
  auto root = DataRoot::Find("");
  EXPECT_TRUE(root.ok());
  auto catalog = ScenarioCatalog::Load(ScenarioCatalog::DefaultDir());
  EXPECT_TRUE(catalog.ok());
  std::string text;
  if (root.ok() && catalog.ok()) {
    auto plan = PlanJob(spec, *root, *catalog, JobLimits{}, cache);
    EXPECT_TRUE(plan.ok()) << (plan.ok() ? "" : Describe(plan.error()));
    if (plan.ok()) {
      RunOptions o;
      o.threads = 2;
      text = ResultToJson(RunJob(*plan, o));
    }
  }
  return done.emplace(spec, text).first->second;
}

// The result of `spec` as the gate reads it back from a file.
inline JobResult RunResult(const std::string& spec) {
  auto r = ResultFromJson(ResultText(spec), "test.json");
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : Describe(r.error()));
  return r.ok() ? std::move(*r) : JobResult{};
}

}  // namespace mcb::testing
