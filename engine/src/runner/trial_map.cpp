// A trial's map as the map_server pair (trial_map.h).
#include "mcb/runner/trial_map.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mcb {
namespace {

// 0 free, 1 occupied, 2 unknown (map_server's trinary classes).
int TrinaryClassOf(double p, const TrialMap& m) {
  if (p > m.occupied_thresh) return 1;
  if (p < m.free_thresh) return 0;
  return 2;
}

std::string YamlNumber(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

std::string EncodeMapPgm(const TrialMap& m) {
  std::string out = "P5\n# mcbench grid-mapping trial map\n" + std::to_string(m.width) + " " +
                    std::to_string(m.height) + "\n255\n";
  const std::size_t header = out.size();
  out.resize(header + static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height));
  for (int r = 0; r < m.height; ++r) {
    for (int c = 0; c < m.width; ++c) {
      const double p = m.probability[static_cast<std::size_t>(r) * static_cast<std::size_t>(m.width) +
                                     static_cast<std::size_t>(c)];
      const int want = TrinaryClassOf(p, m);
      int v = static_cast<int>(std::lround(255.0 * (1.0 - std::clamp(p, 0.0, 1.0))));
      // The nearest value whose read-back probability is in p's class (one exists unless a
      // threshold pair leaves a class no pixel value can reach).
      for (int d = 0; d <= 255; ++d) {
        if (v - d >= 0 && TrinaryClassOf((255.0 - (v - d)) / 255.0, m) == want) { v -= d; break; }
        if (v + d <= 255 && TrinaryClassOf((255.0 - (v + d)) / 255.0, m) == want) { v += d; break; }
      }
      const int row = m.height - 1 - r;  // image row 0 is the top
      out[header + static_cast<std::size_t>(row) * static_cast<std::size_t>(m.width) +
          static_cast<std::size_t>(c)] = static_cast<char>(static_cast<unsigned char>(v));
    }
  }
  return out;
}

std::string EncodeMapYaml(const TrialMap& m, const std::string& image) {
  std::string y;
  y += "# mcbench grid-mapping trial map (map_server format). The origin is in the frame of the\n";
  y += "# map it was built on; that frame in the estimator's map frame (x, y, yaw): [" +
       YamlNumber(m.placement[0]) + ", " + YamlNumber(m.placement[1]) + ", " + YamlNumber(m.placement[2]) + "]\n";
  y += "image: " + image + "\n";
  y += "mode: trinary\n";
  y += "resolution: " + YamlNumber(m.resolution_m) + "\n";
  y += "origin: [" + YamlNumber(m.origin_x_m) + ", " + YamlNumber(m.origin_y_m) + ", 0.0]\n";
  y += "negate: 0\n";
  y += "occupied_thresh: " + YamlNumber(m.occupied_thresh) + "\n";
  y += "free_thresh: " + YamlNumber(m.free_thresh) + "\n";
  return y;
}

}  // namespace mcb
