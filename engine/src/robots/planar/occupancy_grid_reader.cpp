// ROS map_server map format: http://wiki.ros.org/map_server (YAML keys, trinary thresholds).
// Netpbm PGM (P5): https://netpbm.sourceforge.net/doc/pgm.html
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "mcb/robots/planar/occupancy_grid_reader.h"

#include "mcb/core/file_read.h"
#include "mcb/core/printable.h"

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

// Reads a PGM P5 header token, skipping whitespace and '#' comments.
bool NextToken(std::string_view bytes, std::size_t* pos, std::string* token) {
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

// What map.yaml says.
struct MapYaml {
  std::filesystem::path image;   // relative to the YAML's directory
  std::string image_where;       // "map.yaml:1"
  double resolution = 0.0, occupied_thresh = 0.0, free_thresh = 0.0;
  bool negate = false;
  double origin[2] = {0.0, 0.0};
};

struct YamlValue {
  std::string text;
  int line = 0;
};

Expected<MapYaml> ParseMapYaml(std::string_view text, const std::string& display_name) {
  std::map<std::string, YamlValue> keys;
  std::istringstream in{std::string(text)};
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
                        "expected 'key: value', got \"" + Printable(Trim(line)) + "\"", "bad_data"};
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
  MapYaml m;
  double* values[3] = {&m.resolution, &m.occupied_thresh, &m.free_thresh};
  const char* numeric[] = {"resolution", "occupied_thresh", "free_thresh"};
  for (int i = 0; i < 3; ++i) {
    if (!ParseDouble(keys[numeric[i]].text, values[i])) {
      return InputError{where(numeric[i]), std::string("key '") + numeric[i] + "' is not a number: \"" +
                                               Printable(keys[numeric[i]].text) + "\"",
                        "bad_data"};
    }
  }
  if (!(m.resolution > 0.0))
    return InputError{where("resolution"), "resolution = " + Num(m.resolution) + "; must be > 0",
                      "bad_data"};
  if (!(m.free_thresh >= 0.0 && m.free_thresh <= m.occupied_thresh && m.occupied_thresh <= 1.0)) {
    return InputError{where("free_thresh"), "thresholds free_thresh = " + Num(m.free_thresh) +
                                                ", occupied_thresh = " + Num(m.occupied_thresh) +
                                                "; need 0 <= free_thresh <= occupied_thresh <= 1",
                      "bad_data"};
  }
  if (keys.count("negate")) {
    double n = 0.0;
    if (!ParseDouble(keys["negate"].text, &n) || (n != 0.0 && n != 1.0))
      return InputError{where("negate"), "negate must be 0 or 1, got \"" + Printable(keys["negate"].text) + "\"",
                        "bad_data"};
    m.negate = n == 1.0;
  }
  const std::string origin_text = keys["origin"].text;
  const InputError bad_origin{where("origin"), "origin must be [x, y, yaw], got \"" + Printable(origin_text) + "\"",
                              "bad_data"};
  if (origin_text.size() < 2 || origin_text.front() != '[' || origin_text.back() != ']') return bad_origin;
  std::stringstream parts(origin_text.substr(1, origin_text.size() - 2));
  std::string part;
  double origin[3] = {0.0, 0.0, 0.0};
  int n = 0;
  while (std::getline(parts, part, ',')) {
    if (n >= 3 || !ParseDouble(part, &origin[n])) return bad_origin;
    ++n;
  }
  if (n != 3) return bad_origin;
  if (origin[2] != 0.0)
    return InputError{where("origin"), "origin yaw = " + Num(origin[2]) + "; only 0 is supported", "bad_data"};
  m.origin[0] = origin[0];
  m.origin[1] = origin[1];
  const std::string& image = keys["image"].text;
  m.image_where = where("image");
  if (image.find('\0') != std::string::npos)
    return InputError{m.image_where, "image path '" + Printable(image) + "' contains a NUL byte", "bad_data"};
  m.image = std::filesystem::path(image);
  for (const auto& p : m.image) {
    if (p == "..")
      return InputError{m.image_where, "image path '" + Printable(image) + "' leaves the YAML's directory",
                        "bad_data"};
  }
  if (m.image.empty() || m.image.is_absolute())
    return InputError{m.image_where, "image path '" + Printable(image) + "' must be relative to the YAML's directory",
                      "bad_data"};
  return m;
}

Expected<OccupancyGrid> ParsePgm(std::string_view bytes, const MapYaml& m, const std::string& image_name) {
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
      const double p = m.negate ? scaled : 1.0 - scaled;
      OccupancyGrid::Cell c = OccupancyGrid::Cell::kUnknown;
      if (p > m.occupied_thresh) c = OccupancyGrid::Cell::kOccupied;
      else if (p < m.free_thresh) c = OccupancyGrid::Cell::kFree;
      free_count += c == OccupancyGrid::Cell::kFree;
      cells[static_cast<std::size_t>(height - 1 - row) * width + col] = c;
    }
  }
  if (free_count == 0) return InputError{image_name, "the map has no free cells", "bad_data"};
  return OccupancyGrid(width, height, m.resolution, m.origin[0], m.origin[1], std::move(cells));
}

// The image must resolve (symlinks followed) inside `bound`; `rel_dir` is the YAML's directory
// relative to it. A path outside is refused before the file is looked at.
Expected<OccupancyGrid> ReadUnder(const std::filesystem::path& yaml_path, const std::string& display_name,
                                  const DataRoot& bound, const std::filesystem::path& rel_dir) {
  const auto yaml = ReadFileBytes(yaml_path, display_name);
  if (!yaml) return yaml.error();
  auto m = ParseMapYaml(*yaml, display_name);
  if (!m) return m.error();
  auto image = bound.ResolveFile((rel_dir / m->image).generic_string(), m->image_where);
  if (!image) {
    InputError e = image.error();
    e.code = "bad_data";
    return e;
  }
  const auto bytes = ReadFileBytes(*image, m->image_where);
  if (!bytes) {
    InputError e = bytes.error();
    e.message = "image '" + Printable(m->image.string()) + "': " + e.message;
    return e;
  }
  return ParsePgm(*bytes, *m, m->image.filename().string());
}

}  // namespace

Expected<OccupancyGrid> ReadOccupancyGrid(const std::filesystem::path& yaml_path,
                                          std::string display_name, const DataRoot& root) {
  std::error_code ec;
  const std::filesystem::path rel_dir = std::filesystem::relative(yaml_path.parent_path(), root.dir(), ec);
  if (ec) return InputError{display_name, "the map is not under the data root", "bad_data"};
  return ReadUnder(yaml_path, display_name, root, rel_dir);
}

Expected<OccupancyGrid> ReadOccupancyGrid(const std::filesystem::path& yaml_path,
                                          std::string display_name) {
  return ReadUnder(yaml_path, display_name, DataRoot(yaml_path.parent_path()), {});
}

Expected<OccupancyGrid> ParseOccupancyGrid(std::string_view yaml_text, std::string_view pgm_bytes,
                                           std::string display_name) {
  auto m = ParseMapYaml(yaml_text, display_name);
  if (!m) return m.error();
  return ParsePgm(pgm_bytes, *m, m->image.filename().string());
}

}  // namespace mcb
