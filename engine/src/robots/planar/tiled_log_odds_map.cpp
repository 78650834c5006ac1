// The copy-on-write tiled log-odds map (tiled_log_odds_map.h).
#include "mcb/robots/planar/tiled_log_odds_map.h"

#include <cmath>

namespace mcb {

TiledLogOddsMap::TiledLogOddsMap(const GridGeometry& geometry, const LogOddsMapParams& params)
    : geometry_(geometry),
      model_(params),
      tiles_x_((geometry.width + kTileSide - 1) / kTileSide),
      tiles_y_((geometry.height + kTileSide - 1) / kTileSide),
      tiles_(static_cast<std::size_t>(tiles_x_) * static_cast<std::size_t>(tiles_y_)) {
  MCB_ASSERT(geometry.width > 0 && geometry.height > 0, "the map must have cells");
}

TiledLogOddsMap::Tile& TiledLogOddsMap::Writable(std::size_t tile) {
  std::shared_ptr<Tile>& t = tiles_[tile];
  if (t == nullptr) {
    t = std::make_shared<Tile>();  // value-initialised: every cell 0, unknown
  } else if (t.use_count() > 1) {
    t = std::make_shared<Tile>(*t);  // copy on first write while shared
  }
  return *t;
}

void TiledLogOddsMap::Integrate(const Pose2& sensor, std::span<const double> ranges,
                                std::span<const double> angles_rad, double max_range_m) {
  // A beam walks through a few tiles in order: the last one's pointer is kept.
  std::size_t last = tiles_.size();
  Tile* tile = nullptr;
  auto cell = [&](int col, int row) -> float& {
    const std::size_t k = TileIndex(col, row);
    if (k != last) {
      tile = &Writable(k);
      last = k;
    }
    return (*tile)[InTile(col, row)];
  };
  IntegrateScan(geometry_, model_, sensor, ranges, angles_rad, max_range_m, cell);
}

std::vector<double> TiledLogOddsMap::Probabilities() const {
  std::vector<double> p(geometry_.cell_count());
  const auto w = static_cast<std::size_t>(geometry_.width);
  for (int row = 0; row < geometry_.height; ++row)
    for (int col = 0; col < geometry_.width; ++col)
      p[static_cast<std::size_t>(row) * w + static_cast<std::size_t>(col)] =
          1.0 - 1.0 / (1.0 + std::exp(static_cast<double>(LogOdds(col, row))));
  return p;
}

std::size_t TiledLogOddsMap::stored_tiles() const {
  std::size_t n = 0;
  for (const auto& t : tiles_) n += t != nullptr;
  return n;
}

std::size_t TiledLogOddsMap::unique_tiles() const {
  std::size_t n = 0;
  for (const auto& t : tiles_) n += t != nullptr && t.use_count() == 1;
  return n;
}

bool TiledLogOddsMap::SharesAllTilesWith(const TiledLogOddsMap& other) const {
  return tiles_ == other.tiles_;
}

}  // namespace mcb
