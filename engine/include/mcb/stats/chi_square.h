#pragma once
// Chi-square and Student-t quantiles for consistency bounds and confidence intervals.
namespace mcb {

// Regularized lower incomplete gamma P(a, x) (Numerical Recipes 3rd ed., 6.2).
double RegularizedGammaP(double a, double x);
// Chi-square CDF with `dof` degrees of freedom.
double ChiSquareCdf(double x, int dof);
// Quantile: the x with ChiSquareCdf(x, dof) = p, 0 < p < 1 (bisection to 1e-12 relative).
double ChiSquareQuantile(double p, int dof);
// Two-sided 97.5% quantile of Student's t with `dof` > 0 degrees of freedom (for 95% CIs).
double StudentT975(double dof);

}  // namespace mcb
