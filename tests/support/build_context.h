#pragma once
// The data root and one DataCache for a whole test binary, as the service keeps one for every
// job it plans: what a point fits from the data (rail sensor models, planar calibration) is
// fitted once for every test that builds or plans on the same inputs, and the lab grid's
// alignment comes from the on-disk cache as in the CLI and the service (DiskCache::Find).
#include <cstdio>
#include <cstdlib>

#include "mcb/core/data_cache.h"
#include "mcb/core/data_root.h"
#include "mcb/core/disk_cache.h"
#include "runner/point_builder.h"

namespace mcb::testing {

// The data root the tests read (DESIGN.md "Data root"); a test binary without one cannot run.
inline const DataRoot& TestDataRoot() {
  static const DataRoot root = [] {
    auto r = DataRoot::Find("");
    if (!r.ok()) {
      std::fprintf(stderr, "no data root: %s\n", Describe(r.error()).c_str());
      std::abort();
    }
    return *r;
  }();
  return root;
}

inline DataCache& TestDataCache() {
  static DataCache cache(DiskCache::Find());
  return cache;
}

// A BuildContext over both, with the robots' built-in filters.
inline BuildContext TestBuildContext() { return BuildContext{TestDataRoot(), TestDataCache()}; }

}  // namespace mcb::testing
