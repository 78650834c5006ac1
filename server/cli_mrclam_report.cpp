// `mcbench calibrate --robot planar --dataset DIR --subject N [--fit-subjects A,B,..]
// [--odometry-response delay|first_order] [--data ROOT]`: the MRCLAM calibration (mrclam_noise_fit.h) as the filters of that robot's
// scenario get it (fitted on the dataset's other robots unless --fit-subjects names some), and
// the robot's own fit beside it for comparison (not held out, so not what the filters use).
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "cli_args.h"
#include "cli_common.h"
#include "commands.h"
#include "mcb/robots/planar/mrclam_noise_fit.h"
#include "mcb/robots/planar/mrclam_reader.h"
#include "mcb/robots/planar/mrclam_run.h"

namespace mcb::cli {
namespace {

int Fail(const std::string& message) {
  PrintError("calibrate", message);
  return kExitBadInput;
}

std::string Join(const std::vector<int>& v) {
  std::string s;
  for (int x : v) s += (s.empty() ? "" : ",") + std::to_string(x);
  return s;
}

bool Contains(const std::vector<int>& v, int x) {
  for (int y : v)
    if (y == x) return true;
  return false;
}

}  // namespace

int MrclamCalibrateReport(const Args& args) {
  std::string error;
  auto data = LoadDataRoot(args.Get("data"), &error);
  if (!data) return Fail(error);
  if (args.Has("run") || args.Has("beacons"))
    return Fail("--dataset (an MRCLAM dataset) and --run/--beacons (an ENMT482 run) exclude each other");
  const std::string dataset = args.Get("dataset");
  if (!args.Has("subject")) return Fail("--dataset needs --subject N (the robot, 1..5)");
  const auto subject = ParseIntOption("subject", args.Get("subject"), 1, 5, &error);
  if (!subject) return Fail(error);
  auto barcodes = data->ResolveFile(dataset + "/Barcodes.dat", "--dataset");
  if (!barcodes)
    return Fail("--dataset: \"" + dataset + "\" is not an MRCLAM dataset directory under the data "
                "root (no Barcodes.dat): " + barcodes.error().message);
  const std::filesystem::path dir = barcodes->parent_path();
  const std::vector<int> available = MrclamSubjects(dir);
  const int robot = static_cast<int>(*subject);
  if (!Contains(available, robot))
    return Fail("--subject: robot " + std::to_string(robot) + " has no Robot" +
                std::to_string(robot) + "_{Odometry,Measurement,Groundtruth}.dat in " + dataset +
                " (robots there: " + Join(available) + ")");
  std::vector<int> fit_subjects;
  if (args.Has("fit-subjects")) {
    std::stringstream list(args.Get("fit-subjects"));
    std::string item;
    while (std::getline(list, item, ',')) {
      const auto n = ParseIntOption("fit-subjects", item, 1, 5, &error);
      if (!n) return Fail(error);
      if (!Contains(available, static_cast<int>(*n)))
        return Fail("--fit-subjects: robot " + item + " is not in " + dataset + " (robots there: " +
                    Join(available) + ")");
      if (!Contains(fit_subjects, static_cast<int>(*n))) fit_subjects.push_back(static_cast<int>(*n));
    }
    if (fit_subjects.empty()) return Fail("--fit-subjects: expected robots 1..5, e.g. 1,2");
  } else {
    for (int n : available)
      if (n != robot) fit_subjects.push_back(n);
    if (fit_subjects.empty()) fit_subjects.push_back(robot);
  }
  std::vector<MrclamRecording> recordings;
  for (int n : available) {
    if (n != robot && !Contains(fit_subjects, n)) continue;
    for (const char* kind : {"Odometry", "Measurement", "Groundtruth"})
      if (auto err = data->VerifyAgainstManifest(dir / ("Robot" + std::to_string(n) + "_" + kind + ".dat")))
        return Fail(Describe(*err));
    auto rec = ReadMrclamRecording(dir, dataset, n);
    if (!rec) return Fail(Describe(rec.error()));
    recordings.push_back(std::move(*rec));
  }
  auto of = [&](const std::vector<int>& subjects) {
    std::vector<const MrclamRecording*> out;
    for (const MrclamRecording& r : recordings)
      if (Contains(subjects, r.subject)) out.push_back(&r);
    return out;
  };
  MrclamRunOptions options;  // the scenario defaults: latencies fitted
  options.odometry_delay_s = options.sighting_delay_s = -1.0;
  const std::string response = args.Get("odometry-response", "delay");
  if (response == "first_order") options.odometry_time_constant_s = -1.0;  // fitted with the delay
  else if (response != "delay")
    return Fail("--odometry-response: expected delay or first_order, got \"" + response + "\"");
  const MrclamNoiseFit held_out = CalibrateMrclam(of(fit_subjects), fit_subjects, options);
  MrclamRunOptions run_options;
  run_options.odometry_delay_s = held_out.odometry_delay_s;
  run_options.odometry_time_constant_s = held_out.odometry_time_constant_s;
  run_options.sighting_delay_s = held_out.sighting_delay_s;
  MrclamRunStats stats;
  const PlanarRun run = BuildMrclamRun(*of({robot}).front(), run_options, &stats);
  std::printf("MRCLAM %s, robot %d: %zu steps over %.1f s, %zu landmark sightings (%zu of robots "
              "left out, %zu unknown barcodes), %zu steps without truth (Vicon gaps over %.2f s)\n",
              dataset.c_str(), robot, run.steps.size(), run.steps.back().time_s,
              run.sightings.size(), stats.robot_sightings_ignored, stats.unknown_barcodes,
              stats.steps_without_truth, run_options.truth_max_gap_s);
  std::printf("Noise the filters use (fitted_noise; fit_subjects %s):\n%s", Join(fit_subjects).c_str(),
              held_out.Describe().c_str());
  if (!(fit_subjects.size() == 1 && fit_subjects.front() == robot)) {
    const MrclamNoiseFit own = CalibrateMrclam(of({robot}), {robot}, options);
    std::printf("Robot %d's own fit, for comparison (not held out; fit_subjects [%d]):\n%s", robot,
                robot, own.Describe().c_str());
  }
  return kExitOk;
}

}  // namespace mcb::cli
