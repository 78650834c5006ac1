#pragma once
// Progressive correction of a particle filter's update (Oudjane and Musso, "Progressive
// correction for regularized particle filters", Proc. FUSION 2000; likelihood tempering, Godsill
// and Clapp 2001). A sighting far in the tail of the predicted set, or one much narrower than it,
// gives all the weight to the few particles nearest it: the weighted set's spread is then that
// of a handful of neighbouring particles, far smaller than the posterior's (lab-sim, N = 300:
// sigma x 6 mm against 21 mm with N = 20000 after such a sighting), and the reported covariance
// stays too small for many steps. Instead the likelihood L is applied in stages,
// L^phi_1 ... L^phi_k with sum phi_j = 1, each phi_j the largest that keeps the effective sample
// size at or above a target; between stages the set is resampled and regularised and L is
// evaluated again at the moved particles. In the linear-Gaussian case every stage's target is
// the exact intermediate posterior, and the last one is the posterior.
#include <Eigen/Core>

namespace mcb {

// The largest phi in (0, max_phi] (to 2^-8 of max_phi: a coarser exponent only costs a stage more now and then) with
// ESS(base + phi * loglik) >= target_ess, by bisection; max_phi itself when that keeps the ESS
// at or above the target. base, loglik: log-weights and a log-likelihood per particle (same
// size, loglik finite or -inf). scratch_lw, scratch_w: reused columns.
double TemperingExponent(const Eigen::ArrayXd& base, const Eigen::ArrayXd& loglik, double max_phi,
                         double target_ess, Eigen::ArrayXd* scratch_lw, Eigen::ArrayXd* scratch_w);

}  // namespace mcb
