#pragma once
// Standard normals in bulk by the ziggurat method (core/ziggurat.cpp): the normal generator of the
// particle filter's noise and of the simulated rail world. Deterministic on every x86-64 CPU (its
// baseline, AVX2 and AVX-512 kernels give the same bits, simd_dispatch.h) and a function of the
// stream's state and n only.
#include <array>
#include <cstddef>

#include "mcb/core/random.h"

namespace mcb {

// Standard normals by the ziggurat method (Marsaglia & Tsang 2000 with their 256 blocks, in
// Doornik's ZIGNOR 2005 form), half a 64-bit word per draw on ~99% of draws (24-bit uniforms).
void FillStandardNormal(Rng& rng, double* out, std::size_t n);

// The same normals one at a time, for a loop that draws them between other work (the simulated
// rail world): the stream's normals are drawn 256 at a time, FillStandardNormal(rng, ., 256) on
// the first Next() and on every 256th after, so the sequence is a function of the stream alone,
// not of how many the caller takes. Owns its stream (a value type, like Rng).
class ZigguratNormals {
 public:
  explicit ZigguratNormals(Rng rng) : rng_(rng) {}
  double Next() {
    if (next_ == kBlock) {
      FillStandardNormal(rng_, block_.data(), kBlock);
      next_ = 0;
    }
    return block_[next_++];
  }

 private:
  static constexpr std::size_t kBlock = 256;
  Rng rng_;
  std::array<double, kBlock> block_{};
  std::size_t next_ = kBlock;
};

}  // namespace mcb
