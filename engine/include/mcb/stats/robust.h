#pragma once
// Robust location and scale of a sample: the median and the MAD (Hampel 1974), used by the
// calibration fits and the reference-scatter estimate.
#include <vector>

namespace mcb {

// Median of v (copied; the mean of the two middle values for an even size; empty -> NaN).
double Median(std::vector<double> v);
// 1.4826 * median(|v - median(v)|): a consistent estimate of a Gaussian's sigma (empty -> NaN).
double MadSigma(const std::vector<double>& v);

}  // namespace mcb
