// Exact squared Euclidean distance transform (distance_transform.h).
#include "mcb/stats/distance_transform.h"

#include <algorithm>
#include <cstddef>
#include <limits>

namespace mcb {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A large finite "no cell here" value: the parabola algorithm needs finite samples, and any
// real squared distance on a grid is far below it.
constexpr double kFar = 1e20;

// 1-D squared distance transform of f (lower envelope of parabolas, Felzenszwalb and
// Huttenlocher Alg. 1), into d; v, z: work arrays of n and n + 1.
void Dt1d(const double* f, int n, double* d, int* v, double* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -kInf;
  z[1] = kInf;
  for (int q = 1; q < n; ++q) {
    double s = ((f[q] + 1.0 * q * q) - (f[v[k]] + 1.0 * v[k] * v[k])) / (2.0 * q - 2.0 * v[k]);
    while (s <= z[k]) {
      --k;
      s = ((f[q] + 1.0 * q * q) - (f[v[k]] + 1.0 * v[k] * v[k])) / (2.0 * q - 2.0 * v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

std::vector<double> SquaredDistanceTransform(std::span<const char> mask, int w, int h) {
  std::vector<double> g(mask.size());
  for (std::size_t i = 0; i < mask.size(); ++i) g[i] = mask[i] ? 0.0 : kFar;
  const int n = std::max(w, h);
  std::vector<double> f(static_cast<std::size_t>(n)), d(static_cast<std::size_t>(n)),
      z(static_cast<std::size_t>(n) + 1);
  std::vector<int> v(static_cast<std::size_t>(n));
  const auto W = static_cast<std::size_t>(w);
  for (int c = 0; c < w; ++c) {  // columns
    for (int r = 0; r < h; ++r) f[static_cast<std::size_t>(r)] = g[static_cast<std::size_t>(r) * W + static_cast<std::size_t>(c)];
    Dt1d(f.data(), h, d.data(), v.data(), z.data());
    for (int r = 0; r < h; ++r) g[static_cast<std::size_t>(r) * W + static_cast<std::size_t>(c)] = d[static_cast<std::size_t>(r)];
  }
  for (int r = 0; r < h; ++r) {  // rows
    double* row = g.data() + static_cast<std::size_t>(r) * W;
    std::copy(row, row + w, f.begin());
    Dt1d(f.data(), w, d.data(), v.data(), z.data());
    std::copy(d.begin(), d.begin() + w, row);
  }
  return g;
}

}  // namespace mcb
