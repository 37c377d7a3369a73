// Student's t distribution, for CQ-learning's one-sample t-test (cq.hpp): its tail
// probability through the regularized incomplete beta function,
//   P(T > t) = I_{df / (df + t^2)}(df / 2, 1 / 2) / 2   for t >= 0,
// with I_x(a, b) evaluated by its continued fraction (modified Lentz).
#pragma once

namespace sparsecoord {

// I_x(a, b) for a, b > 0 and x in [0, 1]. Throws InputError outside that domain and
// SolverError if the continued fraction does not converge.
double regularized_incomplete_beta(double a, double b, double x);

// P(T > t) and P(T <= t) for T ~ Student t with df > 0 degrees of freedom (df = inf: the
// standard normal). NaN for t = NaN; InputError for df <= 0 or NaN. Accurate to a few ulps
// times the size of lgamma(df / 2) in the far tails too (computed in log space).
double student_t_sf(double t, double df);
double student_t_cdf(double t, double df);

// The two-sided p-value P(|T| >= |t|).
double student_t_two_sided_p(double t, double df);

// The c > 0 with P(|T| >= c) = significance, so that a two-sided test at that significance
// rejects exactly when |t| > c. significance in (0, 1).
double student_t_critical(double significance, double df);

}  // namespace sparsecoord
