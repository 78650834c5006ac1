#pragma once
// The built-in planar filters work on the run's own records (PlanarStep, BeaconSighting). This
// gives them those for any PlanarStepInput: the raw pointers when the loop passed them, else a
// copy rebuilt from the input's fields (pose odometry and pose sightings only).
#include <string>
#include <vector>

#include "mcb/robots/planar/planar_estimator.h"

namespace mcb {

class RawPlanarInput {
 public:
  // Reads one step; false (and *error set) when the input cannot be given in the raw form.
  bool Read(const PlanarStepInput& in, std::string* error) {
    if (in.raw_step != nullptr) {
      step_ = *in.raw_step;
    } else {
      if (in.odometry != OdometryKind::kPose) {
        *error = "this filter needs pose odometry (the source gives velocities)";
        return false;
      }
      step_ = PlanarStep{};
      step_.time_s = in.time_s;
      step_.v_cmd_mps = in.v_cmd_mps;
      step_.w_cmd_radps = in.w_cmd_radps;
      step_.odom = in.odom;
    }
    count_ = static_cast<int>(in.sighting_count);
    if (in.raw_sightings != nullptr || count_ == 0) {
      sightings_ = in.raw_sightings;
      return true;
    }
    own_.resize(in.sighting_count);
    for (std::uint32_t k = 0; k < in.sighting_count; ++k) {
      const PlanarSightingInput& z = in.sightings[k];
      if (z.kind != SightingKind::kPose) {
        *error = "this filter needs full-pose sightings (the source gives range and bearing)";
        return false;
      }
      own_[k] = BeaconSighting{z.id, z.x_m, z.y_m, z.heading_rad};
    }
    sightings_ = own_.data();
    return true;
  }
  const PlanarStep& step() const { return step_; }
  const BeaconSighting* sightings() const { return sightings_; }
  int count() const { return count_; }

 private:
  PlanarStep step_;
  const BeaconSighting* sightings_ = nullptr;
  int count_ = 0;
  std::vector<BeaconSighting> own_;
};

}  // namespace mcb
