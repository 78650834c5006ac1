#pragma once
// Counter-based random streams (Philox4x64-10, Salmon et al., "Parallel random numbers: as easy
// as 1, 2, 3", SC'11). A stream is a pure function of its key (job seed, trial index, purpose),
// so the numbers a trial draws never depend on the thread that runs it or on other trials.
//
// Every distribution here is our own code (no std::normal_distribution, whose output differs
// between standard libraries), so exact-value tests hold on any toolchain with IEEE doubles and
// the same libm (log, sqrt, sin, cos).
#include <array>
#include <cstddef>
#include <cstdint>

namespace mcb {

// Why a stream exists. Separate purposes never share numbers: the simulated world of trial t is
// the same at every sweep point (common random numbers) while the filter draws its own.
enum class Purpose : std::uint32_t {
  kWorld = 1,   // simulator: truth motion, synthetic sensor readings
  kFilter = 2,  // filter: particle noise, resampling, recovery
  kInit = 3,    // initial belief / initial particle set
  kData = 4,    // recorded-data perturbations (e.g. dropped sightings)
  kSweep = 5,   // random / latin sweep sampling (trial index 0)
  kLaser = 6,   // simulated laser readings: one Philox block per (scan, beam), laser_simulator.h
};

struct StreamKey {
  std::uint64_t seed = 0;
  std::uint64_t trial = 0;
  std::uint32_t purpose = 0;
  std::uint32_t substream = 0;  // optional extra split inside one purpose
};

// The Philox4x64-10 bijection: 4 x 64-bit counter -> 4 x 64-bit output under a 2 x 64-bit key.
std::array<std::uint64_t, 4> Philox4x64(std::array<std::uint64_t, 4> counter,
                                        std::array<std::uint64_t, 2> key);

// A stream of 64-bit words and the distributions the engine needs. Cheap to copy (a value type);
// a copy continues the same sequence independently.
class Rng {
 public:
  explicit Rng(const StreamKey& key);

  std::uint64_t NextU64() {  // inline: the particle filter's hot loops call it per particle
    if (next_ == 4) Refill();
    return block_[next_++];
  }
  // Uniform on [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }
  // Uniform on (0, 1]: safe for log().
  double UniformOpenZero();
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Standard normal by the Box-Muller transform (both values of a pair are used).
  double Normal();
  double Normal(double mean, double sigma) { return mean + sigma * Normal(); }
  // Uniform integer in [0, n), n > 0, without modulo bias (Lemire's method).
  std::uint64_t Below(std::uint64_t n);
  // Fills out[0..n) with the next n words: exactly what n calls of NextU64() give, leaving the
  // stream at the same position, but whole Philox blocks go straight into `out` (no per-word
  // refill test), for bulk consumers such as the particle filter's normal generator.
  void FillU64(std::uint64_t* out, std::size_t n);
  // Fills out[0..n) with standard normals.
  void FillNormal(double* out, std::size_t n);
  void FillUniform(double* out, std::size_t n);

 private:
  void Refill();
  std::array<std::uint64_t, 2> key_;
  std::array<std::uint64_t, 4> counter_;
  std::array<std::uint64_t, 4> block_{};
  int next_ = 4;
  bool have_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

inline Rng MakeStream(std::uint64_t job_seed, std::uint64_t trial, Purpose purpose,
                      std::uint32_t substream = 0) {
  return Rng(StreamKey{job_seed, trial, static_cast<std::uint32_t>(purpose), substream});
}

}  // namespace mcb
