// Levenberg-Marquardt after Madsen, Nielsen and Tingleff, "Methods for Non-Linear Least Squares
// Problems" (2004), Algorithm 3.16 (damping update by gain ratio) with Marquardt's scaling
// diag(J'WJ); gradient descent after the ENMT482 report, Appendix 1.1, Eq. 7, with Armijo
// backtracking (Nocedal and Wright, "Numerical Optimization", Algorithm 3.1).
#include "mcb/robots/rail/calib/least_squares.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace mcb {
namespace {

bool Feasible(RailCurve curve, const std::vector<double>& p, double x_min) {
  for (double v : p)
    if (!std::isfinite(v)) return false;
  return curve != RailCurve::kInverse || p[1] + x_min > 1e-6;
}

double Cost(RailCurve curve, const std::vector<double>& p, const std::vector<double>& x,
            const std::vector<double>& z, const std::vector<double>& w) {
  double c = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (w[i] <= 0.0) continue;
    const double r = z[i] - EvalRailCurve(curve, p, x[i]);
    c += w[i] * r * r;
  }
  return c;
}

// Normal equations A = J'WJ and g = J'W r.
void Normal(RailCurve curve, const std::vector<double>& p, const std::vector<double>& x,
            const std::vector<double>& z, const std::vector<double>& w, Eigen::MatrixXd* A,
            Eigen::VectorXd* g) {
  const int n = static_cast<int>(p.size());
  A->setZero(n, n);
  g->setZero(n);
  Eigen::VectorXd J(n);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (w[i] <= 0.0) continue;
    EvalRailCurveParamJacobian(curve, p, x[i], J.data());
    const double r = z[i] - EvalRailCurve(curve, p, x[i]);
    A->noalias() += w[i] * J * J.transpose();
    *g += w[i] * r * J;
  }
}

double MinOf(const std::vector<double>& x) {
  double m = std::numeric_limits<double>::infinity();
  for (double v : x) m = std::min(m, v);
  return m;
}

}  // namespace

LeastSquaresResult FitCurveLm(RailCurve curve, const std::vector<double>& x,
                              const std::vector<double>& z, const std::vector<double>& w,
                              std::vector<double> p0, int max_iterations) {
  const double x_min = MinOf(x);
  LeastSquaresResult res;
  res.params = std::move(p0);
  res.cost = Cost(curve, res.params, x, z, w);
  const int n = static_cast<int>(res.params.size());
  Eigen::MatrixXd A;
  Eigen::VectorXd g;
  double lambda = 1e-3;
  for (int it = 0; it < max_iterations; ++it) {
    res.iterations = it + 1;
    Normal(curve, res.params, x, z, w, &A, &g);
    bool improved = false;
    for (int tries = 0; tries < 30 && !improved; ++tries) {
      Eigen::MatrixXd Ad = A;
      for (int j = 0; j < n; ++j) Ad(j, j) += lambda * std::max(A(j, j), 1e-12);
      const Eigen::VectorXd dp = Ad.ldlt().solve(g);
      std::vector<double> trial = res.params;
      for (int j = 0; j < n; ++j) trial[j] += dp[j];
      const double c = Feasible(curve, trial, x_min) ? Cost(curve, trial, x, z, w)
                                                     : std::numeric_limits<double>::infinity();
      if (c < res.cost) {
        const double rel = (res.cost - c) / std::max(res.cost, 1e-300);
        res.params = std::move(trial);
        res.cost = c;
        lambda = std::max(lambda / 3.0, 1e-12);
        improved = true;
        if (rel < 1e-12) {
          res.converged = true;
          return res;
        }
      } else {
        lambda *= 4.0;
      }
    }
    if (!improved) {  // no descent direction left: at a minimum to working precision
      res.converged = true;
      return res;
    }
  }
  return res;
}

LeastSquaresResult FitCurveGradientDescent(RailCurve curve, const std::vector<double>& x,
                                           const std::vector<double>& z,
                                           const std::vector<double>& w, std::vector<double> p0,
                                           int max_iterations) {
  const double x_min = MinOf(x);
  LeastSquaresResult res;
  res.params = std::move(p0);
  res.cost = Cost(curve, res.params, x, z, w);
  const int n = static_cast<int>(res.params.size());
  Eigen::MatrixXd A;
  Eigen::VectorXd g;
  double alpha = 1.0;
  for (int it = 0; it < max_iterations; ++it) {
    res.iterations = it + 1;
    Normal(curve, res.params, x, z, w, &A, &g);  // -grad J / 2 = J'W r = g
    const double g2 = g.squaredNorm();
    if (g2 < 1e-30) {
      res.converged = true;
      return res;
    }
    alpha *= 2.0;
    bool stepped = false;
    for (int tries = 0; tries < 60; ++tries, alpha *= 0.5) {
      std::vector<double> trial = res.params;
      for (int j = 0; j < n; ++j) trial[j] += alpha * g[j];
      if (!Feasible(curve, trial, x_min)) continue;
      const double c = Cost(curve, trial, x, z, w);
      if (c <= res.cost - 1e-4 * alpha * g2) {  // Armijo sufficient decrease (cost = |r|^2)
        const double rel = (res.cost - c) / std::max(res.cost, 1e-300);
        res.params = std::move(trial);
        res.cost = c;
        stepped = true;
        if (rel < 1e-13) {
          res.converged = true;
          return res;
        }
        break;
      }
    }
    if (!stepped) {
      res.converged = true;
      return res;
    }
  }
  return res;
}

LeastSquaresResult FitCurve(FitMethod method, RailCurve curve, const std::vector<double>& x,
                            const std::vector<double>& z, const std::vector<double>& w,
                            std::vector<double> p0) {
  return method == FitMethod::kGradientDescent
             ? FitCurveGradientDescent(curve, x, z, w, std::move(p0))
             : FitCurveLm(curve, x, z, w, std::move(p0));
}

std::vector<double> InitialInverseParams(const std::vector<double>& x,
                                         const std::vector<double>& z,
                                         const std::vector<double>& w) {
  const double x_min = MinOf(x);
  std::vector<double> best = {0.3, 0.05, 0.0, 0.0};
  double best_cost = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 60; ++i) {
    // k2 from just above -x_min to 10 m, log-spaced in (k2 + x_min).
    const double k2 = -x_min + 1e-3 * std::pow(1e4, i / 60.0);
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (std::size_t j = 0; j < x.size(); ++j) {
      if (w[j] <= 0.0) continue;
      const Eigen::Vector3d phi(1.0 / (k2 + x[j]), 1.0, x[j]);
      A.noalias() += w[j] * phi * phi.transpose();
      b += w[j] * z[j] * phi;
    }
    const Eigen::Vector3d c = A.ldlt().solve(b);
    std::vector<double> p = {c[0], k2, c[1], c[2]};
    if (!Feasible(RailCurve::kInverse, p, x_min)) continue;
    const double cost = Cost(RailCurve::kInverse, p, x, z, w);
    if (cost < best_cost) {
      best_cost = cost;
      best = p;
    }
  }
  return best;
}

}  // namespace mcb
