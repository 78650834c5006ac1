#pragma once
// Exact squared Euclidean distance transform of a binary grid (Felzenszwalb and Huttenlocher,
// "Distance transforms of sampled functions", Theory of Computing 2012, Alg. 1: the lower
// envelope of parabolas, one pass over the columns then one over the rows; O(cells)).
// Used by the map metrics (map_nn_error_m) and the laser likelihood field.
#include <span>
#include <vector>

namespace mcb {

// The squared distance, in cells (between cell centres), from every cell of a w x h row-major
// grid to the nearest cell whose mask is non-zero. With no such cell every value is 1e20 (a
// large finite "nothing here": far above any squared distance on a grid).
std::vector<double> SquaredDistanceTransform(std::span<const char> mask, int w, int h);

}  // namespace mcb
