#pragma once
// The particles' genealogy, for the Monte Carlo error of the particle filter's estimate.
// The weighted mean of a particle set is off the posterior mean by a Monte Carlo error of its
// own, and the estimate's error against the truth has the posterior's covariance plus that
// error's: a filter that reports only its set's spread is optimistic by the difference, more so
// with fewer particles (lab-sim: ANEES about 1.0 + 76 / N before this). After resampling the
// particles that descend from one ancestor move together, so the set holds fewer independent
// samples than particles and the error is larger than the importance-sampling one.
// Chan and Lai (Ann. Statist. 41(6), 2013) estimate it from the families of common ancestors:
// V = sum over families f of s_f s_f', s_f = sum over the particles i of f of w_i (x_i - mean)
// (without resampling each particle is its own family and V is the importance-sampling
// variance sum w_i^2 d_i d_i'). Olsson and Douc (Bernoulli 25(2), 2019) take the ancestors a
// fixed number of generations back (the lag) instead of the first ones, which coalesce into one
// family over a long run (V -> 0); a short lag misses correlation that older common ancestry
// carries (V too small), a long one averages over few families (V noisy). A generation here is
// a resampling (the filter resamples adaptively; between resamplings the families are fixed).
// Fresh draws (initialisation, spread recovery, injected particles) start families of their own.
// Once configured, nothing allocates.
#include <Eigen/Core>
#include <vector>

#include "mcb/robots/planar/planar_particles.h"
#include "mcb/robots/planar/planar_types.h"

namespace mcb {

class ParticleLineage {
 public:
  // lag >= 1 resamplings; max_particles: the largest set the filter keeps.
  void Configure(int lag, Eigen::Index max_particles);
  int lag() const { return lag_; }
  // n fresh, independent particles: each its own family.
  void Reset(Eigen::Index n);
  // The set was resampled: new particle k is a copy of old particle ancestors[k].
  void Resampled(const std::vector<int>& ancestors);
  // Particle i was replaced by a fresh draw (injection): a family of its own.
  void Replaced(Eigen::Index i);
  // The covariance of the weighted mean's Monte Carlo error (above) about `mean`, heading
  // deviations wrapped. `weight` normalised, one per particle of `particles`.
  Eigen::Matrix3d MeanCovariance(const Eigen::ArrayXd& weight, const PlanarParticles& particles,
                                 const Pose2& mean);

 private:
  // MeanCovariance when every family is one run of consecutive particles (sorted labels: the
  // sorted resampling schemes without injections), in one pass; the same bits.
  Eigen::Matrix3d RunsCovariance(const int* family, const Eigen::ArrayXd& weight,
                                 const PlanarParticles& particles, const Pose2& mean) const;
  int lag_ = 0;
  Eigen::Index max_ = 0;
  Eigen::Index n_ = 0;
  // labels_[l * max_ + i]: the family label of particle i's ancestor l + 1 resamplings back
  // (the last row is the family); labels < 2 max_: an old particle's index, or max_ + a fresh
  // draw's number (modulo max_: two fresh draws share a label only when more than max_ are
  // drawn within one lag, which merges their families and overstates V slightly).
  std::vector<int> labels_, scratch_;
  Eigen::Index fresh_ = 0;
  std::vector<double> sums_;  // 3 per label, zero between calls
};

}  // namespace mcb
