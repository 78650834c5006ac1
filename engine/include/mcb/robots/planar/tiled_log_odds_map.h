#pragma once
// A log-odds occupancy map (log_odds_map.h's cells and inverse sensor model) stored as square
// tiles shared copy-on-write: the map of one Rao-Blackwellised SLAM particle (rbpf_slam.h).
// Copying a map copies only its table of tile pointers; a tile is copied when it is first
// written while another map still holds it (after a resample, the copies of one ancestor share
// every tile until they observe it), and a tile never written is not stored (all cells 0,
// unknown). So N particles cost the cells they have observed differently, not N whole maps.
//
// A cell is its log odds alone: the scan matcher (scan_matcher.h) scores against the sides
// between occupied and free cells, so gmapping's per-cell mean end point is not kept.
//
// Not thread-safe for writes to one map; maps sharing tiles may live on different threads (the
// tiles are immutable while shared, reference counts are atomic).
#include <array>
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "mcb/robots/planar/grid_geometry.h"
#include "mcb/robots/planar/inverse_sensor_model.h"
#include "mcb/robots/planar/planar_types.h"

namespace mcb {

class TiledLogOddsMap {
 public:
  static constexpr int kTileSide = 32;  // cells; 4 KiB per tile
  using Tile = std::array<float, kTileSide * kTileSide>;  // log odds, row-major

  // Every cell 0 on `geometry` (the truth map's, so the two compare cell by cell).
  TiledLogOddsMap(const GridGeometry& geometry, const LogOddsMapParams& params);

  const GridGeometry& geometry() const { return geometry_; }
  // The log odds of cell (col, row); 0 outside the grid or in an unwritten tile.
  float LogOdds(int col, int row) const {
    if (col < 0 || row < 0 || col >= geometry_.width || row >= geometry_.height) return 0.0F;
    const Tile* t = tiles_[TileIndex(col, row)].get();
    return t == nullptr ? 0.0F : (*t)[InTile(col, row)];
  }
  // As IntegrateScan (inverse_sensor_model.h); copies each shared tile it writes once.
  void Integrate(const Pose2& sensor, std::span<const double> ranges,
                 std::span<const double> angles_rad, double max_range_m);
  // All cells, row-major with row 0 at the bottom, as p = 1 - 1 / (1 + exp(l)) (LogOddsMap's).
  std::vector<double> Probabilities() const;

  // Tiles stored by this map, and those of them it holds alone (the memory it would free).
  std::size_t stored_tiles() const;
  std::size_t unique_tiles() const;
  // Whether two maps hold the same tile object at every tile (a copy not written since).
  bool SharesAllTilesWith(const TiledLogOddsMap& other) const;

 private:
  std::size_t TileIndex(int col, int row) const {
    return static_cast<std::size_t>(row / kTileSide) * static_cast<std::size_t>(tiles_x_) +
           static_cast<std::size_t>(col / kTileSide);
  }
  static std::size_t InTile(int col, int row) {
    return static_cast<std::size_t>(row % kTileSide) * kTileSide + static_cast<std::size_t>(col % kTileSide);
  }
  // The tile for writing: created (zeros) when absent, copied when shared.
  Tile& Writable(std::size_t tile);

  GridGeometry geometry_;
  InverseSensorModel model_;
  int tiles_x_, tiles_y_;
  std::vector<std::shared_ptr<Tile>> tiles_;
};

}  // namespace mcb
