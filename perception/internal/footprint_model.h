#pragma once
// The cap fit's per-pixel model (perception/cap_fit.h): the coverage that a cap predicts for one pixel
// footprint (centre ray c, axes du, dv) with a straight edge bent by the cap's curvature, and its
// gradient in (delta_az, delta_el, rho). One footprint at a time (FootprintModel) and as a batch over
// structure-of-arrays (EvaluateFootprints), the fit's inner loop: written without branches, so it
// vectorises (and is compiled for AVX-512, AVX2 and the baseline, chosen at load time), with the very
// same operations in the same order as the single one, so both give the same bits.

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/units.h"

namespace eyecatch::perception::internal {

// What every footprint's model needs of the cap (unit axis a, half-angle rho): also the tangents of
// azimuth and elevation at a, the gradient's basis.
struct CapTerms {
  double a[3], t_az[3], t_el[3];
  double rho, sin_rho, cos_rho, cot_rho, half_cot_rho, half_inv_sin2;  // 0.5 cot(rho), 0.5 / sin^2(rho)
  CapTerms(const Eigen::Vector3d& axis, double rho);
};

// The model of one footprint: the predicted coverage, its gradient, and the trapezoid's density f at
// the edge (f > 0: the footprint straddles the edge, so the pixel carries information).
struct FootprintResult {
  double alpha, grad[3], f;
};

namespace detail {
inline double Select(bool take_a, double a, double b) {
  const std::uint64_t m = 0ull - static_cast<std::uint64_t>(take_a);
  return std::bit_cast<double>((std::bit_cast<std::uint64_t>(a) & m) | (std::bit_cast<std::uint64_t>(b) & ~m));
}
inline double Dot(const double* x, double y0, double y1, double y2) { return (x[0] * y0 + x[1] * y1) + x[2] * y2; }
}  // namespace detail

// Inlined into the batch kernel whatever its size, so that the loop vectorises.
#if defined(__GNUC__) || defined(__clang__)
#define EYECATCH_FOOTPRINT_INLINE inline __attribute__((always_inline))
#else
#define EYECATCH_FOOTPRINT_INLINE inline
#endif

// The footprint projected on the edge normal g is a trapezoid (the sum of U(-wu/2, wu/2) and
// U(-wv/2, wv/2), wu = |g . du|, wv = |g . dv|), whose CDF at the signed depth s = rho - phi inside the
// edge, less the curvature's shift cot(rho) m_t / 2 (m_t: the footprint's second moment along the
// edge), is the covered fraction.
EYECATCH_FOOTPRINT_INLINE FootprintResult FootprintModel(const CapTerms& cap, double cx, double cy, double cz,
                                                         double ux, double uy, double uz, double vx, double vy,
                                                         double vz) {
  using detail::Dot;
  using detail::Select;
  const double* a = cap.a;
  const double cos_phi = Dot(a, cx, cy, cz);
  const double axc0 = a[1] * cz - a[2] * cy, axc1 = a[2] * cx - a[0] * cz, axc2 = a[0] * cy - a[1] * cx;
  const double sin_phi = std::sqrt((axc0 * axc0 + axc1 * axc1) + axc2 * axc2);
  // rho - phi without an arctangent: x = sin(rho - phi), and asin x = x + x^3 / 6 to 1e-11 rad for
  // |x| < 0.01; beyond, the footprint (far smaller) is wholly in or out, so the clamp is harmless.
  const double x = cap.sin_rho * cos_phi - cap.cos_rho * sin_phi;
  const bool behind = cap.cos_rho * cos_phi + cap.sin_rho * sin_phi < 0;  // |rho - phi| > pi / 2
  const double series = x + x * x * x / 6.0;
  const double rho_minus_phi = Select(behind, -0.5 * kPi,
                                      Select(series < -0.5, -0.5, Select(0.5 < series, 0.5, series)));
  // Off the axis, one division: the unit tangents g (along increasing phi) and t = c x g (along the
  // edge) are (cos_phi c - a) / sin_phi and axc / sin_phi, and only their dot products are needed.
  const bool off_axis = sin_phi > 1e-12;
  const double inv = 1.0 / Select(off_axis, sin_phi, 1.0);
  const double g0 = cos_phi * cx - a[0], g1 = cos_phi * cy - a[1], g2 = cos_phi * cz - a[2];
  const double tu = ((axc0 * ux + axc1 * uy) + axc2 * uz) * inv, tv = ((axc0 * vx + axc1 * vy) + axc2 * vz) * inv;
  // On the axis, every direction is the edge's normal: the axes' lengths.
  const double nu = std::sqrt((ux * ux + uy * uy) + uz * uz), nv = std::sqrt((vx * vx + vy * vy) + vz * vz);
  const double wu = Select(off_axis, std::abs((g0 * ux + g1 * uy) + g2 * uz) * inv, nu);
  const double wv = Select(off_axis, std::abs((g0 * vx + g1 * vy) + g2 * vz) * inv, nv);
  const double m_t = Select(off_axis, (tu * tu + tv * tv) * (1.0 / 12.0), (nu * nu + nv * nv) / 24.0);
  const double ds_daz = Select(off_axis, Dot(cap.t_az, cx, cy, cz) * inv, 0.0);
  const double ds_del = Select(off_axis, Dot(cap.t_el, cx, cy, cz) * inv, 0.0);
  const double s = rho_minus_phi - cap.half_cot_rho * m_t;

  // The trapezoid of half-widths A (support) and B (flat top), its CDF F and density f at s.
  const double A = 0.5 * (wu + wv), B = 0.5 * std::abs(wu - wv);
  const double h = 1.0 / (A + B), as = std::abs(s), d = A - as;
  const double tail = h * d * d / (2.0 * (A - B));
  const bool flat = as <= B;
  const double F_in = Select(flat, 0.5 + h * s, Select(s < 0, tail, 1.0 - tail));
  const double f_in = Select(flat, h, h * d / (A - B));
  const bool point = !(A > 1e-15), below = s <= -A, above = s >= A;
  const double F_point = Select(s > 0, 1.0, Select(s < 0, 0.0, 0.5));
  FootprintResult r;
  r.alpha = Select(point, F_point, Select(below, 0.0, Select(above, 1.0, F_in)));
  r.f = Select(point | below | above, 0.0, f_in);
  r.grad[0] = r.f * ds_daz;
  r.grad[1] = r.f * ds_del;
  r.grad[2] = r.f * (1.0 + m_t * cap.half_inv_sin2);
  return r;
}

// Whether the model gives a footprint (centre c, reach = |du| + |dv|) exactly 1 (+1, wholly inside the
// cap) or 0 (-1, wholly outside), from the cosine alone (no trigonometry): 0 when it may straddle the
// edge. A footprint (and each of its sub-pixels) lies within m = reach / 2 of its centre, and the
// model's edge offset is at most A + cot(rho) m_t / 2 with A <= reach / 2 and m_t <= reach^2 / 12; a
// margin of 1e-3 m covers the arcsine's series. Then phi < rho - m_in by cos phi > cos rho + m_in
// sin rho (as cos(rho - m) <= cos rho + m sin rho), and phi > rho + m_out by cos phi < cos rho -
// m_out sin rho - m_out^2 / 2.
EYECATCH_FOOTPRINT_INLINE std::int32_t FootprintSide(const CapTerms& cap, double cx, double cy, double cz,
                                                     double reach) {
  const double cos_phi = detail::Dot(cap.a, cx, cy, cz);
  const double m_out = 0.5005 * reach, m_in = m_out + cap.cot_rho * reach * reach * (1.0 / 24.0);
  const bool in = (cap.rho > m_in) & (cos_phi > cap.cos_rho + m_in * cap.sin_rho);
  const bool out = cos_phi < cap.cos_rho - m_out * cap.sin_rho - 0.5 * m_out * m_out;
  return static_cast<std::int32_t>(in) - static_cast<std::int32_t>(out & !in);
}

// Footprints as arrays (centre c, axes du, dv): nine planes of doubles.
class Footprints {
 public:
  std::size_t size() const { return n_; }
  void clear() { n_ = 0; }
  void reserve(std::size_t n);
  void push_back(const Eigen::Vector3d& c, const Eigen::Vector3d& du, const Eigen::Vector3d& dv) {
    if (n_ == capacity_) reserve(capacity_ < 8 ? 16 : 2 * capacity_);
    double* d = data_.data() + n_++;
    const double v[9] = {c.x(), c.y(), c.z(), du.x(), du.y(), du.z(), dv.x(), dv.y(), dv.z()};
    for (int j = 0; j < 9; ++j) d[j * capacity_] = v[j];
  }
  void push_back(const Footprints& from, std::size_t i) {  // a copy of from's i-th
    if (n_ == capacity_) reserve(capacity_ < 8 ? 16 : 2 * capacity_);
    double* d = data_.data() + n_++;
    const double* f = from.data_.data() + i;
    for (int j = 0; j < 9; ++j) d[j * capacity_] = f[j * from.capacity_];
  }
  // Plane j: 0-2 the centres' x, y, z, 3-5 du's, 6-8 dv's.
  const double* plane(int j) const { return data_.data() + j * capacity_; }

 private:
  std::vector<double> data_;
  std::size_t n_ = 0, capacity_ = 0;
};

struct FootprintModels {
  std::vector<double> alpha, grad0, grad1, grad2, f;
};

// side[i] = FootprintSide(cap, centre of in[i], reach[i]) (reach: one per footprint).
void FootprintSides(const CapTerms& cap, const Footprints& in, const std::vector<double>& reach,
                    std::vector<std::int32_t>* side);

// The models of all footprints: out[i] = FootprintModel(cap, in[i]).
void EvaluateFootprints(const CapTerms& cap, const Footprints& in, FootprintModels* out);

}  // namespace eyecatch::perception::internal
