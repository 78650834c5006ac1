#pragma once
// Reading an occupancy grid under a data root, and from bytes (occupancy_grid.h has the format).
// The image a map.yaml names must resolve, symlinks followed link by link, inside `root`
// (DataRoot::ResolveFile); a path outside is refused with the same answer whether or not the
// file exists. ReadOccupancyGrid(yaml_path, display_name) without a root applies the same check
// with the YAML's own directory as the bound. Messages never show absolute paths.
#include <filesystem>
#include <string>
#include <string_view>

#include "mcb/core/data_root.h"
#include "mcb/robots/planar/occupancy_grid.h"

namespace mcb {

Expected<OccupancyGrid> ReadOccupancyGrid(const std::filesystem::path& yaml_path,
                                          std::string display_name, const DataRoot& root);

// The same from the YAML text and the image's bytes (the image path is checked, not opened).
Expected<OccupancyGrid> ParseOccupancyGrid(std::string_view yaml_text, std::string_view pgm_bytes,
                                           std::string display_name);

}  // namespace mcb
