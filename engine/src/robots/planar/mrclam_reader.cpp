// MRCLAM text files -> rows (format: mrclam_reader.h). One generic whitespace-table reader for
// all five files; each file names its columns for the error messages.
#include "mcb/robots/planar/mrclam_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <optional>
#include <sstream>

#include "mcb/core/file_read.h"

namespace mcb {
namespace {

// Reads every non-comment, non-blank line of `file` as exactly columns.size() finite numbers.
// `on_row(values, where)` may reject a row by returning an error.
template <class OnRow>
std::optional<InputError> ReadTable(const std::filesystem::path& file, const std::string& label,
                                    std::initializer_list<const char*> columns, OnRow on_row) {
  // Whole, so that a read that fails part way is an error, not the end of the table.
  auto text = ReadFileBytes(file, label);
  if (!text) return text.error();
  std::istringstream in(std::move(*text));
  const std::vector<const char*> names(columns);
  std::vector<double> values(names.size());
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string where = label + ":" + std::to_string(line_no);
    std::istringstream fields(line);
    std::string tok;
    std::size_t c = 0;
    while (fields >> tok) {
      if (c >= names.size()) {
        return InputError{where, "expected " + std::to_string(names.size()) +
                                     " columns, found more: \"" + tok + "\"", "bad_data"};
      }
      char* end = nullptr;
      const double v = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0' || !std::isfinite(v)) {
        return InputError{where, std::string("column '") + names[c] + "' is not a finite number: \"" +
                                     tok + "\"", "bad_data"};
      }
      values[c++] = v;
    }
    if (c < names.size()) {
      return InputError{where, "expected " + std::to_string(names.size()) + " columns, found " +
                                   std::to_string(c) + " (column '" + names[c] + "' missing)",
                        "bad_data"};
    }
    if (auto err = on_row(values, where)) return err;
  }
  return std::nullopt;
}

bool IsInteger(double v) { return v == std::floor(v) && std::abs(v) < 1e9; }

// A time column that does not decrease.
struct TimeOrder {
  double last = -INFINITY;
  std::optional<InputError> Check(double t, const std::string& where) {
    if (t < last)
      return InputError{where, "column 'time' decreases: " + Num(t) + " after " + Num(last), "bad_data"};
    last = t;
    return std::nullopt;
  }
};

std::string RobotFile(int subject, const char* kind) {
  return "Robot" + std::to_string(subject) + "_" + kind + ".dat";
}

}  // namespace

std::vector<int> MrclamSubjects(const std::filesystem::path& dir) {
  std::vector<int> out;
  for (int n = 1; n <= 5; ++n) {
    bool all = true;
    for (const char* kind : {"Odometry", "Measurement", "Groundtruth"})
      all = all && std::filesystem::is_regular_file(dir / RobotFile(n, kind));
    if (all) out.push_back(n);
  }
  return out;
}

Expected<MrclamRecording> ReadMrclamRecording(const std::filesystem::path& dir,
                                              const std::string& name, int subject) {
  MrclamRecording rec;
  rec.subject = subject;
  const std::string prefix = name.empty() ? std::string() : name + "/";
  auto label = [&](const std::string& f) { return prefix + f; };

  if (auto err = ReadTable(dir / "Barcodes.dat", label("Barcodes.dat"), {"subject", "barcode"},
                           [&](const std::vector<double>& v, const std::string& where)
                               -> std::optional<InputError> {
                             if (!IsInteger(v[0]) || !IsInteger(v[1]) || v[0] < 1)
                               return InputError{where, "subject and barcode must be positive "
                                                        "integers, got " + Num(v[0]) + ", " + Num(v[1]),
                                                 "bad_data"};
                             const int barcode = static_cast<int>(v[1]);
                             if (rec.subject_of_barcode.count(barcode) != 0)
                               return InputError{where, "barcode " + std::to_string(barcode) +
                                                            " is listed twice", "bad_data"};
                             rec.subject_of_barcode[barcode] = static_cast<int>(v[0]);
                             return std::nullopt;
                           }))
    return *err;

  if (auto err = ReadTable(dir / "Landmark_Groundtruth.dat", label("Landmark_Groundtruth.dat"),
                           {"subject", "x", "y", "x_std_dev", "y_std_dev"},
                           [&](const std::vector<double>& v, const std::string& where)
                               -> std::optional<InputError> {
                             if (!IsInteger(v[0]) || v[0] < 1)
                               return InputError{where, "column 'subject' must be a positive "
                                                        "integer, got " + Num(v[0]), "bad_data"};
                             if (v[3] < 0.0 || v[4] < 0.0)
                               return InputError{where, "standard deviations must be >= 0, got " +
                                                            Num(v[3]) + ", " + Num(v[4]), "bad_data"};
                             rec.landmarks.push_back({static_cast<int>(v[0]), v[1], v[2], v[3], v[4]});
                             return std::nullopt;
                           }))
    return *err;
  std::sort(rec.landmarks.begin(), rec.landmarks.end(),
            [](const MrclamLandmark& a, const MrclamLandmark& b) { return a.subject < b.subject; });
  for (std::size_t i = 1; i < rec.landmarks.size(); ++i)
    if (rec.landmarks[i].subject == rec.landmarks[i - 1].subject)
      return InputError{label("Landmark_Groundtruth.dat"),
                        "landmark subject " + std::to_string(rec.landmarks[i].subject) +
                            " is listed twice", "bad_data"};

  TimeOrder odo_order, meas_order, truth_order;
  if (auto err = ReadTable(dir / RobotFile(subject, "Odometry"), label(RobotFile(subject, "Odometry")),
                           {"time", "forward_velocity", "angular_velocity"},
                           [&](const std::vector<double>& v, const std::string& where) {
                             rec.odometry.push_back({v[0], v[1], v[2]});
                             return odo_order.Check(v[0], where);
                           }))
    return *err;
  if (auto err = ReadTable(dir / RobotFile(subject, "Measurement"),
                           label(RobotFile(subject, "Measurement")),
                           {"time", "barcode", "range", "bearing"},
                           [&](const std::vector<double>& v, const std::string& where)
                               -> std::optional<InputError> {
                             if (!IsInteger(v[1]))
                               return InputError{where, "column 'barcode' must be an integer, got " +
                                                            Num(v[1]), "bad_data"};
                             if (!(v[2] > 0.0))
                               return InputError{where, "column 'range' must be > 0, got " + Num(v[2]),
                                                 "bad_data"};
                             rec.measurements.push_back({v[0], static_cast<int>(v[1]), v[2], v[3]});
                             return meas_order.Check(v[0], where);
                           }))
    return *err;
  if (auto err = ReadTable(dir / RobotFile(subject, "Groundtruth"),
                           label(RobotFile(subject, "Groundtruth")),
                           {"time", "x", "y", "orientation"},
                           [&](const std::vector<double>& v, const std::string& where) {
                             rec.truth.push_back({v[0], v[1], v[2], v[3]});
                             return truth_order.Check(v[0], where);
                           }))
    return *err;
  if (rec.odometry.size() < 2)
    return InputError{label(RobotFile(subject, "Odometry")), "needs at least 2 rows, found " +
                                                                 std::to_string(rec.odometry.size()),
                      "bad_data"};
  if (rec.truth.size() < 2)
    return InputError{label(RobotFile(subject, "Groundtruth")), "needs at least 2 rows, found " +
                                                                    std::to_string(rec.truth.size()),
                      "bad_data"};
  if (rec.landmarks.empty())
    return InputError{label("Landmark_Groundtruth.dat"), "lists no landmarks", "bad_data"};
  return rec;
}

}  // namespace mcb
