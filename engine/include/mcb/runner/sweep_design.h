#pragma once
// How a sweep's points relate to each other, for the statistics that compare them: paired
// differences against a reference point (common random numbers: trial k of every point sees
// the same world), one-at-a-time deltas around a center, and Morris elementary effects.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace mcb {

struct SweepDesign {
  std::string method;              // grid | list | random | latin | oat | morris; "" = no sweep
  std::size_t reference = 0;       // paired differences are point - reference (oat: the center)
  std::vector<std::string> parameters;  // swept dotted paths, in spec order

  // oat: point `point` is the center with parameter `parameter` changed.
  struct OatPoint {
    std::size_t point = 0;
    std::size_t parameter = 0;
  };
  std::vector<OatPoint> oat;

  // morris: one step of a trajectory moves parameter `parameter` by `delta` (in units of its
  // range scaled to [0, 1]) from point `from` to point `to`.
  struct MorrisStep {
    std::size_t trajectory = 0, from = 0, to = 0, parameter = 0;
    double delta = 0.0;
  };
  std::vector<MorrisStep> morris;
  std::size_t trajectories = 0;
  int levels = 0;
  std::uint64_t seed = 0;          // for the bootstrap of Morris statistics
};

}  // namespace mcb
