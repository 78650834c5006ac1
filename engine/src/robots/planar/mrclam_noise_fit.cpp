// MRCLAM noise calibration (the estimators: mrclam_noise_fit.h). Robust scale: the median
// absolute deviation times 1.4826, the normal's consistency factor (Huber & Ronchetti, Robust
// Statistics, 2009, Sec. 5.1).
#include "mcb/robots/planar/mrclam_noise_fit.h"

#include <algorithm>
#include <cmath>

#include "mcb/core/angle.h"
#include "mcb/robots/planar/mrclam_run.h"

namespace mcb {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double hi = v[mid];
  if (v.size() % 2 == 1) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)));
}

double RobustSigma(const std::vector<double>& v, double center) {
  std::vector<double> dev(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) dev[i] = std::abs(v[i] - center);
  return 1.4826 * Median(std::move(dev));
}

double Quantile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(p * static_cast<double>(v.size()),
                                                     static_cast<double>(v.size() - 1)))];
}

// Scale through the origin and the residuals' trimmed mean square per second.
void FitAxis(const std::vector<double>& truth, const std::vector<double>& odo, double window_s,
             double* scale, double* q) {
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    sxy += truth[i] * odo[i];
    sxx += odo[i] * odo[i];
  }
  *scale = sxx > 0.0 ? sxy / sxx : 1.0;
  std::vector<double> e(truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) e[i] = truth[i] - *scale * odo[i];
  const double med = Median(e), limit = 5.0 * RobustSigma(e, med);
  double ss = 0.0;
  std::size_t n = 0;
  for (double r : e) {
    if (std::abs(r - med) > limit) continue;
    ss += r * r;
    ++n;
  }
  *q = n > 0 ? ss / static_cast<double>(n) / window_s : *q;
}

}  // namespace

void ApplyMrclamNoiseFit(const MrclamNoiseFit& fit, double sensor_scale, double motion_scale,
                         BeaconSensorParams* sensor, MotionModelParams* motion) {
  sensor->range_sigma_m = fit.range_sigma_per_m * sensor_scale;
  sensor->range_sigma_per_m = sensor->bearing_sigma_per_m = sensor->heading_sigma_per_m = 0.0;
  sensor->sigma_grows_with_range = true;
  sensor->sigma_min_range_m = 1.0;
  sensor->range_bias_m = fit.range_bias_m;
  sensor->bearing_sigma_rad = fit.bearing_sigma_rad * sensor_scale;
  sensor->bearing_grows_with_range = false;
  sensor->bearing_bias_rad = fit.bearing_bias_rad;
  sensor->use_orientation = false;
  const double eps = std::clamp(fit.range_outlier_fraction, 1e-4, 0.5);
  const double density_ratio = eps / (1.0 - eps) * std::sqrt(2.0 * 3.141592653589793) *
                               sensor->range_sigma_m * 3.0 / std::max(sensor->max_range_m, 1.0);
  sensor->loglik_floor = std::clamp(std::log(density_ratio), -12.5, -2.0);
  motion->rate = fit.odometry;
  motion->rate.q_v_m2ps *= motion_scale;
  motion->rate.q_w_rad2ps *= motion_scale;
}

double FitMrclamOdometryDelay(const std::vector<const MrclamRecording*>& recordings) {
  constexpr double kDt = 0.02;
  struct Series {
    std::vector<double> t, rate;  // Vicon heading rate on the grid
    const MrclamRecording* rec;
  };
  std::vector<Series> series;
  for (const MrclamRecording* rec : recordings) {
    const auto& gt = rec->truth;
    const double lo = std::max(gt.front().time_s, rec->odometry.front().time_s) + 1.0;
    const double hi = std::min(gt.back().time_s, rec->odometry.back().time_s) - 1.0;
    if (!(hi > lo + 10.0)) continue;
    Series s{{}, {}, rec};
    std::vector<double> heading;
    std::size_t j = 0;
    double unwrap = 0.0, last = gt.front().heading_rad;
    std::vector<double> unwrapped(gt.size());
    for (std::size_t i = 0; i < gt.size(); ++i) {
      unwrap += AngleDiff(gt[i].heading_rad, last);
      last = gt[i].heading_rad;
      unwrapped[i] = gt.front().heading_rad + unwrap;
    }
    for (double t = lo; t < hi; t += kDt) {
      while (j + 1 < gt.size() && gt[j + 1].time_s < t) ++j;
      const double u = (t - gt[j].time_s) / std::max(gt[j + 1].time_s - gt[j].time_s, 1e-9);
      s.t.push_back(t);
      heading.push_back(unwrapped[j] + u * (unwrapped[j + 1] - unwrapped[j]));
    }
    const std::size_t n = heading.size();
    std::vector<double> rate(n, 0.0);
    for (std::size_t i = 1; i + 1 < n; ++i) rate[i] = (heading[i + 1] - heading[i - 1]) / (2 * kDt);
    s.rate.assign(n, 0.0);
    for (std::size_t i = 5; i + 5 < n; ++i) {
      double sum = 0.0;
      for (std::size_t k = i - 5; k < i + 5; ++k) sum += rate[k];
      s.rate[i] = sum / 10.0;
    }
    series.push_back(std::move(s));
  }
  double best = 0.0, best_mse = INFINITY;
  for (int step = 0; step <= 50; ++step) {
    const double delay = 0.01 * step;
    double mse = 0.0;
    std::size_t count = 0;
    for (const Series& s : series) {
      const auto& od = s.rec->odometry;
      std::vector<double> w(s.t.size());
      std::size_t j = 0;
      for (std::size_t i = 0; i < s.t.size(); ++i) {  // the odometry row in force at t - delay
        while (j + 1 < od.size() && od[j + 1].time_s <= s.t[i] - delay) ++j;
        w[i] = od[j].w_radps;
      }
      double sxy = 0.0, sxx = 0.0;
      for (std::size_t i = 0; i < w.size(); ++i) {
        sxy += s.rate[i] * w[i];
        sxx += w[i] * w[i];
      }
      const double a = sxx > 0.0 ? sxy / sxx : 1.0;
      for (std::size_t i = 0; i < w.size(); ++i) mse += (s.rate[i] - a * w[i]) * (s.rate[i] - a * w[i]);
      count += w.size();
    }
    if (count > 0 && mse / static_cast<double>(count) < best_mse) {
      best_mse = mse / static_cast<double>(count);
      best = delay;
    }
  }
  return best;
}

double FitMrclamSightingDelay(const std::vector<const MrclamRecording*>& recordings) {
  double best = 0.0, best_mse = INFINITY;
  for (int step = 0; step <= 15; ++step) {
    const double delay = 0.01 * step;
    double ss = 0.0;
    std::size_t n = 0;
    for (const MrclamRecording* rec : recordings) {
      for (const MrclamMeasurementRow& m : rec->measurements) {
        const auto it = rec->subject_of_barcode.find(m.barcode);
        if (it == rec->subject_of_barcode.end() || it->second <= 5) continue;
        const MrclamLandmark* l = nullptr;
        for (const MrclamLandmark& c : rec->landmarks)
          if (c.subject == it->second) l = &c;
        const auto pose = InterpolateTruth(rec->truth, m.time_s - delay, 0.5);
        if (l == nullptr || !pose) continue;
        const double e = AngleDiff(m.bearing_rad, std::atan2(l->y_m - pose->y_m, l->x_m - pose->x_m) -
                                                      pose->heading_rad);
        if (std::abs(e) >= 0.1) continue;
        ss += e * e;
        ++n;
      }
    }
    if (n > 0 && ss / static_cast<double>(n) < best_mse) {
      best_mse = ss / static_cast<double>(n);
      best = delay;
    }
  }
  return best;
}

MrclamNoiseFit FitMrclamNoise(const std::vector<const PlanarRun*>& runs,
                              const std::vector<int>& subjects, const BeaconMap& map,
                              double window_s) {
  MrclamNoiseFit fit;
  fit.subjects = subjects;
  fit.odometry_window_s = window_s;
  std::vector<double> er, en, eb, rr;
  std::vector<double> fwd_truth, fwd_odo, turn_truth, turn_odo;
  for (const PlanarRun* run : runs) {
    for (const PlanarStep& s : run->steps) {
      if (!s.reference_valid) continue;
      for (std::uint32_t k = 0; k < s.sighting_count; ++k) {
        const BeaconSighting& z = run->sightings[s.first_sighting + k];
        const Beacon* b = map.Find(z.id);
        if (b == nullptr) continue;
        const double dx = b->pose.x_m - s.reference.x_m, dy = b->pose.y_m - s.reference.y_m;
        const double r = std::hypot(dx, dy);
        const double r_obs = std::hypot(z.x_m, z.y_m);
        er.push_back(r_obs - r);
        rr.push_back(std::max(r, 1.0));
        eb.push_back(AngleDiff(std::atan2(z.y_m, z.x_m),
                               std::atan2(dy, dx) - s.reference.heading_rad));
      }
    }
    // Odometry windows: from step k to the first step at least window_s later.
    const auto& st = run->steps;
    std::size_t j = 0;
    for (std::size_t k = 0; k < st.size(); k = j) {
      double d = 0.0, turn = 0.0;
      j = k;
      while (j + 1 < st.size() && st[j].time_s - st[k].time_s < window_s) {
        const double dt = st[j + 1].time_s - st[j].time_s;
        d += st[j].odom_v_mps * dt;
        turn += st[j].odom_w_radps * dt;
        ++j;
      }
      if (j == k || st[j].time_s - st[k].time_s < window_s) break;
      // Only windows of about window_s (not across a long odometry gap) with truth at both ends.
      if (st[j].time_s - st[k].time_s > 1.5 * window_s) continue;
      if (!st[k].reference_valid || !st[j].reference_valid) continue;
      const Pose2& a = st[k].reference;
      const Pose2& b = st[j].reference;
      const double dh = AngleDiff(b.heading_rad, a.heading_rad), hm = a.heading_rad + 0.5 * dh;
      fwd_truth.push_back(std::cos(hm) * (b.x_m - a.x_m) + std::sin(hm) * (b.y_m - a.y_m));
      fwd_odo.push_back(d);
      turn_truth.push_back(dh);
      turn_odo.push_back(turn);
    }
  }
  fit.sightings = er.size();
  if (er.size() >= 20) {
    fit.range_bias_m = Median(er);
    for (std::size_t i = 0; i < er.size(); ++i) en.push_back((er[i] - fit.range_bias_m) / rr[i]);
    fit.range_sigma_per_m = RobustSigma(en, Median(en));
    std::size_t out_r = 0;
    std::vector<double> abs_er(er.size());
    for (std::size_t i = 0; i < er.size(); ++i) {
      out_r += std::abs(en[i]) > 3.0 * fit.range_sigma_per_m ? 1 : 0;
      abs_er[i] = std::abs(er[i]);
    }
    fit.range_outlier_fraction = static_cast<double>(out_r) / static_cast<double>(er.size());
    fit.range_p90_abs_m = Quantile(abs_er, 0.9);
    fit.bearing_bias_rad = Median(eb);
    fit.bearing_sigma_rad = RobustSigma(eb, fit.bearing_bias_rad);
    std::size_t out_b = 0;
    for (double e : eb) out_b += std::abs(e - fit.bearing_bias_rad) > 3.0 * fit.bearing_sigma_rad;
    fit.bearing_outlier_fraction = static_cast<double>(out_b) / static_cast<double>(eb.size());
  }
  fit.windows = fwd_truth.size();
  if (fwd_truth.size() >= 20) {
    FitAxis(fwd_truth, fwd_odo, window_s, &fit.odometry.v_scale, &fit.odometry.q_v_m2ps);
    FitAxis(turn_truth, turn_odo, window_s, &fit.odometry.w_scale, &fit.odometry.q_w_rad2ps);
  }
  return fit;
}

}  // namespace mcb
