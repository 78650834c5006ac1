// "laser": {...} and the time-scaled source carrying the laser (laser_source.h).
#include "robots/planar/laser_source.h"

#include <cmath>
#include <numbers>
#include <utility>

#include "core/field_reader.h"

namespace mcb {
namespace {

class LaserPlanarSource final : public PlanarSource {
 public:
  LaserPlanarSource(std::shared_ptr<const PlanarSource> inner, std::shared_ptr<const LaserSimulator> laser,
                    std::shared_ptr<const DistanceField> distance_field, double speed)
      : inner_(std::move(inner)),
        laser_(std::move(laser)),
        distance_field_(std::move(distance_field)),
        speed_(speed) {}

  std::shared_ptr<const PlanarRun> Generate(std::uint64_t seed, std::uint64_t trial) const override {
    std::shared_ptr<const PlanarRun> run = inner_->Generate(seed, trial);
    if (speed_ == 1.0 || run == nullptr) return run;
    auto out = std::make_shared<PlanarRun>(*run);
    for (PlanarStep& s : out->steps) {
      s.time_s /= speed_;
      s.v_cmd_mps *= speed_;
      s.w_cmd_radps *= speed_;
      s.odom_v_mps *= speed_;  // NaN stays NaN (pose odometry)
      s.odom_w_radps *= speed_;
    }
    return out;
  }
  const BeaconMap& beacons() const override { return inner_->beacons(); }
  const OccupancyGrid* grid() const override { return inner_->grid(); }
  Pose2 camera_in_base() const override { return inner_->camera_in_base(); }
  bool has_truth() const override { return inner_->has_truth(); }
  const MrclamNoiseFit* fitted_noise() const override { return inner_->fitted_noise(); }
  // The bound's noise model is per step and does not depend on time.
  std::vector<StepBound> Bound(const PlanarRun& run) const override { return inner_->Bound(run); }
  const LaserSimulator* laser() const override { return laser_.get(); }
  std::shared_ptr<const DistanceField> distance_field() const override { return distance_field_; }

 private:
  std::shared_ptr<const PlanarSource> inner_;
  std::shared_ptr<const LaserSimulator> laser_;
  std::shared_ptr<const DistanceField> distance_field_;
  double speed_;
};

}  // namespace

std::optional<InputError> ReadLaserParams(const nlohmann::json& laser, const std::string& pointer,
                                          LaserParams* out) {
  FieldReader r(laser, pointer);
  LaserParams& p = *out;
  r.Int("beams", &p.beams, 1, 100000);
  r.Double("fov_rad", &p.fov_rad, 1e-6, 2.0 * std::numbers::pi);
  r.Double("max_range_m", &p.max_range_m, 1e-3, 1000.0);
  r.Double("rate_hz", &p.rate_hz, 1e-3, 1000.0);
  r.Double("sigma_hit_m", &p.sigma_hit_m, 0.0, 100.0);
  r.Double("z_hit", &p.z_hit, 0.0, 1000.0);
  r.Double("z_short", &p.z_short, 0.0, 1000.0);
  r.Double("z_max", &p.z_max, 0.0, 1000.0);
  r.Double("z_rand", &p.z_rand, 0.0, 1000.0);
  r.Double("lambda_short_per_m", &p.lambda_short_per_m, 0.0, 1000.0);
  if (!r.failed() && !(p.z_hit + p.z_short + p.z_max + p.z_rand > 0.0))
    r.Fail("z_hit", "z_hit + z_short + z_max + z_rand = 0; the beam model's mixture needs a weight > 0");
  return r.Finish();
}

std::shared_ptr<const PlanarSource> MakeLaserPlanarSource(std::shared_ptr<const PlanarSource> inner,
                                                          std::shared_ptr<const LaserSimulator> laser,
                                                          std::shared_ptr<const DistanceField> distance_field,
                                                          double speed) {
  return std::make_shared<LaserPlanarSource>(std::move(inner), std::move(laser),
                                             std::move(distance_field), speed);
}

}  // namespace mcb
