#pragma once
// Robust fit of one sensor curve z = h(x; p) + v(x) with heteroscedastic noise
// sigma(x) = s0 + s1 x and a fraction of gross outliers (e.g. sonar1 reads 0.01 or 8 m).
//   OutlierRule::kIrls (default): iteratively reweighted least squares on residuals
//     standardised by sigma(x): L1 start (weights 1/|r|), then Huber, then Tukey's biweight,
//     re-estimating sigma(x) from the weighted residuals each round; inliers |r| <= 3 sigma(x).
//   OutlierRule::kModifiedZ (the report's): the modified z-score of each reading within the set
//     of its 51 nearest neighbours in x (|M| > 3.5 rejected, no model needed), one fit on the rest.
// Either rule then fits with the chosen FitMethod (LM default, or the report's gradient descent).
#include <vector>

#include "mcb/robots/rail/calib/least_squares.h"
#include "mcb/robots/rail/rail_sensor_model.h"

namespace mcb {

enum class OutlierRule { kIrls, kModifiedZ };

struct RobustFitOptions {
  OutlierRule rule = OutlierRule::kIrls;
  FitMethod method = FitMethod::kLevenbergMarquardt;
  double inlier_sigmas = 3.0;  // final inlier band, in sigma(x)
};

struct RobustFitResult {
  std::vector<double> params;
  double sigma0 = 0.0, sigma1 = 0.0;  // sigma(x) = s0 + s1 x of the inliers
  std::vector<bool> inlier;
  int inliers = 0;
  double inlier_rms = 0.0;
};

// p0: starting parameters (their count fixes the polynomial degree); for kInverse pass an
// empty vector to start from InitialInverseParams. Precondition: x.size() == z.size() >= 8.
RobustFitResult RobustFitCurve(RailCurve curve, const std::vector<double>& x,
                               const std::vector<double>& z, std::vector<double> p0,
                               const RobustFitOptions& options);

// Fits sigma(x) = s0 + s1 x to |r_i| sqrt(pi/2) over the points with mask[i] (the mean
// absolute deviation of a Gaussian is sigma sqrt(2/pi)).
void FitSigmaLine(const std::vector<double>& x, const std::vector<double>& r,
                  const std::vector<bool>& mask, double* s0, double* s1);

}  // namespace mcb
