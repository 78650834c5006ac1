#pragma once
// Reader of one robot of a UTIAS MRCLAM dataset directory (Leung et al., IJRR 2011; the files and
// columns: ../shared/data/utias-mrclam/README.md, data/README.md). Whitespace-separated text,
// '#' starts a comment line. Files read, for subject N (1-5):
//   Barcodes.dat                subject, barcode (subjects 1-5 robots, 6-20 landmarks)
//   Landmark_Groundtruth.dat    subject, x m, y m, x std-dev m, y std-dev m (Vicon)
//   RobotN_Groundtruth.dat      time s, x m, y m, orientation rad (Vicon)
//   RobotN_Odometry.dat         time s, forward velocity m/s, angular velocity rad/s
//   RobotN_Measurement.dat      time s, barcode, range m, bearing rad
// Times are Unix seconds shared by all files. Every row must have the file's column count of
// finite numbers and times must not decrease; a bad row is an InputError at "File.dat:LINE"
// naming the column and the text found. Nothing here interprets the data (mrclam_run.h does).
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "mcb/core/input_error.h"

namespace mcb {

struct MrclamOdometryRow {
  double time_s = 0.0, v_mps = 0.0, w_radps = 0.0;
};
struct MrclamMeasurementRow {
  double time_s = 0.0;
  int barcode = 0;
  double range_m = 0.0, bearing_rad = 0.0;
};
struct MrclamTruthRow {
  double time_s = 0.0, x_m = 0.0, y_m = 0.0, heading_rad = 0.0;
};
struct MrclamLandmark {
  int subject = 0;
  double x_m = 0.0, y_m = 0.0, x_sigma_m = 0.0, y_sigma_m = 0.0;
};

// One robot's recording plus the dataset's shared files.
struct MrclamRecording {
  int subject = 0;
  std::map<int, int> subject_of_barcode;   // Barcodes.dat, inverted
  std::vector<MrclamLandmark> landmarks;   // sorted by subject
  std::vector<MrclamOdometryRow> odometry;
  std::vector<MrclamMeasurementRow> measurements;
  std::vector<MrclamTruthRow> truth;
};

// Reads subject `subject` of the dataset in `dir`; `name` is how errors name the directory
// (the spec's relative path). Missing files are named.
Expected<MrclamRecording> ReadMrclamRecording(const std::filesystem::path& dir,
                                              const std::string& name, int subject);

// The robot subjects (1..5) that have all three RobotN_*.dat files in `dir`, ascending.
std::vector<int> MrclamSubjects(const std::filesystem::path& dir);

}  // namespace mcb
