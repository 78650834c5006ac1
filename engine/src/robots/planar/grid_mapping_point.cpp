// The grid-mapping filter type (grid_mapping_point.h; the trials: grid_mapping_trial.h).
#include "robots/planar/grid_mapping_point.h"

#include "mcb/robots/planar/grid_mapping_trial.h"
#include "core/field_reader.h"
#include "runner/bound_params.h"
#include "robots/planar/planar_point.h"
#include "robots/planar/planar_source_builder.h"

namespace mcb {
namespace {

BoundTable<GridMappingParams> GridMappingTable() {
  using P = GridMappingParams;
  BoundTable<P> t;
  t.Enum<MapPoseSource>("pose_source", [](P& p) -> MapPoseSource& { return p.pose_source; },
                        {{"truth", MapPoseSource::kTruth},
                         {"odometry", MapPoseSource::kOdometry},
                         {"estimate", MapPoseSource::kEstimate}},
                        "where the scans are placed: the simulated truth, the odometry alone, or the "
                        "per-step estimate of the filter object in \"estimator\"");
  t.Double("hit_probability", [](P& p) -> double& { return p.mapper.hit_probability; }, 0.5001, 0.9999,
           "", "inverse sensor model: occupancy of the cell half a cell behind a beam's end point (OctoMap's 0.7)");
  t.Double("miss_probability", [](P& p) -> double& { return p.mapper.miss_probability; }, 0.0001, 0.4999,
           "", "inverse sensor model: occupancy of a cell a beam passes through (OctoMap's 0.4)");
  t.Double("clamp_min", [](P& p) -> double& { return p.mapper.clamp_min; }, 0.0001, 0.4999, "",
           "lower clamp of a cell's occupancy probability (OctoMap's)");
  t.Double("clamp_max", [](P& p) -> double& { return p.mapper.clamp_max; }, 0.5001, 0.9999, "",
           "upper clamp of a cell's occupancy probability (OctoMap's)");
  t.Double("occupied_thresh", [](P& p) -> double& { return p.thresholds.occupied; }, 0, 1, "",
           "built map: p above this is occupied (map_server's default)");
  t.Double("free_thresh", [](P& p) -> double& { return p.thresholds.free; }, 0, 1, "",
           "built map: p below this is free (map_server's default)");
  t.Double("rpe_delta_s", [](P& p) -> double& { return p.rpe_delta_s; }, 1e-3, 1e6, "s",
           "rpe_rmse: the interval of the relative pose error (Sturm et al. 2012)");
  t.Enum<MapAlignment>("map_alignment", [](P& p) -> MapAlignment& { return p.alignment; },
                       {{"trajectory", MapAlignment::kTrajectory}, {"none", MapAlignment::kNone}},
                       "where the map metrics score the built map: \"trajectory\", after the rigid motion that best aligns the poses it was built at with the truth's (ate_rmse's alignment); \"none\", in the frame it was built in");
  return t;
}

}  // namespace

FilterInfo GridMappingFilterInfo() {
  return FilterInfo{"planar", "grid-mapping",
                    "log-odds occupancy mapping of simulated laser scans from a pose source, scored "
                    "against the truth map (Thrun et al. 2005, ch. 9)",
                    GridMappingTable().Describe(GridMappingParams{}), "built-in", nullptr, {}};
}

Expected<TrialRunnerPtr> BuildGridMappingPoint(const nlohmann::json& scenario,
                                               const nlohmann::json& filter, const BuildContext& ctx) {
  GridMappingParams p;
  FieldReader r(filter, "/filter");
  r.Accept("type");
  GridMappingTable().ReadInto(r, &p);
  if (!r.failed() && !(p.thresholds.free < p.thresholds.occupied))
    r.Fail("free_thresh", "free_thresh = " + Num(p.thresholds.free) + " must be < occupied_thresh = " +
                              Num(p.thresholds.occupied));
  r.Accept("estimator");
  const nlohmann::json* estimator_json = r.Raw("estimator");
  const bool estimate = p.pose_source == MapPoseSource::kEstimate;
  if (!r.failed() && estimate && estimator_json == nullptr)
    r.Fail("pose_source", "pose_source \"estimate\" needs \"estimator\": a planar filter object, "
                          "e.g. {\"type\": \"particle\", \"particles\": 500}");
  if (!r.failed() && !estimate && estimator_json != nullptr)
    r.Fail("estimator", "\"estimator\" is used only with pose_source \"estimate\"");
  if (!r.failed() && estimate && (!estimator_json->is_object() ||
                                  estimator_json->value("type", "") == "grid-mapping"))
    r.Fail("estimator", "expected a planar filter object (not \"grid-mapping\"), got " +
                            ShortDump(*estimator_json));
  if (auto err = r.Finish()) return *err;
  TrialRunnerPtr estimator;
  if (estimate) {
    auto built = BuildPlanarPoint(scenario, *estimator_json, ctx);
    if (!built) {  // the filter readers name "/filter/...": this filter is "/filter/estimator/..."
      InputError e = built.error();
      if (e.where.rfind("/filter", 0) == 0) e.where = "/filter/estimator" + e.where.substr(7);
      return e;
    }
    estimator = *built;
  }
  auto source = BuildPlanarSource(scenario, ctx);
  if (!source) return source.error();
  return MakeGridMappingTrialRunner(*source, p, std::move(estimator));
}

}  // namespace mcb
