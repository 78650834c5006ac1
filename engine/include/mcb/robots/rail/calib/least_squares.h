#pragma once
// Weighted non-linear least squares for the rail sensor curves (robots/rail/rail_sensor_model.h):
// minimise sum_i w_i (z_i - h(x_i; p))^2 over p.
//   FitCurveLm: Levenberg-Marquardt with Marquardt's diagonal scaling (the default).
//   FitCurveGradientDescent: the report's steepest descent, theta <- theta - alpha grad J
//     (ENMT482 report, Eq. 7), with a backtracking step so that it cannot diverge.
// Both keep k2 + x > 0 for the inverse curve (a step that breaks it is refused).
#include <vector>

#include "mcb/robots/rail/rail_sensor_model.h"

namespace mcb {

struct LeastSquaresResult {
  std::vector<double> params;
  double cost = 0.0;  // sum w r^2 at params
  int iterations = 0;
  bool converged = false;
};

enum class FitMethod { kLevenbergMarquardt, kGradientDescent };

// Preconditions: x, z, w have the same size >= p0.size(); w_i >= 0.
LeastSquaresResult FitCurveLm(RailCurve curve, const std::vector<double>& x,
                              const std::vector<double>& z, const std::vector<double>& w,
                              std::vector<double> p0, int max_iterations = 100);
LeastSquaresResult FitCurveGradientDescent(RailCurve curve, const std::vector<double>& x,
                                           const std::vector<double>& z,
                                           const std::vector<double>& w, std::vector<double> p0,
                                           int max_iterations = 4000);
LeastSquaresResult FitCurve(FitMethod method, RailCurve curve, const std::vector<double>& x,
                            const std::vector<double>& z, const std::vector<double>& w,
                            std::vector<double> p0);

// A starting point for the inverse curve by variable projection: for k2 on a grid, the linear
// parameters (k1, k3, k4) by weighted linear least squares; the best k2 wins.
std::vector<double> InitialInverseParams(const std::vector<double>& x,
                                         const std::vector<double>& z,
                                         const std::vector<double>& w);

}  // namespace mcb
