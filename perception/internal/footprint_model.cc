#include "perception/internal/footprint_model.h"

#include <algorithm>

#include "core/check.h"
#include "core/float_math.h"
#include "perception/cap_fit.h"

namespace eyecatch::perception::internal {

CapTerms::CapTerms(const Eigen::Vector3d& axis, double rho_)
    : a{axis.x(), axis.y(), axis.z()}, rho(rho_), sin_rho(std::sin(rho_)), cos_rho(std::cos(rho_)),
      cot_rho(cos_rho / sin_rho) {
  Eigen::Vector3d taz, tel;
  AzElTangents(axis, &taz, &tel);
  for (int i = 0; i < 3; ++i) t_az[i] = taz[i], t_el[i] = tel[i];
  half_cot_rho = 0.5 * cot_rho;
  half_inv_sin2 = 0.5 / (sin_rho * sin_rho);
}

void Footprints::reserve(std::size_t n) {
  if (n <= capacity_) return;
  std::vector<double> data(9 * n);
  for (int j = 0; j < 9; ++j) std::copy_n(data_.data() + j * capacity_, n_, data.data() + j * n);
  data_.swap(data);
  capacity_ = n;
}

namespace {

EYECATCH_SIMD_CLONES
void Kernel(int n, const CapTerms& cap, const double* __restrict cx, const double* __restrict cy,
            const double* __restrict cz, const double* __restrict ux, const double* __restrict uy,
            const double* __restrict uz, const double* __restrict vx, const double* __restrict vy,
            const double* __restrict vz, double* __restrict alpha, double* __restrict g0, double* __restrict g1,
            double* __restrict g2, double* __restrict f) {
  const CapTerms c = cap;  // a local copy: no aliasing with the outputs
  for (int i = 0; i < n; ++i) {
    const FootprintResult r = FootprintModel(c, cx[i], cy[i], cz[i], ux[i], uy[i], uz[i], vx[i], vy[i], vz[i]);
    alpha[i] = r.alpha, g0[i] = r.grad[0], g1[i] = r.grad[1], g2[i] = r.grad[2], f[i] = r.f;
  }
}

EYECATCH_SIMD_CLONES
void SideKernel(int n, const CapTerms& cap, const double* __restrict cx, const double* __restrict cy,
                const double* __restrict cz, const double* __restrict reach, std::int32_t* __restrict side) {
  const CapTerms c = cap;
  for (int i = 0; i < n; ++i) side[i] = FootprintSide(c, cx[i], cy[i], cz[i], reach[i]);
}

}  // namespace

void FootprintSides(const CapTerms& cap, const Footprints& in, const std::vector<double>& reach,
                    std::vector<std::int32_t>* side) {
  EYECATCH_CHECK(reach.size() == in.size(), "one reach per footprint");
  side->resize(in.size());
  SideKernel(static_cast<int>(in.size()), cap, in.plane(0), in.plane(1), in.plane(2), reach.data(), side->data());
}

void EvaluateFootprints(const CapTerms& cap, const Footprints& in, FootprintModels* out) {
  const std::size_t n = in.size();
  for (auto* v : {&out->alpha, &out->grad0, &out->grad1, &out->grad2, &out->f}) v->resize(n);
  Kernel(static_cast<int>(n), cap, in.plane(0), in.plane(1), in.plane(2), in.plane(3), in.plane(4), in.plane(5),
         in.plane(6), in.plane(7), in.plane(8), out->alpha.data(), out->grad0.data(), out->grad1.data(),
         out->grad2.data(), out->f.data());
}

}  // namespace eyecatch::perception::internal
