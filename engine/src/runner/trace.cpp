#include "mcb/runner/trace.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

namespace mcb {
namespace {

class CsvTraceSink : public StepSink {
 public:
  CsvTraceSink(std::ostringstream* out, int components, TrialMap* map)
      : out_(out), components_(components), map_(map) {}
  void OnMap(const TrialMap& m) override {
    if (map_ != nullptr) *map_ = m;
  }
  void OnStep(const StepRecord& r) override {
    *out_ << r.step << ',' << Fmt(r.time_s) << ',' << (r.has_truth ? 1 : 0);
    for (const auto* a : {&r.truth, &r.estimate, &r.sigma})
      for (int c = 0; c < components_; ++c) *out_ << ',' << Fmt((*a)[c]);
    *out_ << ',' << Fmt(r.position_error_m) << ',' << Fmt(r.heading_error_rad) << ','
          << Fmt(r.nees) << ',' << r.nees_dof << ',' << Fmt(r.nis) << ',' << r.nis_dof << ','
          << r.measurements_used << ',' << r.measurements_rejected << ',' << (r.resampled ? 1 : 0)
          << ',' << (r.recovered ? 1 : 0) << ',' << Fmt(r.ess) << ',' << r.particles;
    *out_ << ',' << Fmt(r.bound_position_sigma_m) << ',' << Fmt(r.bound_heading_sigma_rad);
    for (int c = 0; c < components_; ++c) *out_ << ',' << Fmt(r.odometry[c]);  // odom_<c>
    *out_ << '\n';
  }

 private:
  static std::string Fmt(double v) {
    if (!std::isfinite(v)) return "";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
  }
  std::ostringstream* out_;
  int components_;
  TrialMap* map_;
};

}  // namespace

Expected<std::string> TraceTrial(const JobPlan& plan, std::size_t point, std::uint64_t trial,
                                 TrialMap* map) {
  if (point >= plan.points.size())
    return InputError{"--point", "point " + std::to_string(point) + " does not exist; the job has " +
                                     std::to_string(plan.points.size()) + " point(s), 0.." +
                                     std::to_string(plan.points.size() - 1)};
  if (trial >= static_cast<std::uint64_t>(plan.trials))
    return InputError{"--trial", "trial " + std::to_string(trial) + " does not exist; the job has " +
                                     std::to_string(plan.trials) + " trial(s), 0.." +
                                     std::to_string(plan.trials - 1)};
  const PointPlan& p = plan.points[point];
  const std::string robot = nlohmann::json::parse(p.scenario_json).value("robot", "");
  const std::vector<std::string> comps = robot == "rail" ? std::vector<std::string>{"x_m", "v_mps"}
                                                         : std::vector<std::string>{"x_m", "y_m", "heading_rad"};
  std::ostringstream out;
  out << "step,time_s,has_truth";
  for (const char* prefix : {"truth_", "est_", "sigma_"})
    for (const auto& c : comps) out << ',' << prefix << c;
  out << ",position_error_m,heading_error_rad,nees,nees_dof,nis,nis_dof,used,rejected,resampled,"
         "recovered,ess,particles";
  out << ",bound_position_sigma_m,bound_heading_sigma_rad";
  for (const auto& c : comps) out << ",odom_" << c;
  out << '\n';
  if (map != nullptr) *map = TrialMap{};
  CsvTraceSink sink(&out, static_cast<int>(comps.size()), map);
  const TrialOutcome o = p.runner->Run(TrialContext{plan.seed, trial}, &sink);
  if (o.error) return InputError{"trial " + std::to_string(trial), o.error_message, "trial_error"};
  return out.str();
}

}  // namespace mcb
