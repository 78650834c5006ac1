#pragma once
// Places an occupancy grid in the beacon map's frame. The ENMT482 lab map (lab-map/, made by
// gmapping) is not in the frame of the SLAM reference and the beacon map (RTAB-Map): it is
// rotated and shifted. The rigid transform is found from the data: the recorded reference path
// must lie in free space. A global search (Hough voting over translations for each heading on a
// coarse grid) is followed by a local refinement on the full-resolution grid; the score counts
// path points on free cells, minus three for each on an occupied cell (a wall).
#include <vector>

#include "mcb/robots/planar/occupancy_grid.h"
#include "mcb/robots/planar/planar_types.h"

namespace mcb {

struct GridAlignmentOptions {
  double point_spacing_m = 0.25;  // path subsampling
  double coarse_cell_m = 0.2;     // global search resolution (translation)
  double coarse_heading_rad = 0.03490658503988659;  // 2 degrees
};

struct GridAlignment {
  Pose2 grid_in_map;              // pass to OccupancyGrid::Placed
  double free_fraction = 0.0;     // of all valid reference steps, after placement
  double runner_up_fraction = 0.0;  // best coarse score (penalised) at a heading > 20 deg away
  double coarse_score = 0.0;        // best coarse score (penalised), same scale
  std::size_t points = 0;
};

// Uses the steps with a valid reference. Needs at least 10 of them; otherwise returns identity
// with free_fraction computed as is.
GridAlignment AlignGridToPath(const OccupancyGrid& grid, const PlanarRun& run,
                              const GridAlignmentOptions& options = {});

}  // namespace mcb
