// The planar adapter (plugin/plugin_factories.h): PlanarScenarioInfo -> mcb_planar_scenario,
// PlanarStepInput -> mcb_planar_step (the laser's beams and scans passed through as they are),
// mcb_belief -> Belief.
#include <cmath>
#include <limits>
#include <mutex>

#include "mcb/robots/planar/occupancy_grid.h"
#include "mcb/plugin/plugin_factories.h"
#include "plugin/plugin_call.h"

namespace mcb {
namespace {

// What one factory's estimators share: the converted beacons and free cells of the last
// scenario seen (re-converted only if a call brings another map or grid).
struct SharedScenario {
  const BeaconMap* beacon_source = nullptr;
  std::shared_ptr<const std::vector<mcb_beacon>> beacons;
  const OccupancyGrid* grid_source = nullptr;
  bool grid_converted = false;
  std::shared_ptr<const std::vector<std::uint8_t>> free_cells;
};

std::shared_ptr<const std::vector<mcb_beacon>> ConvertBeacons(const BeaconMap* map) {
  auto out = std::make_shared<std::vector<mcb_beacon>>();
  if (map == nullptr) return out;
  for (const Beacon& b : map->beacons) {
    mcb_beacon c{};
    c.id = b.id;
    c.x_m = b.pose.x_m;
    c.y_m = b.pose.y_m;
    c.heading_rad = b.pose.heading_rad;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) c.covariance[3 * r + k] = b.covariance(r, k);
    out->push_back(c);
  }
  return out;
}

// Null when there is no grid or it is rotated into the map frame (not expressible).
std::shared_ptr<const std::vector<std::uint8_t>> ConvertGrid(const OccupancyGrid* grid) {
  if (grid == nullptr || grid->grid_in_map().heading_rad != 0.0) return nullptr;
  auto out = std::make_shared<std::vector<std::uint8_t>>(
      static_cast<std::size_t>(grid->width()) * static_cast<std::size_t>(grid->height()), 0);
  for (int row = 0; row < grid->height(); ++row)
    for (int col = 0; col < grid->width(); ++col)
      (*out)[static_cast<std::size_t>(row) * static_cast<std::size_t>(grid->width()) +
             static_cast<std::size_t>(col)] =
          grid->CellAt(col, row) == OccupancyGrid::Cell::kFree ? 1 : 0;
  return out;
}

class PluginPlanarEstimator : public PlanarEstimator {
 public:
  PluginPlanarEstimator(std::shared_ptr<const PluginEstimator> def,
                        std::shared_ptr<const std::vector<mcb_beacon>> beacons,
                        std::shared_ptr<const std::vector<std::uint8_t>> free_cells,
                        const EstimatorStreams& streams)
      : def_(std::move(def)), beacons_(std::move(beacons)), free_cells_(std::move(free_cells)) {
    rng_.rng = streams.filter;
    init_rng_.rng = streams.init;
  }
  ~PluginPlanarEstimator() override {
    if (created_) plugin_call::Destroy(*def_, state_);
  }
  PluginPlanarEstimator(const PluginPlanarEstimator&) = delete;
  PluginPlanarEstimator& operator=(const PluginPlanarEstimator&) = delete;

  // "" or the error; what create() is given (streams, scenario, its arrays) lives in *this.
  std::string Create(const PlanarScenarioInfo& info, const std::vector<double>& params,
                     std::uint64_t trial) {
    mcb_planar_scenario& s = scenario_;
    s.beacons = beacons_->empty() ? nullptr : beacons_->data();
    s.beacon_count = static_cast<std::uint32_t>(beacons_->size());
    s.camera_x_m = info.camera_in_base.x_m;
    s.camera_y_m = info.camera_in_base.y_m;
    s.camera_heading_rad = info.camera_in_base.heading_rad;
    if (free_cells_ != nullptr && info.grid != nullptr) {
      s.free_cells = free_cells_->data();
      s.grid_width = static_cast<std::uint32_t>(info.grid->width());
      s.grid_height = static_cast<std::uint32_t>(info.grid->height());
      s.grid_resolution_m = info.grid->resolution_m();
      s.grid_origin_x_m = info.grid->origin_x_m() + info.grid->grid_in_map().x_m;
      s.grid_origin_y_m = info.grid->origin_y_m() + info.grid->grid_in_map().y_m;
    }
    s.init_pose[0] = info.init_pose.x_m;
    s.init_pose[1] = info.init_pose.y_m;
    s.init_pose[2] = info.init_pose.heading_rad;
    for (int i = 0; i < 3; ++i) s.init_sigma[i] = info.init_sigma[static_cast<std::size_t>(i)];
    if (!info.laser_angles_rad.empty()) {
      s.laser_angles_rad = info.laser_angles_rad.data();
      s.laser_beam_count = static_cast<std::uint32_t>(info.laser_angles_rad.size());
      s.laser_max_range_m = info.laser_max_range_m;
      s.laser_rate_hz = info.laser_rate_hz;
    }

    mcb_create_args args = plugin_call::CreateArgs(&rng_, &init_rng_, params, trial);
    args.planar = &s;
    std::string error = plugin_call::Create(*def_, args, &state_);
    created_ = error.empty();
    return error;
  }

  StepStatus Step(const PlanarStepInput& in, Belief* out) override {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    mcb_planar_step s{};
    s.index = in.index;
    s.time_s = in.time_s;
    s.dt_s = in.dt_s;
    s.v_cmd_mps = in.v_cmd_mps;
    s.w_cmd_radps = in.w_cmd_radps;
    const bool pose = in.odometry == OdometryKind::kPose;
    s.odometry_kind = pose ? MCB_ODOMETRY_POSE : MCB_ODOMETRY_VELOCITY;
    s.odom_x_m = pose ? in.odom.x_m : nan;
    s.odom_y_m = pose ? in.odom.y_m : nan;
    s.odom_heading_rad = pose ? in.odom.heading_rad : nan;
    s.odom_v_mps = pose ? nan : in.odom_v_mps;
    s.odom_w_radps = pose ? nan : in.odom_w_radps;
    if (sightings_.size() < in.sighting_count) sightings_.resize(in.sighting_count);
    for (std::uint32_t k = 0; k < in.sighting_count; ++k) {
      const PlanarSightingInput& a = in.sightings[k];
      mcb_planar_sighting& b = sightings_[k];
      b.beacon_id = a.id;
      b.kind = a.kind == SightingKind::kPose ? MCB_SIGHTING_POSE : MCB_SIGHTING_RANGE_BEARING;
      b.x_m = a.x_m;
      b.y_m = a.y_m;
      b.heading_rad = a.heading_rad;
      b.range_m = a.range_m;
      b.bearing_rad = a.bearing_rad;
    }
    s.sightings = in.sighting_count > 0 ? sightings_.data() : nullptr;
    s.sighting_count = in.sighting_count;
    s.laser_ranges = in.laser_ranges;
    return plugin_call::Step(*def_, state_, &s, in.index, out);
  }

 private:
  std::shared_ptr<const PluginEstimator> def_;
  std::shared_ptr<const std::vector<mcb_beacon>> beacons_;
  std::shared_ptr<const std::vector<std::uint8_t>> free_cells_;
  mcb_planar_scenario scenario_{};
  mcb_rng rng_, init_rng_;
  void* state_ = nullptr;
  bool created_ = false;
  std::vector<mcb_planar_sighting> sightings_;  // reused every step
};

}  // namespace

PluginPlanarFactory MakePluginPlanarFactory(std::shared_ptr<const PluginEstimator> estimator,
                                            std::vector<double> param_values) {
  MCB_ASSERT(estimator != nullptr && estimator->robot_id == MCB_ROBOT_PLANAR,
             "MakePluginPlanarFactory needs a planar plugin estimator");
  auto shared = std::make_shared<SharedScenario>();
  auto mutex = std::make_shared<std::mutex>();
  return [estimator = std::move(estimator), params = std::move(param_values), shared, mutex](
             const PlanarScenarioInfo& info,
             const EstimatorStreams& streams) -> MadeEstimator<PlanarEstimator> {
    MadeEstimator<PlanarEstimator> made;
    made.error = plugin_call::CheckParamCount(*estimator, params.size());
    if (!made.error.empty()) return made;
    std::shared_ptr<const std::vector<mcb_beacon>> beacons;
    std::shared_ptr<const std::vector<std::uint8_t>> free_cells;
    {
      const std::lock_guard<std::mutex> lock(*mutex);
      if (shared->beacons == nullptr || shared->beacon_source != info.beacons) {
        shared->beacons = ConvertBeacons(info.beacons);
        shared->beacon_source = info.beacons;
      }
      if (!shared->grid_converted || shared->grid_source != info.grid) {
        shared->free_cells = ConvertGrid(info.grid);
        shared->grid_source = info.grid;
        shared->grid_converted = true;
      }
      beacons = shared->beacons;
      free_cells = shared->free_cells;
    }
    auto e = std::make_unique<PluginPlanarEstimator>(estimator, std::move(beacons),
                                                     std::move(free_cells), streams);
    made.error = e->Create(info, params, streams.trial);
    if (made.error.empty()) made.estimator = std::move(e);
    return made;
  };
}

}  // namespace mcb
