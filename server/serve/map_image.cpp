#include "serve/map_image.h"

#include <algorithm>
#include <cmath>

#include "mcb/robots/planar/beacon_map_reader.h"
#include "mcb/robots/planar/grid_alignment.h"
#include "mcb/robots/planar/occupancy_grid.h"
#include "mcb/robots/planar/planar_log_reader.h"
#include "serve/png_writer.h"

namespace mcb::serve {
namespace {

std::string Base64(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t v = static_cast<std::uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<std::uint8_t>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[v & 63] : '=';
  }
  return out;
}

constexpr const char* kMapYaml = "enmt482/lab-map/map.yaml";
constexpr const char* kReferenceRun = "enmt482/planar/data.csv";

Expected<RenderedMap> Render(const DataRoot& data) {
  auto yaml = data.ResolveFile(kMapYaml, "map");
  if (!yaml.ok()) return yaml.error();
  auto grid = ReadOccupancyGrid(*yaml, kMapYaml);
  if (!grid.ok()) return grid.error();
  auto run_file = data.ResolveFile(kReferenceRun, "map");
  if (!run_file.ok()) return run_file.error();
  auto run = ReadPlanarLog(*run_file, kReferenceRun);
  if (!run.ok()) return run.error();
  const Pose2 pose = AlignGridToPath(*grid, *run).grid_in_map;
  const OccupancyGrid placed = grid->Placed(pose);
  // The grid's corners in the map frame give the image's extent.
  const double res = grid->resolution_m();
  const double w = grid->width() * res, h = grid->height() * res;
  double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
  for (const auto& [gx, gy] : {std::pair{0.0, 0.0}, std::pair{w, 0.0}, std::pair{0.0, h}, std::pair{w, h}}) {
    const double x = grid->origin_x_m() + gx, y = grid->origin_y_m() + gy;
    const double mx = pose.x_m + std::cos(pose.heading_rad) * x - std::sin(pose.heading_rad) * y;
    const double my = pose.y_m + std::sin(pose.heading_rad) * x + std::cos(pose.heading_rad) * y;
    x_lo = std::min(x_lo, mx); x_hi = std::max(x_hi, mx);
    y_lo = std::min(y_lo, my); y_hi = std::max(y_hi, my);
  }
  const int cols = static_cast<int>(std::ceil((x_hi - x_lo) / res));
  const int rows = static_cast<int>(std::ceil((y_hi - y_lo) / res));
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(cols) * rows);
  for (int r = 0; r < rows; ++r) {
    const double y = y_lo + (rows - 1 - r + 0.5) * res;  // row 0 at the top
    for (int c = 0; c < cols; ++c) {
      const double x = x_lo + (c + 0.5) * res;
      const auto cell = placed.At(x, y);
      pixels[static_cast<std::size_t>(r) * cols + c] =
          cell == OccupancyGrid::Cell::kFree ? 254 : cell == OccupancyGrid::Cell::kOccupied ? 0 : 205;
    }
  }
  RenderedMap out;
  out.png = EncodeGreyPng(cols, rows, pixels);
  out.placement = report::MapImage{"data:image/png;base64," + Base64(out.png), x_lo, y_lo,
                                   x_lo + cols * res, y_lo + rows * res};
  return out;
}

}  // namespace

Expected<std::vector<report::BeaconMark>> ReadBeaconMarks(const DataRoot& data, const std::string& relative) {
  auto file = data.ResolveFile(relative, "beacons");
  if (!file.ok()) return file.error();
  auto map = ReadBeaconMap(*file, relative);
  if (!map.ok()) return map.error();
  std::vector<report::BeaconMark> out;
  for (const auto& b : map->beacons) out.push_back({b.id, b.pose.x_m, b.pose.y_m});
  return out;
}

Expected<RenderedMap> MapImages::Get(const std::string& name) {
  if (name != "lab-map")
    return InputError{"name", "no map \"" + name + "\"; the one map is lab-map", "not_found"};
  std::lock_guard lock(mutex_);
  if (!lab_map_) lab_map_ = Render(data_);
  return *lab_map_;
}

}  // namespace mcb::serve
