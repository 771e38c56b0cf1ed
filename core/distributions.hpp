#pragma once
// Quantiles of the distributions the statistical tests and confidence intervals need: standard
// normal, Student-t and chi-square (also the non-centrality of Baarda's B-method). Written here
// because no Debian library in the build provides them (Boost is not a dependency); in io, the
// module every other builds on, because trajectory (filter tests) and registration (target
// adjustment) both test with them. Student-t via the regularised incomplete beta function I_x(a, b), evaluated
// by its continued fraction (Lentz's method; Press et al., Numerical Recipes, 3rd ed., sec. 6.4),
// and inverted by safeguarded bisection-Newton; the normal quantile by Acklam's rational
// approximation refined with one Halley step on erfc (relative error < 1e-15).

namespace georeg {

/// Phi^-1(p) for 0 < p < 1. Throws std::invalid_argument otherwise.
double normal_quantile(double p);

/// Regularised incomplete beta I_x(a, b), a, b > 0, 0 <= x <= 1.
double incomplete_beta(double a, double b, double x);

/// CDF of Student's t with `dof` > 0 degrees of freedom.
double student_t_cdf(double t, double dof);

/// t such that student_t_cdf(t, dof) = p, for 0 < p < 1 and dof > 0.
double student_t_quantile(double p, double dof);

/// CDF of chi^2 with `dof` > 0 degrees of freedom (regularised lower incomplete gamma P(dof/2, x/2)).
double chi_square_cdf(double x, double dof);

/// x such that chi_square_cdf(x, dof) = p, for 0 < p < 1 and dof > 0.
double chi_square_quantile(double p, double dof);

/// Non-centrality lambda0 of a chi^2(dof) test at significance alpha that is detected with
/// probability `power` (Baarda's B-method: 1-D gives lambda0 = 17.07 for alpha 0.001, power 0.80).
double noncentrality_for_power(double alpha, double power, double dof);

}  // namespace georeg
