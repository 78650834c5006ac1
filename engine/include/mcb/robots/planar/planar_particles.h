#pragma once
// The particle set of the planar robot as a struct of arrays: one column per state component,
// so prediction and weighting are array expressions and resampling is a gather.
// Frame: map. Units: m, rad. Headings are kept wrapped into [-pi, pi).
#include <Eigen/Core>

namespace mcb {

struct PlanarParticles {
  Eigen::ArrayXd x_m, y_m, heading_rad;
  Eigen::ArrayXd log_weight;  // unnormalised; only differences between particles matter

  PlanarParticles() = default;
  explicit PlanarParticles(Eigen::Index n) { Resize(n); }
  Eigen::Index size() const { return x_m.size(); }
  // Resizes every column (a no-op without allocation when the size is unchanged); weights reset.
  void Resize(Eigen::Index n) {
    x_m.resize(n);
    y_m.resize(n);
    heading_rad.resize(n);
    log_weight.setZero(n);
  }
};

}  // namespace mcb
