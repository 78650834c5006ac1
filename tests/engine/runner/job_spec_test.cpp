// Spec validation that needs no robot: the checks PlanJob makes before building any point.
#include "mcb/runner/job_spec.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "mcb/runner/comparison.h"
#include "mcb/runner/monte_carlo.h"
#include "mcb/runner/result_json.h"
#include "support/plan_fixture.h"

namespace mcb {
namespace {

class JobSpecTest : public testing::PlanFixture {
 protected:
  InputError Fails(const std::string& spec, JobLimits limits = {}) {
    auto plan = TryPlan(spec, limits);
    EXPECT_FALSE(plan.ok()) << spec;
    return plan.ok() ? InputError{} : plan.error();
  }
};

TEST_F(JobSpecTest, MalformedJsonGivesLineAndColumn) {
  const InputError e = Fails("{\"version\": 1,\n  \"name\": x}");
  EXPECT_EQ(e.where, "line 2, column 11");
  EXPECT_EQ(e.code, "malformed_json");
}

TEST_F(JobSpecTest, VersionIsRequiredAndMustBeOne) {
  EXPECT_EQ(Fails(R"({"scenario": "rail-training1"})").where, "/version");
  const InputError e = Fails(R"({"version": 2, "scenario": "rail-training1"})");
  EXPECT_EQ(e.where, "/version");
  EXPECT_NE(e.message.find("value 2"), std::string::npos);
}

TEST_F(JobSpecTest, UnknownTopLevelFieldSuggestsTheKnownOne) {
  const InputError e = Fails(R"({"version": 1, "trails": 10, "scenario": "rail-training1"})");
  EXPECT_EQ(e.where, "/trails");
  EXPECT_NE(e.message.find("did you mean \"trials\"?"), std::string::npos);
}

TEST_F(JobSpecTest, WrongTypesAndRangesNameTheField) {
  EXPECT_EQ(Fails(R"({"version": 1, "trials": "ten", "scenario": "x"})").where, "/trials");
  EXPECT_EQ(Fails(R"({"version": 1, "trials": 0, "scenario": "x"})").where, "/trials");
  EXPECT_EQ(Fails(R"({"version": 1, "seed": -1, "scenario": "x", "filter": {}})").where, "/seed");
  EXPECT_EQ(Fails(R"({"version": 1, "threads": 0, "scenario": "x"})").where, "/threads");
  EXPECT_EQ(Fails(R"({"version": 1, "scenario": 5})").where, "/scenario");
  EXPECT_EQ(Fails(R"({"version": 1, "metrics": ["position_rmse", "rmse_pos"], "scenario": "x"})").where,
            "/metrics/1");
}

TEST_F(JobSpecTest, UnknownScenarioAndRobotAreRejectedByName) {
  const InputError e = Fails(R"({"version": 1, "scenario": "no-such-scenario", "filter": {}})");
  EXPECT_EQ(e.where, "/scenario");
  EXPECT_NE(e.message.find("unknown scenario \"no-such-scenario\""), std::string::npos);
  const InputError r = Fails(R"({"version": 1, "scenario": {"robot": "rial"}, "filter": {}})");
  EXPECT_EQ(r.where, "/scenario/robot");
  EXPECT_NE(r.message.find("did you mean \"rail\"?"), std::string::npos);
  EXPECT_EQ(Fails(R"({"version": 1, "scenario": {"robot": "rail"}})").where, "/filter");
}

TEST_F(JobSpecTest, OversizedJobsAreRejectedWithTheLimitNamed) {
  JobLimits limits;
  limits.max_trials = 100;
  const InputError e = Fails(R"({"version": 1, "trials": 101, "scenario": "x"})", limits);
  EXPECT_NE(e.message.find("100"), std::string::npos);
  limits.max_total_trials = 50;
  limits.max_trials = 1000;
  const InputError total = Fails(R"({"version": 1, "trials": 20, "scenario": {"robot": "rail"}, "filter": {},
      "sweep": {"method": "grid", "parameters": {"filter.x": {"values": [1, 2, 3]}}}})", limits);
  EXPECT_EQ(total.code, "too_large");
  limits.max_spec_bytes = 10;
  EXPECT_EQ(Fails(R"({"version": 1, "scenario": "x"})", limits).code, "too_large");
}

TEST_F(JobSpecTest, TotalParticleStepsOverTheLimitAreRejected) {
  JobLimits limits;
  limits.max_particle_steps = 1e8;  // lab-recorded: 3511 steps x 1000 particles = 3.5e6 per trial
  const std::string spec = R"({"version": 1, "scenario": "lab-recorded", "trials": TRIALS,
      "filter": {"type": "particle", "particles": 1000}})";
  auto small = spec, large = spec;
  small.replace(small.find("TRIALS"), 6, "20");
  large.replace(large.find("TRIALS"), 6, "40");
  EXPECT_TRUE(TryPlan(small, limits).ok());
  const InputError e = Fails(large, limits);
  EXPECT_EQ(e.code, "too_large");
  EXPECT_NE(e.message.find("particle-steps"), std::string::npos) << e.message;
}

TEST_F(JobSpecTest, EveryBundledScenarioPlansWithItsDefaultFilter) {
  ASSERT_GE(catalog_->entries().size(), 7u);
  for (const auto& e : catalog_->entries()) {
    std::string filter;
    if (e.recommended_filter_json.empty())
      filter = e.robot == "rail" ? R"(, "filter": {"type": "ekf"})" : R"(, "filter": {"type": "particle"})";
    auto plan = TryPlan(R"({"version": 1, "scenario": ")" + e.name + "\"" + filter + "}");
    EXPECT_TRUE(plan.ok()) << e.name << ": " << (plan.ok() ? "" : Describe(plan.error()));
  }
}

TEST_F(JobSpecTest, EveryBundledJobSpecPlans) {
  int n = 0;
  for (const auto& f : std::filesystem::directory_iterator(ScenarioCatalog::DefaultDir() / "jobs")) {
    std::ifstream in(f.path());
    std::stringstream text;
    text << in.rdbuf();
    auto plan = TryPlan(text.str());
    EXPECT_TRUE(plan.ok()) << f.path() << ": " << (plan.ok() ? "" : Describe(plan.error()));
    ++n;
  }
  EXPECT_GE(n, 5);
}

constexpr const char* kParticleOrEkf = R"({"version": 1, "scenario": "lab-sim", "trials": 2, "seed": 3,
    "filter": {"type": "particle", "particles": 100},
    "sweep": {"method": "list", "points": [{"filter.particles": 150}, %s]}})";

std::string WithPoint(const std::string& point) {
  std::string spec = kParticleOrEkf;
  spec.replace(spec.find("%s"), 2, point);
  return spec;
}

TEST_F(JobSpecTest, ListPointGivingAWholeFilterSwitchesTheFilterTypeAndIsPairedWithTheReference) {
  auto plan = TryPlan(WithPoint(R"({"filter": {"type": "ekf", "gate_nis": 9}})"));
  ASSERT_TRUE(plan.ok()) << Describe(plan.error());
  ASSERT_EQ(plan->points.size(), 2u);
  using Params = std::vector<std::pair<std::string, std::string>>;
  EXPECT_EQ(plan->points[1].params, (Params{{"filter", R"({"gate_nis":9,"type":"ekf"})"}}));
  EXPECT_EQ(nlohmann::json::parse(plan->points[1].filter_json)["type"], "ekf");
  RunOptions options;
  options.threads = 2;
  const JobResult result = RunJob(*plan, options);
  ASSERT_EQ(result.points.size(), 2u);
  for (const auto& p : result.points) {
    ASSERT_EQ(p.outcomes.size(), 2u);
    for (const auto& o : p.outcomes) EXPECT_TRUE(std::isfinite(o.Get(Metric::kPositionRmse)));
  }
  EXPECT_TRUE(std::isfinite(result.points[0].outcomes[0].Get(Metric::kResamples)));   // particle filter
  EXPECT_TRUE(std::isnan(result.points[1].outcomes[0].Get(Metric::kResamples)));      // EKF
  EXPECT_EQ(Paired(result.points[1], result.points[0], Metric::kPositionRmse).n, 2u);
  const auto doc = nlohmann::json::parse(ResultToJson(result));
  EXPECT_EQ(doc["points"][1]["params"]["filter"]["type"], "ekf");
  EXPECT_EQ(doc["points"][1]["params"]["filter"]["gate_nis"], 9);
  EXPECT_TRUE(doc["points"][1]["paired"].contains("position_rmse"));
}

// A CSV line split by RFC 4180 (quoted fields, doubled quotes), as a spreadsheet reads it.
std::vector<std::string> CsvFields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      fields.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

TEST_F(JobSpecTest, TrialsCsvHasAColumnPerSweptParameterAndQuotesAWholeFilter) {
  auto plan = TryPlan(WithPoint(R"({"filter": {"type": "ekf", "gate_nis": 9}})"));
  ASSERT_TRUE(plan.ok()) << Describe(plan.error());
  std::istringstream csv(TrialsToCsv(RunJob(*plan, RunOptions{})));
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  const std::vector<std::string> header = CsvFields(line);
  ASSERT_GE(header.size(), 4u);
  EXPECT_EQ(header[2], "filter.particles");
  EXPECT_EQ(header[3], "filter");
  int rows = 0;
  while (std::getline(csv, line)) {
    const std::vector<std::string> f = CsvFields(line);
    ASSERT_EQ(f.size(), header.size()) << line;
    if (f[0] == "0") {
      EXPECT_EQ(f[2], "150");
      EXPECT_EQ(f[3], "");
    } else {
      EXPECT_EQ(f[2], "");
      EXPECT_EQ(nlohmann::json::parse(f[3]), nlohmann::json::parse(R"({"type": "ekf", "gate_nis": 9})"));
    }
    ++rows;
  }
  EXPECT_EQ(rows, 4);  // two points, two trials each
}

TEST_F(JobSpecTest, ABadFilterInsideAListPointIsNamedAtThatPointsFilter) {
  InputError e = Fails(WithPoint(R"({"filter": {"type": "ekf", "gate_nis": -1}})"));
  EXPECT_EQ(e.where, "/sweep/points/1/filter/gate_nis") << Describe(e);
  e = Fails(WithPoint(R"({"filter": {"type": "ekf", "particles": 100}})"));  // a particle field
  EXPECT_EQ(e.where, "/sweep/points/1/filter/particles") << Describe(e);
  e = Fails(WithPoint(R"({"filter": "ekf"})"));
  EXPECT_EQ(e.where, "/sweep/points/1/filter") << Describe(e);
}

}  // namespace
}  // namespace mcb
