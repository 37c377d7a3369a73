#include "sparsecoord/student_t.hpp"

#include "sparsecoord/errors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace sparsecoord {
namespace {

constexpr double kTiny = 1e-300;        // keeps Lentz's denominators away from zero
constexpr double kConverged = 1e-15;    // relative size of the last continued-fraction factor
constexpr int kMaxTerms = 100000;       // enough for a, b up to ~1e9
constexpr double kInf = std::numeric_limits<double>::infinity();

double guard(double v) { return std::abs(v) < kTiny ? kTiny : v; }

double log_beta(double a, double b) { return std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b); }

// The continued fraction K with I_x(a, b) = x^a (1 - x)^b K / (a B(a, b)), by the modified
// Lentz method; it converges quickly for x < (a + 1) / (a + b + 2).
double beta_fraction(double a, double b, double x) {
  double c = 1.0;
  double d = 1.0 / guard(1.0 - (a + b) * x / (a + 1.0));
  double h = d;
  for (int m = 1; m <= kMaxTerms; ++m) {
    const double m2 = 2.0 * m;
    double coefficient = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    d = 1.0 / guard(1.0 + coefficient * d);
    c = guard(1.0 + coefficient / c);
    h *= d * c;
    coefficient = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    d = 1.0 / guard(1.0 + coefficient * d);
    c = guard(1.0 + coefficient / c);
    const double factor = d * c;
    h *= factor;
    if (std::abs(factor - 1.0) < kConverged) return h;
  }
  throw SolverError("incomplete beta: the continued fraction did not converge (a = " + std::to_string(a) +
                    ", b = " + std::to_string(b) + ", x = " + std::to_string(x) + ")");
}

// I_x(a, b) from the logarithms of x and y = 1 - x, so that callers can avoid forming 1 - x
// (and x itself may underflow while x^a does not).
double incomplete_beta_logs(double a, double b, double log_x, double log_y) {
  if (log_x == -kInf) return 0.0;
  if (log_y == -kInf) return 1.0;
  const double x = std::exp(log_x), y = std::exp(log_y);
  const double front = std::exp(a * log_x + b * log_y - log_beta(a, b));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_fraction(a, b, x) / a;
  return 1.0 - front * beta_fraction(b, a, y) / b;  // the symmetry I_x(a, b) = 1 - I_y(b, a)
}

void check_df(double df) {
  if (!(df > 0.0)) throw InputError("df must be > 0, got " + std::to_string(df));
}

// P(T > t) for t >= 0.
double upper_tail(double t, double df) {
  if (t == kInf) return 0.0;
  if (df == kInf) return 0.5 * std::erfc(t / std::sqrt(2.0));
  // log x = log(df / (df + t^2)), log y = log(t^2 / (df + t^2)), without overflow.
  const double u = std::log(df), v = 2.0 * std::log(t);
  const double hi = std::max(u, v), lo = std::min(u, v);
  const double log_sum = lo == -kInf ? hi : hi + std::log1p(std::exp(lo - hi));
  return 0.5 * incomplete_beta_logs(0.5 * df, 0.5, u - log_sum, v - log_sum);
}

}  // namespace

double regularized_incomplete_beta(double a, double b, double x) {
  if (!(a > 0.0) || !(b > 0.0) || a == kInf || b == kInf)
    throw InputError("incomplete beta needs finite a > 0 and b > 0, got a = " + std::to_string(a) +
                     ", b = " + std::to_string(b));
  if (!(x >= 0.0 && x <= 1.0)) throw InputError("incomplete beta needs x in [0, 1], got " + std::to_string(x));
  return incomplete_beta_logs(a, b, std::log(x), std::log1p(-x));
}

double student_t_sf(double t, double df) {
  check_df(df);
  if (std::isnan(t)) return t;
  return t >= 0.0 ? upper_tail(t, df) : 1.0 - upper_tail(-t, df);
}

double student_t_cdf(double t, double df) {
  check_df(df);
  if (std::isnan(t)) return t;
  return t <= 0.0 ? upper_tail(-t, df) : 1.0 - upper_tail(t, df);
}

double student_t_two_sided_p(double t, double df) {
  check_df(df);
  if (std::isnan(t)) return t;
  return std::min(1.0, 2.0 * upper_tail(std::abs(t), df));
}

double student_t_critical(double significance, double df) {
  check_df(df);
  if (!(significance > 0.0 && significance < 1.0))
    throw InputError("significance must be in (0, 1), got " + std::to_string(significance));
  // Bracket, then bisect: p is strictly decreasing in |t|.
  double lo = 0.0, hi = 1.0;
  while (student_t_two_sided_p(hi, df) >= significance) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e300)
      throw InputError("significance " + std::to_string(significance) + " is too small for df = " +
                       std::to_string(df));
  }
  while (hi - lo > 4.0 * std::numeric_limits<double>::epsilon() * hi) {
    const double mid = 0.5 * (lo + hi);
    (student_t_two_sided_p(mid, df) >= significance ? lo : hi) = mid;
  }
  return hi;
}

}  // namespace sparsecoord
