#pragma once
// The chi-square distribution with k degrees of freedom, for gates and consistency bands:
//   CDF(x; k) = P(k/2, x/2), the regularised lower incomplete gamma function (series below a + 1,
//   Lentz's continued fraction for the upper tail above), and its quantile by bisection on the CDF
//   (monotone; to a relative 1e-12).
// The NIS of an M-dimensional innovation of a consistent filter is chi-square with M degrees of
// freedom; the NEES of an N-dimensional state averaged over R runs is chi-square with R N degrees of
// freedom divided by R, so its two-sided 99% band is [Q(0.005; R N), Q(0.995; R N)] / R.

namespace eyecatch::estimator {

double ChiSquareCdf(double x, int dof);
// The x with ChiSquareCdf(x, dof) = p, for p in (0, 1); +infinity for p = 1, 0 for p = 0.
double ChiSquareQuantile(double p, int dof);

struct ChiSquareBand {
  double lo = 0.0, hi = 0.0;
  bool Contains(double x) const { return x >= lo && x <= hi; }
};
// The two-sided band of probability `probability` for the mean of `runs` chi-square variables of
// `dof` degrees of freedom each.
ChiSquareBand MeanChiSquareBand(int dof, int runs, double probability);

}  // namespace eyecatch::estimator
