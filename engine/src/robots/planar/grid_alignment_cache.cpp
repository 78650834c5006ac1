#include "mcb/robots/planar/grid_alignment_cache.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "mcb/core/data_root.h"

namespace mcb {
namespace {

constexpr std::string_view kKind = "grid-alignment";

template <class T>
void Append(std::string* bytes, const T& v) {
  char raw[sizeof(T)];
  std::memcpy(raw, &v, sizeof(T));
  bytes->append(raw, sizeof(T));
}

std::string Hex(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

// The fields in a fixed order: name, then the value; all doubles but `points`.
constexpr const char* kFields[] = {"grid_in_map.x_m",         "grid_in_map.y_m",
                                   "grid_in_map.heading_rad", "free_fraction",
                                   "runner_up_fraction",      "coarse_score"};

}  // namespace

std::string GridAlignmentKey(const OccupancyGrid& grid, const PlanarRun& run,
                             const GridAlignmentOptions& o) {
  std::string bytes;
  bytes.reserve(grid.cells().size() + 16 * run.steps.size() + 128);
  Append(&bytes, o.point_spacing_m);
  Append(&bytes, o.coarse_cell_m);
  Append(&bytes, o.coarse_heading_rad);
  Append(&bytes, grid.width());
  Append(&bytes, grid.height());
  Append(&bytes, grid.resolution_m());
  Append(&bytes, grid.origin_x_m());
  Append(&bytes, grid.origin_y_m());
  Append(&bytes, grid.grid_in_map().x_m);
  Append(&bytes, grid.grid_in_map().y_m);
  Append(&bytes, grid.grid_in_map().heading_rad);
  bytes.append(reinterpret_cast<const char*>(grid.cells().data()), grid.cells().size());
  for (const PlanarStep& s : run.steps) {
    if (!s.reference_valid) continue;
    Append(&bytes, s.reference.x_m);
    Append(&bytes, s.reference.y_m);
  }
  return "grid-alignment v" + std::to_string(kGridAlignmentVersion) + " inputs-sha256 " +
         Sha256Hex(bytes);
}

std::string EncodeGridAlignment(const GridAlignment& a) {
  const double values[] = {a.grid_in_map.x_m, a.grid_in_map.y_m,    a.grid_in_map.heading_rad,
                           a.free_fraction,   a.runner_up_fraction, a.coarse_score};
  std::string text;
  for (std::size_t i = 0; i < std::size(values); ++i)
    text += std::string(kFields[i]) + " " + Hex(values[i]) + "\n";
  text += "points " + std::to_string(a.points) + "\n";
  return text;
}

std::optional<GridAlignment> DecodeGridAlignment(std::string_view text) {
  const std::string s(text);
  double values[std::size(kFields)];
  std::size_t pos = 0;
  auto field = [&](const char* name) -> const char* {
    const std::string prefix = std::string(name) + " ";
    if (s.compare(pos, prefix.size(), prefix) != 0) return nullptr;
    return s.c_str() + pos + prefix.size();
  };
  for (std::size_t i = 0; i < std::size(kFields); ++i) {
    const char* start = field(kFields[i]);
    if (start == nullptr) return std::nullopt;
    char* end = nullptr;
    values[i] = std::strtod(start, &end);
    if (end == start || *end != '\n') return std::nullopt;
    pos = static_cast<std::size_t>(end - s.c_str()) + 1;
  }
  const char* start = field("points");
  if (start == nullptr) return std::nullopt;
  char* end = nullptr;
  const unsigned long long points = std::strtoull(start, &end, 10);
  if (end == start || *end != '\n' || static_cast<std::size_t>(end - s.c_str()) + 1 != s.size())
    return std::nullopt;
  GridAlignment a;
  a.grid_in_map = Pose2{values[0], values[1], values[2]};
  a.free_fraction = values[3];
  a.runner_up_fraction = values[4];
  a.coarse_score = values[5];
  a.points = static_cast<std::size_t>(points);
  return a;
}

GridAlignment CachedAlignGridToPath(const OccupancyGrid& grid, const PlanarRun& run,
                                    const DiskCache& cache, const GridAlignmentOptions& options) {
  if (!cache.enabled()) return AlignGridToPath(grid, run, options);
  const std::string key = GridAlignmentKey(grid, run, options);
  if (auto text = cache.Load(kKind, key))
    if (auto a = DecodeGridAlignment(*text)) return *a;
  const GridAlignment a = AlignGridToPath(grid, run, options);
  cache.Store(kKind, key, EncodeGridAlignment(a));
  return a;
}

}  // namespace mcb
