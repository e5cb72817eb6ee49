#include "estimator/chi_square.h"

#include <cmath>
#include <limits>

#include "core/check.h"

namespace eyecatch::estimator {
namespace {

// P(a, x) by its power series: e^-x x^a / Gamma(a + 1) sum_n x^n / ((a + 1) ... (a + n)).
double GammaPSeries(double a, double x) {
  double term = 1.0 / a, sum = term;
  for (int n = 1; n < 100000; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * 1e-16) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Q(a, x) = 1 - P(a, x) by its continued fraction (modified Lentz).
double GammaQFraction(double a, double x) {
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 100000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

}  // namespace

double ChiSquareCdf(double x, int dof) {
  EYECATCH_CHECK(dof > 0, "chi-square needs dof > 0");
  if (!(x > 0.0)) return 0.0;
  if (std::isinf(x)) return 1.0;
  const double a = 0.5 * dof, y = 0.5 * x;
  return y < a + 1.0 ? GammaPSeries(a, y) : 1.0 - GammaQFraction(a, y);
}

double ChiSquareQuantile(double p, int dof) {
  EYECATCH_CHECK(dof > 0 && p >= 0.0 && p <= 1.0, "chi-square quantile needs dof > 0 and p in [0, 1]");
  if (p == 0.0) return 0.0;
  if (p == 1.0) return std::numeric_limits<double>::infinity();
  double lo = 0.0, hi = dof + 10.0;
  while (ChiSquareCdf(hi, dof) < p) lo = hi, hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ChiSquareCdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

ChiSquareBand MeanChiSquareBand(int dof, int runs, double probability) {
  EYECATCH_CHECK(runs > 0 && probability > 0.0 && probability < 1.0, "band needs runs > 0 and p in (0, 1)");
  const double tail = 0.5 * (1.0 - probability);
  return {ChiSquareQuantile(tail, dof * runs) / runs, ChiSquareQuantile(1.0 - tail, dof * runs) / runs};
}

}  // namespace eyecatch::estimator
