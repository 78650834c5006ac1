#pragma once
// The particle filter's large-N path (particle_filter.h, kParallelParticles): the particle loops
// of one trial split into fixed blocks of kParticleBlock particles, run on the job's threads
// (TBB, inside the job's arena). The blocks depend on N only, never on the thread count; a block
// that draws random numbers draws them from a stream of its own keyed by its index
// (BlockStream), and the loops here are elementwise or combine per-block results in block
// order, so a trial gives the same bits on any number of threads.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>

#include "mcb/core/random.h"
#include "mcb/robots/planar/particle_filter.h"

namespace mcb {

inline bool UsesParticleBlocks(Eigen::Index n) { return n >= kParallelParticles; }

inline Eigen::Index ParticleBlockCount(Eigen::Index n) {
  return (n + kParticleBlock - 1) / kParticleBlock;
}

// f(block, begin, end) for every block of [0, n), in parallel; f must touch only its block's
// particles (or per-block outputs).
template <class F>
void ForEachParticleBlock(Eigen::Index n, F&& f) {
  const Eigen::Index blocks = ParticleBlockCount(n);
  tbb::parallel_for(
      tbb::blocked_range<Eigen::Index>(0, blocks, 1),
      [&](const tbb::blocked_range<Eigen::Index>& r) {
        for (Eigen::Index b = r.begin(); b != r.end(); ++b)
          f(b, b * kParticleBlock, std::min(n, (b + 1) * kParticleBlock));
      },
      tbb::simple_partitioner());
}

// The stream of block `block` for one use: `use_key` is a word drawn from the filter's own
// stream for that use (one per step and pass), so the blocks' numbers are a pure function of the
// filter's stream, independent of each other and of the threads.
inline Rng BlockStream(std::uint64_t use_key, Eigen::Index block) {
  constexpr std::uint32_t kBlockSubstream = 0x424c4b53;  // "BLKS": never a purpose's substream
  return Rng(StreamKey{use_key, static_cast<std::uint64_t>(block),
                       static_cast<std::uint32_t>(Purpose::kFilter), kBlockSubstream});
}

}  // namespace mcb
