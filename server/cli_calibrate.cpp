// `mcbench calibrate [--data ROOT] [-o models.json] [--calibration PATH] [--motion PATH]
//                    [--outlier-rule irls|modified_z] [--fit lm|gradient_descent]
//                    [--drift-model per_metre|absolute|proportional]`
// Fits the rail sensor models (calibration run) and motion model (training run), detects the
// sensor delays, prints the report and optionally writes the models file that a rail
// scenario's `"models"` field reads. Exit 0 ok, 2 bad arguments or data.
#include <cstdio>
#include <fstream>
#include <string>

#include "cli_args.h"
#include "cli_common.h"
#include "commands.h"
#include "mcb/robots/rail/calib/rail_calibration.h"
#include "mcb/core/data_root.h"
#include "mcb/robots/rail/rail_log.h"
#include "mcb/robots/rail/rail_models_json.h"

namespace mcb::cli {
namespace {

constexpr const char* kCalibrateUsage =
    "usage: mcbench calibrate [--data ROOT] [-o models.json] [--calibration PATH]\n"
    "                         [--motion PATH] [--outlier-rule irls|modified_z]\n"
    "                         [--fit lm|gradient_descent]\n"
    "                         [--drift-model per_metre|absolute|proportional]\n"
    "  PATHs are relative to the data root (defaults enmt482/rail/calibration.csv and\n"
    "  enmt482/rail/training1.csv)\n"
    "       mcbench calibrate --robot planar [--data ROOT] [--run PATH] [--beacons PATH]\n"
    "  reports the planar run's reference cleaning, camera offset and noise fit\n"
    "       mcbench calibrate --robot planar --dataset DIR --subject N [--fit-subjects A,B]\n"
    "                         [--odometry-response delay|first_order] [--data ROOT]\n"
    "  reports an MRCLAM robot's noise fit as its scenario's filters get it (fitted on the\n"
    "  dataset's other robots unless --fit-subjects), and the robot's own fit beside it\n";

int Fail(const InputError& e) {
  PrintError("calibrate", Describe(e));
  return kExitBadInput;
}

Expected<RailLog> Load(const DataRoot& root, const std::string& rel, const char* flag) {
  auto path = root.ResolveFile(rel, flag);
  if (!path) return path.error();
  if (auto err = root.VerifyAgainstManifest(*path)) return *err;
  return ReadRailLog(*path, path->filename().string());
}

}  // namespace

int CalibrateCommand(int argc, char** argv, int first) {
  std::string error;
  auto args = Args::Parse(argc, argv, first,
                          {{"data", 0, true}, {"output", 'o', true}, {"calibration", 0, true},
                           {"motion", 0, true}, {"outlier-rule", 0, true}, {"fit", 0, true},
                           {"drift-model", 0, true}, {"robot", 0, true}, {"run", 0, true}, {"beacons", 0, true},
                           {"dataset", 0, true}, {"subject", 0, true}, {"fit-subjects", 0, true},
                           {"odometry-response", 0, true}, {"help", 'h', false}},
                          &error);
  if (!args) {
    std::fprintf(stderr, "mcbench calibrate: %s\n%s", Printable(error).c_str(), kCalibrateUsage);
    return kExitBadInput;
  }
  if (args->Has("help")) {
    std::fputs(kCalibrateUsage, stdout);
    return kExitOk;
  }
  if (args->Get("robot", "rail") == "planar")
    return args->Has("dataset") ? MrclamCalibrateReport(*args) : PlanarCalibrateReport(*args);
  if (args->Get("robot", "rail") != "rail") {
    std::fprintf(stderr, "mcbench calibrate: --robot expects rail or planar, got \"%s\"\n",
                 Printable(args->Get("robot")).c_str());
    return kExitBadInput;
  }
  for (const char* planar_only : {"dataset", "subject", "fit-subjects", "odometry-response", "run",
                                  "beacons"})
    if (args->Has(planar_only))
      return Fail({std::string("--") + planar_only, "is a planar option; add --robot planar"});
  if (!args->positionals().empty()) {
    std::fprintf(stderr, "mcbench calibrate: unexpected argument '%s'\n%s",
                 Printable(args->positionals()[0]).c_str(), kCalibrateUsage);
    return kExitBadInput;
  }
  RailCalibrationOptions options;
  const std::string rule = args->Get("outlier-rule", "irls");
  if (rule == "irls" || rule == "huber") {
    options.fit.rule = OutlierRule::kIrls;
  } else if (rule == "modified_z") {
    options.fit.rule = OutlierRule::kModifiedZ;
  } else {
    return Fail({"--outlier-rule", "unknown value \"" + rule + "\"; expected irls or modified_z"});
  }
  const std::string fit = args->Get("fit", "lm");
  if (fit == "lm") {
    options.fit.method = FitMethod::kLevenbergMarquardt;
  } else if (fit == "gradient_descent") {
    options.fit.method = FitMethod::kGradientDescent;
  } else {
    return Fail({"--fit", "unknown value \"" + fit + "\"; expected lm or gradient_descent"});
  }
  const std::string drift = args->Get("drift-model", RailDriftName(options.motion.drift));
  bool drift_known = false;
  for (RailDrift d : {RailDrift::kAbsolute, RailDrift::kPerMetre, RailDrift::kProportional}) {
    if (drift == RailDriftName(d)) {
      options.motion.drift = d;
      drift_known = true;
    }
  }
  if (!drift_known)
    return Fail({"--drift-model",
                 "unknown value \"" + drift + "\"; expected per_metre, absolute or proportional"});
  auto root = DataRoot::Find(args->Get("data"));
  if (!root) return Fail(root.error());
  auto calibration =
      Load(*root, args->Get("calibration", "enmt482/rail/calibration.csv"), "--calibration");
  if (!calibration) return Fail(calibration.error());
  auto motion = Load(*root, args->Get("motion", "enmt482/rail/training1.csv"), "--motion");
  if (!motion) return Fail(motion.error());
  auto models = CalibrateRail(*calibration, *motion, options);
  if (!models) return Fail(models.error());
  std::fputs(RailCalibrationReport(*models).c_str(), stdout);
  if (args->Has("output")) {
    const std::string out = args->Get("output");
    std::ofstream f(out, std::ios::binary);
    f << RailModelsToJson(*models);
    if (!f) {
      std::fprintf(stderr, "mcbench calibrate: cannot write %s\n", Printable(out).c_str());
      return kExitFailure;
    }
    std::printf("models written to %s\n", out.c_str());
  }
  return kExitOk;
}

}  // namespace mcb::cli
