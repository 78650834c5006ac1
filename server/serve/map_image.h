#pragma once
// The lab map as an image in the map frame, for the path plot of a planar trial: the
// occupancy grid (enmt482/lab-map/map.yaml under the data root) placed under the recorded
// reference path (robots/planar/grid_alignment.h, as a planar job places it), resampled on
// the map frame's axes at the grid's resolution and encoded as PNG: free white, occupied
// black, unknown grey (map_server's colours). Built once on first use (the alignment takes a
// second or two), then shared. Thread-safe.
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "mcb/core/data_root.h"
#include "mcb/core/input_error.h"
#include "mcb/report/trace_plots.h"

namespace mcb::serve {

struct RenderedMap {
  std::string png;
  // The extent in metres and the image as a data: URL, so that a path spec shows the map
  // without a request of its own (with a token, offline, in a notebook).
  report::MapImage placement;
};

// The beacons of a beacon map file (a path under the data root, as a spec names it), for the
// path plot. Kept here, away from httplib: its <resolv.h> defines `_res`, which breaks Eigen.
Expected<std::vector<report::BeaconMark>> ReadBeaconMarks(const DataRoot& data, const std::string& relative);

class MapImages {
 public:
  explicit MapImages(const DataRoot& data) : data_(data) {}
  // "lab-map" is the one map; another name is an error naming the known one.
  Expected<RenderedMap> Get(const std::string& name);

 private:
  const DataRoot& data_;
  std::mutex mutex_;
  std::optional<Expected<RenderedMap>> lab_map_;
};

}  // namespace mcb::serve
