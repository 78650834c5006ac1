// ROS map_server map format: http://wiki.ros.org/map_server (YAML keys, trinary thresholds).
// Netpbm PGM (P5): https://netpbm.sourceforge.net/doc/pgm.html
#include "mcb/robots/planar/occupancy_grid.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace mcb {
namespace {

std::string Trim(std::string s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

bool ParseDouble(const std::string& s, double* out) {
  std::string t = Trim(s);
  const char* first = t.data();
  if (!t.empty() && *first == '+') ++first;
  const auto [end, ec] = std::from_chars(first, t.data() + t.size(), *out);
  return ec == std::errc() && end == t.data() + t.size() && std::isfinite(*out);
}

struct YamlValue {
  std::string text;
  int line = 0;
};

// Reads a PGM P5 header token, skipping whitespace and '#' comments.
bool NextToken(const std::string& bytes, std::size_t* pos, std::string* token) {
  token->clear();
  while (*pos < bytes.size()) {
    const char c = bytes[*pos];
    if (c == '#') {
      while (*pos < bytes.size() && bytes[*pos] != '\n') ++*pos;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++*pos;
    } else {
      break;
    }
  }
  while (*pos < bytes.size() && !std::isspace(static_cast<unsigned char>(bytes[*pos])))
    token->push_back(bytes[(*pos)++]);
  return !token->empty();
}

}  // namespace

OccupancyGrid::OccupancyGrid(int width, int height, double resolution_m, double origin_x_m,
                             double origin_y_m, std::vector<Cell> cells)
    : width_(width),
      height_(height),
      resolution_m_(resolution_m),
      origin_x_m_(origin_x_m),
      origin_y_m_(origin_y_m),
      cells_(std::move(cells)) {
  MCB_ASSERT(width_ > 0 && height_ > 0 && resolution_m_ > 0.0, "grid must be non-empty");
  MCB_ASSERT(cells_.size() == static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_),
             "cells must hold width * height entries");
  for (std::size_t i = 0; i < cells_.size(); ++i)
    if (cells_[i] == Cell::kFree) free_cells_.push_back(static_cast<std::uint32_t>(i));
}

OccupancyGrid OccupancyGrid::Placed(const Pose2& grid_in_map) const {
  OccupancyGrid g = *this;
  g.grid_in_map_ = grid_in_map;
  g.placed_ = grid_in_map.x_m != 0.0 || grid_in_map.y_m != 0.0 || grid_in_map.heading_rad != 0.0;
  return g;
}

OccupancyGrid::Cell OccupancyGrid::CellAt(int col, int row) const {
  if (col < 0 || col >= width_ || row < 0 || row >= height_) return Cell::kUnknown;
  return cells_[static_cast<std::size_t>(row) * static_cast<std::size_t>(width_) +
                static_cast<std::size_t>(col)];
}

OccupancyGrid::Cell OccupancyGrid::At(double x_m, double y_m) const {
  if (placed_) {
    const Pose2 g = Between(grid_in_map_, Pose2{x_m, y_m, 0.0});
    x_m = g.x_m;
    y_m = g.y_m;
  }
  const double cx = std::floor((x_m - origin_x_m_) / resolution_m_);
  const double cy = std::floor((y_m - origin_y_m_) / resolution_m_);
  if (!(cx >= 0.0 && cx < width_ && cy >= 0.0 && cy < height_)) return Cell::kUnknown;
  return cells_[static_cast<std::size_t>(cy) * static_cast<std::size_t>(width_) +
                static_cast<std::size_t>(cx)];
}

std::pair<double, double> OccupancyGrid::CellCentre(std::uint32_t index) const {
  const auto col = static_cast<int>(index % static_cast<std::uint32_t>(width_));
  const auto row = static_cast<int>(index / static_cast<std::uint32_t>(width_));
  const Pose2 g{origin_x_m_ + (col + 0.5) * resolution_m_, origin_y_m_ + (row + 0.5) * resolution_m_,
                0.0};
  if (!placed_) return {g.x_m, g.y_m};
  const Pose2 m = Compose(grid_in_map_, g);
  return {m.x_m, m.y_m};
}

double OccupancyGrid::free_area_m2() const {
  return static_cast<double>(free_cells_.size()) * resolution_m_ * resolution_m_;
}

std::pair<double, double> OccupancyGrid::SampleFree(Rng& rng) const {
  MCB_ASSERT(!free_cells_.empty(), "SampleFree needs at least one free cell");
  const std::uint32_t index = free_cells_[rng.Below(free_cells_.size())];
  const auto col = static_cast<int>(index % static_cast<std::uint32_t>(width_));
  const auto row = static_cast<int>(index / static_cast<std::uint32_t>(width_));
  // Uniform inside the cell, strictly so that the point maps back to it.
  const double fx = 1e-9 + (1.0 - 2e-9) * rng.Uniform(), fy = 1e-9 + (1.0 - 2e-9) * rng.Uniform();
  const Pose2 g{origin_x_m_ + (col + fx) * resolution_m_, origin_y_m_ + (row + fy) * resolution_m_, 0.0};
  if (!placed_) return {g.x_m, g.y_m};
  const Pose2 m = Compose(grid_in_map_, g);
  return {m.x_m, m.y_m};
}

Expected<OccupancyGrid> ReadOccupancyGrid(const std::filesystem::path& yaml_path,
                                          std::string display_name) {
  std::ifstream in(yaml_path);
  if (!in) return InputError{display_name, "cannot open file " + yaml_path.string(), "bad_data"};
  std::map<std::string, YamlValue> keys;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    if (Trim(line).empty()) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) {
      return InputError{display_name + ":" + std::to_string(line_no),
                        "expected 'key: value', got \"" + Trim(line) + "\"", "bad_data"};
    }
    keys[Trim(line.substr(0, colon))] = {Trim(line.substr(colon + 1)), line_no};
  }
  auto where = [&](const std::string& key) {
    auto it = keys.find(key);
    std::string w = display_name;  // appended piecewise: GCC 12 -Wrestrict misfires on a + (c ? "" : b)
    if (it != keys.end()) {
      w += ':';
      w += std::to_string(it->second.line);
    }
    return w;
  };
  for (const char* key : {"image", "resolution", "origin", "occupied_thresh", "free_thresh"}) {
    if (!keys.count(key))
      return InputError{display_name, std::string("missing key '") + key + "'", "bad_data"};
  }
  double values[3] = {0.0, 0.0, 0.0};  // resolution, occupied_thresh, free_thresh
  const char* numeric[] = {"resolution", "occupied_thresh", "free_thresh"};
  for (int i = 0; i < 3; ++i) {
    if (!ParseDouble(keys[numeric[i]].text, &values[i])) {
      return InputError{where(numeric[i]), std::string("key '") + numeric[i] +
                                               "' is not a number: \"" + keys[numeric[i]].text + "\"",
                        "bad_data"};
    }
  }
  const double resolution = values[0], occupied_thresh = values[1], free_thresh = values[2];
  if (!(resolution > 0.0))
    return InputError{where("resolution"), "resolution = " + Num(resolution) + "; must be > 0",
                      "bad_data"};
  if (!(free_thresh >= 0.0 && free_thresh <= occupied_thresh && occupied_thresh <= 1.0)) {
    return InputError{where("free_thresh"), "thresholds free_thresh = " + Num(free_thresh) +
                                                ", occupied_thresh = " + Num(occupied_thresh) +
                                                "; need 0 <= free_thresh <= occupied_thresh <= 1",
                      "bad_data"};
  }
  bool negate = false;
  if (keys.count("negate")) {
    double n = 0.0;
    if (!ParseDouble(keys["negate"].text, &n) || (n != 0.0 && n != 1.0))
      return InputError{where("negate"), "negate must be 0 or 1, got \"" + keys["negate"].text + "\"",
                        "bad_data"};
    negate = n == 1.0;
  }
  std::string origin_text = keys["origin"].text;
  double origin[3] = {0.0, 0.0, 0.0};
  {
    if (origin_text.size() < 2 || origin_text.front() != '[' || origin_text.back() != ']')
      return InputError{where("origin"), "origin must be [x, y, yaw], got \"" + origin_text + "\"",
                        "bad_data"};
    std::stringstream parts(origin_text.substr(1, origin_text.size() - 2));
    std::string part;
    int n = 0;
    while (std::getline(parts, part, ',')) {
      if (n >= 3 || !ParseDouble(part, &origin[n]))
        return InputError{where("origin"), "origin must be [x, y, yaw], got \"" + origin_text + "\"",
                          "bad_data"};
      ++n;
    }
    if (n != 3)
      return InputError{where("origin"), "origin must be [x, y, yaw], got \"" + origin_text + "\"",
                        "bad_data"};
    if (origin[2] != 0.0)
      return InputError{where("origin"), "origin yaw = " + Num(origin[2]) + "; only 0 is supported",
                        "bad_data"};
  }
  const std::filesystem::path image_rel(keys["image"].text);
  for (const auto& part : image_rel) {
    if (part == "..") {
      return InputError{where("image"), "image path '" + image_rel.string() +
                                            "' leaves the YAML's directory", "bad_data"};
    }
  }
  if (image_rel.empty() || image_rel.is_absolute())
    return InputError{where("image"), "image path '" + image_rel.string() +
                                          "' must be relative to the YAML's directory", "bad_data"};
  const std::filesystem::path image_path = yaml_path.parent_path() / image_rel;
  const std::string image_name = image_rel.filename().string();
  std::ifstream img(image_path, std::ios::binary);
  if (!img) return InputError{where("image"), "cannot open image " + image_path.string(), "bad_data"};
  std::ostringstream buf;
  buf << img.rdbuf();
  const std::string bytes = buf.str();
  std::size_t pos = 0;
  std::string magic, w_text, h_text, max_text;
  if (!NextToken(bytes, &pos, &magic) || magic != "P5")
    return InputError{image_name, "not a binary PGM (expected magic P5)", "bad_data"};
  int width = 0, height = 0, maxval = 0;
  auto parse_int = [](const std::string& s, int* out) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
    return ec == std::errc() && end == s.data() + s.size();
  };
  if (!NextToken(bytes, &pos, &w_text) || !NextToken(bytes, &pos, &h_text) ||
      !NextToken(bytes, &pos, &max_text) || !parse_int(w_text, &width) ||
      !parse_int(h_text, &height) || !parse_int(max_text, &maxval) || width <= 0 || height <= 0 ||
      width > 100000 || height > 100000 || maxval <= 0 || maxval > 255) {
    return InputError{image_name, "bad PGM header (need width, height > 0 and maxval 1..255)",
                      "bad_data"};
  }
  ++pos;  // the single whitespace byte after maxval
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (bytes.size() < pos + n) {
    return InputError{image_name, "truncated: " + std::to_string(bytes.size() - std::min(pos, bytes.size())) +
                                      " pixel bytes, expected " + std::to_string(n), "bad_data"};
  }
  std::vector<OccupancyGrid::Cell> cells(n);
  std::size_t free_count = 0;
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      const auto v = static_cast<unsigned char>(bytes[pos + static_cast<std::size_t>(row) * width + col]);
      const double scaled = static_cast<double>(v) / maxval;
      const double p = negate ? scaled : 1.0 - scaled;
      OccupancyGrid::Cell c = OccupancyGrid::Cell::kUnknown;
      if (p > occupied_thresh) c = OccupancyGrid::Cell::kOccupied;
      else if (p < free_thresh) c = OccupancyGrid::Cell::kFree;
      free_count += c == OccupancyGrid::Cell::kFree;
      cells[static_cast<std::size_t>(height - 1 - row) * width + col] = c;
    }
  }
  if (free_count == 0) return InputError{image_name, "the map has no free cells", "bad_data"};
  return OccupancyGrid(width, height, resolution, origin[0], origin[1], std::move(cells));
}

}  // namespace mcb
