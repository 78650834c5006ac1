#pragma once
// The occupancy map a trial built (filter type grid-mapping), as part of its trace, and its
// encoding as the ROS map_server pair: a binary PGM (P5, maxval 255) and a YAML file naming it.
//
// Encoding (map_server's, negate 0): a cell of occupancy probability p gets the pixel value
// v = round(255 (1 - p)) (map_server reads p = (255 - v) / 255), moved by the fewest steps needed
// for the value read back to fall in p's class (occupied: p > occupied_thresh, free: p <
// free_thresh, else unknown), so that map_server in trinary mode (the YAML's mode) classifies
// every cell exactly as the map metrics did. Image row 0 is the top of the map (largest y).
// The YAML's origin is the grid's own origin, in the frame of the map it was built on (the lab
// map.yaml's; a zero yaw, which is all map_server takes); `placement` (that frame in the
// estimator's map frame) is written as a comment.
#include <array>
#include <string>
#include <vector>

namespace mcb {

struct TrialMap {
  int width = 0, height = 0;
  double resolution_m = 0.0;
  double origin_x_m = 0.0, origin_y_m = 0.0;   // cell (0, 0)'s corner, in the grid's frame
  std::array<double, 3> placement{0, 0, 0};    // the grid's frame in the map frame (x, y, yaw)
  double occupied_thresh = 0.65, free_thresh = 0.196;
  std::vector<double> probability;             // width * height, row-major, row 0 at the bottom
  bool empty() const { return probability.empty(); }
};

// The PGM's bytes.
std::string EncodeMapPgm(const TrialMap& map);
// The YAML's text; image: the PGM's file name as the YAML names it (relative to the YAML).
std::string EncodeMapYaml(const TrialMap& map, const std::string& image);

}  // namespace mcb
