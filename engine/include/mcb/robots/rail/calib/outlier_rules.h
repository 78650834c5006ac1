#pragma once
// Robust weights and outlier rules used by the calibration fits (Median and MadSigma:
// mcb/stats/robust.h).
#include <vector>

#include "mcb/stats/robust.h"

namespace mcb {

// Huber weight min(1, c / |u|) for a standardised residual u (Huber 1964; c = 1.345 gives 95%
// efficiency at the Gaussian).
double HuberWeight(double u, double c = 1.345);
// Tukey's biweight (1 - (u/c)^2)^2 for |u| < c, else 0 (c = 4.685: 95% efficiency).
double TukeyWeight(double u, double c = 4.685);
// The report's rule (Iglewicz and Hoaglin 1993, "How to Detect and Handle Outliers"):
// M_i = 0.6745 (e_i - median e) / median |e_i - median e|; inlier when |M_i| <= threshold.
std::vector<bool> ModifiedZInliers(const std::vector<double>& e, double threshold = 3.5);
// The report's model-free use of it (section 1.1): each reading z_i is scored against the
// median and MAD of the `window` readings nearest in x (a "set" of readings at about the same
// position). Preconditions: x.size() == z.size().
std::vector<bool> LocalModifiedZInliers(const std::vector<double>& x, const std::vector<double>& z,
                                        int window = 51, double threshold = 3.5);

}  // namespace mcb
