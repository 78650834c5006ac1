#pragma once
// The particle filter's multiversioned kernels (simd_dispatch.h): each in a baseline, an AVX2 and
// an AVX-512 variant that give bit-identical results, declared here so that the tests can run
// every one. The
// engine calls them through the public functions named in each comment. Columns are raw arrays
// of n doubles that do not overlap.
#include <cstddef>
#include <cstdint>

#include "core/simd_dispatch.h"
#include "core/ziggurat_kernels.h"  // the ziggurat's kernel, in core beside its generator

namespace mcb::simd {

// SinCos (fast_math.h): s[i] = sin(a[i]), c[i] = cos(a[i]).
void SinCosBaseline(const double* a, double* s, double* c, std::size_t n);
void SinCosAvx2(const double* a, double* s, double* c, std::size_t n);
void SinCosAvx512(const double* a, double* s, double* c, std::size_t n);

// SampleOdometryMotion / SampleVelocityMotion (planar_motion_model.h), the move itself: per
// particle heading1 = h + rot1 + sd_rot1 n1, trans = trans + sd_trans n2, rot2 = rot2 +
// sd_rot2 n3; x += trans cos(heading1), y += trans sin(heading1), h = wrap(heading1 + rot2) in
// [-pi, pi), and cos_h, sin_h of the new h.
struct MoveTerms {
  double rot1 = 0.0, sd_rot1 = 0.0, trans = 0.0, sd_trans = 0.0, rot2 = 0.0, sd_rot2 = 0.0;
};
void MoveParticlesBaseline(const MoveTerms& m, const double* n1, const double* n2, const double* n3,
                           double* x, double* y, double* h, double* cos_h, double* sin_h,
                           std::size_t n);
void MoveParticlesAvx2(const MoveTerms& m, const double* n1, const double* n2, const double* n3,
                       double* x, double* y, double* h, double* cos_h, double* sin_h,
                       std::size_t n);
void MoveParticlesAvx512(const MoveTerms& m, const double* n1, const double* n2, const double* n3,
                         double* x, double* y, double* h, double* cos_h, double* sin_h,
                         std::size_t n);

// NormalizeWeights (resample.h): w = exp(lw - max lw) / sum, *log_normalizer = max + log(sum)
// (NaN when no log-weight is finite: then w is uniform); returns the ESS 1 / sum(w^2).
double NormalizeWeightsBaseline(const double* lw, double* w, std::size_t n, double* log_normalizer);
double NormalizeWeightsAvx2(const double* lw, double* w, std::size_t n, double* log_normalizer);
double NormalizeWeightsAvx512(const double* lw, double* w, std::size_t n, double* log_normalizer);

// TemperedEss (resample.h): NormalizeWeights' ESS for lw = base + phi loglik, e = exp(lw - max)
// left in e (scratch).
double TemperedEssBaseline(const double* base, const double* loglik, double phi, double* e,
                           std::size_t n);
double TemperedEssAvx2(const double* base, const double* loglik, double phi, double* e,
                       std::size_t n);
double TemperedEssAvx512(const double* base, const double* loglik, double phi, double* e,
                         std::size_t n);

// TemperedEssAtLeast (resample.h): TemperedEss's ESS for lw = base + phi loglik to within a
// relative 1e-7, from fast::ExpNonPositiveApprox in two passes (the
// maximum as TemperedEss finds it; the weights' sum and sum of squares in one pass); NaN when no
// lw is finite.
double TemperedEssApproxBaseline(const double* base, const double* loglik, double phi,
                                 std::size_t n);
double TemperedEssApproxAvx2(const double* base, const double* loglik, double phi, std::size_t n);
double TemperedEssApproxAvx512(const double* base, const double* loglik, double phi,
                               std::size_t n);

// PlanarParticleFilter::Update, after the sightings: NormalizeWeights of lw into w and, in the
// same passes, lw renormalised in place (RenormalizeLogWeights with that normaliser: the floor
// everywhere when it is NaN) and mean_sums = {sum w x, sum w y, sum w cos_h, sum w sin_h} under
// the normalised w, summed lane by lane exactly as PoseMoments sums them (so that the estimate
// can start from them; NaN, not summed, when the normaliser is NaN). Three passes: the maximum;
// exp and its sum; the scaling with everything else.
double NormalizeFilterWeightsBaseline(double* lw, double* w, const double* x, const double* y,
                                      const double* cos_h, const double* sin_h, std::size_t n,
                                      double* log_normalizer, double mean_sums[4]);
double NormalizeFilterWeightsAvx2(double* lw, double* w, const double* x, const double* y,
                                  const double* cos_h, const double* sin_h, std::size_t n,
                                  double* log_normalizer, double mean_sums[4]);
double NormalizeFilterWeightsAvx512(double* lw, double* w, const double* x, const double* y,
                                    const double* cos_h, const double* sin_h, std::size_t n,
                                    double* log_normalizer, double mean_sums[4]);

// Augmented recovery's likelihood sum (PlanarParticleFilter::Update): the sum over i < n of
// exp(scale l[i]) by fast::ExpNonPositive (0 below exp(-707)), summed in four lanes added in a
// fixed order. Returns false, the sum unset, when some scale l[i] is not <= 0 (positive or NaN:
// outside ExpNonPositive's domain; the caller then uses libm's exp).
bool SumExpScaledBaseline(const double* l, double scale, std::size_t n, double* sum);
bool SumExpScaledAvx2(const double* l, double scale, std::size_t n, double* sum);
bool SumExpScaledAvx512(const double* l, double scale, std::size_t n, double* sum);

// PlanarParticleFilter::Estimate: out = {mean x, mean y, mean heading (circular, from the
// weighted sums of sin_h and cos_h), then the covariance xx, yy, hh, xy, xh, yh} under the
// normalised weights w, heading deviations wrapped about the mean. mean_sums: those four sums
// when already known (NormalizeFilterWeights), so one pass instead of two; nullptr: summed here.
void PoseMomentsBaseline(const double* w, const double* x, const double* y, const double* h,
                         const double* cos_h, const double* sin_h, std::size_t n,
                         const double* mean_sums, double out[9]);
void PoseMomentsAvx2(const double* w, const double* x, const double* y, const double* h,
                     const double* cos_h, const double* sin_h, std::size_t n,
                     const double* mean_sums, double out[9]);
void PoseMomentsAvx512(const double* w, const double* x, const double* y, const double* h,
                       const double* cos_h, const double* sin_h, std::size_t n,
                       const double* mean_sums, double out[9]);

// WeighSightings (beacon_sensor_model.h), one sighting: step_loglik[i] += max(ll_i, floor) for
// the sighting's log-likelihood ll_i under particle i (first: step_loglik[i] = 0 + max(...),
// its old contents unread); when log_weight is not null (the step's last sighting), also
// log_weight[i] += step_loglik[i]. Returns whether any ll_i > floor.
struct SightingTerms {
  double cam_x_m = 0.0, cam_y_m = 0.0, cam_cos = 1.0, cam_sin = 0.0;  // camera in the base frame
  double beacon_x_m = 0.0, beacon_y_m = 0.0;                          // beacon in the map
  double range_m = 0.0, ux = 1.0, uy = 0.0;  // observed range and direction (camera frame)
  double cos_d = 1.0, sin_d = 0.0;           // d = observed minus mapped beacon heading
  double inv_var_r = 0.0, kappa_b = 0.0, kappa_t = 0.0, floor = 0.0;
};
bool AddSightingLogLikBaseline(const SightingTerms& z, const double* x, const double* y,
                               const double* cos_h, const double* sin_h, double* step_loglik,
                               double* log_weight, bool first, std::size_t n);
bool AddSightingLogLikAvx2(const SightingTerms& z, const double* x, const double* y,
                           const double* cos_h, const double* sin_h, double* step_loglik,
                           double* log_weight, bool first, std::size_t n);
bool AddSightingLogLikAvx512(const SightingTerms& z, const double* x, const double* y,
                             const double* cos_h, const double* sin_h, double* step_loglik,
                             double* log_weight, bool first, std::size_t n);

// LikelihoodField::WeighScan (likelihood_field.h), one beam: with the particles in the grid frame
// in cell units (gx, gy; cos and sin of their headings there, gc, gs) and the beam's end point in
// the base frame in cell units (lx, ly), the end point's cell (col, row) = floor(gx + gc lx - gs
// ly, gy + gs lx + gc ly), clamped to [-1, width] x [-1, height] (NaN: -1), is read from the
// padded table (width + 2 columns; the border holds the outside value): out[i] += that value
// (first: out[i] = it, its old contents unread).
struct BeamTerms {
  double lx = 0.0, ly = 0.0;
  int width = 0, height = 0;  // of the unpadded table
};
void AddBeamLogLikBaseline(const BeamTerms& b, const double* gx, const double* gy, const double* gc,
                           const double* gs, const double* padded_table, double* out, bool first,
                           std::size_t n);
void AddBeamLogLikAvx2(const BeamTerms& b, const double* gx, const double* gy, const double* gc,
                       const double* gs, const double* padded_table, double* out, bool first,
                       std::size_t n);
void AddBeamLogLikAvx512(const BeamTerms& b, const double* gx, const double* gy, const double* gc,
                         const double* gs, const double* padded_table, double* out, bool first,
                         std::size_t n);

}  // namespace mcb::simd
