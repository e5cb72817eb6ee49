// Issue 17: "on a drag-free ball the spherical-measurement UKF and EKF end worse than the converted-
// measurement KF (50 vs 43 mm position RMSE over 20 seeds, same data)". On the simulated throw of
// simulated_throw.h (drag-free, z = [az, el, range] with its true R) they do not: the test below runs the
// three filters on the same 20 runs and asserts the spherical filters' position RMSE is at most the KF's,
// with the simulator's R and with R evaluated at the noisy measurement, as perception computes it.
// Measured when written (20 runs, RMSE over frames 1..): KF 68.1, EKF 65.1, UKF 65.1 mm (R true);
// KF 76.7, EKF 72.4, UKF 72.4 mm (R at the measured z).
// DISABLED_Table is the experiment behind it (run with --gtest_also_run_disabled_tests; RUNS=n, MODE=0|1|2):
// noise levels x filter options (iterations, sigma-point scaling, gate, velocity prior, q), with the RMSE
// split into frames 1-5, 6-30 and 31+.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "estimator/ball_tracker.h"
#include "tests/estimator/simulated_throw.h"

namespace eyecatch::estimator {
namespace {

using namespace test;  // NOLINT

struct Result {
  double rmse = 0, rmse_early = 0, rmse_mid = 0, rmse_late = 0, worst_run = 0;
  int rejected = 0, reinit = 0;
};

// MODE 0: simulated_throw's measurements; 1: R evaluated at the measured z (as perception does);
// 2: and the range noise in 1/range (range from the ball's angular size), R at the measured z.
int g_mode = 0;

BallMeasurement MeasureMode(const Scenario& s, const std::vector<Frame>& truth, std::size_t k, int run) {
  BallMeasurement m = Measure(s, truth, k, run);
  if (g_mode == 0) return m;
  const Eigen::Vector3d p_E = m.X_WE.inverse() * Eigen::Vector3d(truth[k].x.head<3>());
  const Eigen::Vector3d z_true = EyeSphericalFromPoint<double>(p_E);
  if (g_mode == 2) {
    const double n = (m.z[2] - z_true[2]) / (s.depth_weber * z_true[2]);
    m.z[2] = z_true[2] / (1.0 + s.depth_weber * n);
  }
  const Eigen::Vector3d p_meas = PointFromEyeSpherical<double>(m.z);
  const double ecc = std::acos(std::clamp(p_meas.normalized().x(), -1.0, 1.0));
  const double sigma = s.acuity_rad * (1.0 + ecc / s.e2_rad);
  const Eigen::Vector3d sd(sigma / std::cos(m.z[1]), sigma, s.depth_weber * m.z[2]);
  m.R = sd.cwiseAbs2().asDiagonal();
  return m;
}

// VARY=1 (DISABLED_Table only): run i is its own throw, from 3.5-7 m with a 0.8-1.5 s flight to a point in
// front of the eye, and a truth without process noise (the closed loop's ball).
bool g_vary = false;
Scenario ForRun(const Scenario& s0, int run) {
  if (!g_vary) return s0;
  Scenario s = s0;
  const double u = (run % 5) / 4.0, w = (run / 5 % 4) / 3.0, side = ((run * 7) % 11) / 10.0 - 0.5;
  const double d = 3.5 + 3.5 * u, T = 0.8 + 0.7 * w;
  s.p0 = Eigen::Vector3d(d, side, 1.3);
  const Eigen::Vector3d target(0.45, 0.25 * side, 1.2);
  s.v0 = (target - s.p0 - 0.5 * T * T * s.model.g_W) / T;
  s.end_s = T;
  s.q = 0.0;
  return s;
}

Result Simulate(const Scenario& s0, const TrackerOptions& o, int runs) {
  double sq = 0, sq_e = 0, sq_m = 0, sq_l = 0;
  int n = 0, n_e = 0, n_m = 0, n_l = 0;
  Result r;
  for (int run = 0; run < runs; ++run) {
    const Scenario s = ForRun(s0, run);
    const std::vector<double> times = FrameTimes(s);
    const std::vector<Frame> truth = SimulateTruth(s, times, run);
    BallTracker tracker(o);
    double run_sq = 0;
    int run_n = 0;
    for (std::size_t k = 0; k < truth.size(); ++k) {
      const UpdateReport report = tracker.Update(MeasureMode(s, truth, k, run));
      if (report.outcome == MeasurementOutcome::kRejected) ++r.rejected;
      if (report.outcome == MeasurementOutcome::kReinitialised) ++r.reinit;
      if (k == 0) continue;
      const double e2 = (truth[k].x.head<3>() - tracker.estimate()->x.head<3>()).squaredNorm();
      sq += e2, ++n, run_sq += e2, ++run_n;
      if (k <= 5) sq_e += e2, ++n_e;
      else if (k <= 30) sq_m += e2, ++n_m;
      else sq_l += e2, ++n_l;
    }
    r.worst_run = std::max(r.worst_run, std::sqrt(run_sq / run_n));
  }
  r.rmse = std::sqrt(sq / n);
  r.rmse_early = std::sqrt(sq_e / n_e);
  r.rmse_mid = std::sqrt(sq_m / n_m);
  r.rmse_late = std::sqrt(sq_l / n_l);
  return r;
}

void Print(const char* name, const Result& r) {
  std::printf("%-34s rmse %6.2f mm | k1-5 %7.2f k6-30 %6.2f k31+ %6.2f | worst run %6.2f | rej %d reinit %d\n", name,
              1e3 * r.rmse, 1e3 * r.rmse_early, 1e3 * r.rmse_mid, 1e3 * r.rmse_late, 1e3 * r.worst_run, r.rejected,
              r.reinit);
}

Result RunFilter(const Scenario& s, const char* filter, int runs) {
  TrackerOptions o;
  o.filter = filter;
  o.model = s.model;
  o.accel_noise_psd = s.q;
  return Simulate(s, o, runs);
}

TEST(SphericalVsConverted, SphericalFiltersAreNoWorseThanTheKfOnTwentyRunsOfTheSameData) {
  const Scenario s;
  for (int mode : {0, 1}) {
    g_mode = mode;
    SCOPED_TRACE(mode == 0 ? "R true" : "R at the measured z");
    const Result kf = RunFilter(s, "kf", 20), ekf = RunFilter(s, "ekf", 20), ukf = RunFilter(s, "ukf", 20);
    std::printf("mode %d position RMSE over 20 runs: kf %.2f mm, ekf %.2f mm, ukf %.2f mm\n", mode, 1e3 * kf.rmse,
                1e3 * ekf.rmse, 1e3 * ukf.rmse);
    EXPECT_LE(ukf.rmse, kf.rmse);
    EXPECT_LE(ekf.rmse, kf.rmse);
    EXPECT_NEAR(ekf.rmse, ukf.rmse, 1e-3);  // no drag: the two spherical filters agree to a millimetre
  }
  g_mode = 0;
}

TEST(SphericalVsConverted, DISABLED_Table) {
  const int runs = std::getenv("RUNS") ? std::atoi(std::getenv("RUNS")) : 20;
  g_mode = std::getenv("MODE") ? std::atoi(std::getenv("MODE")) : 0;
  g_vary = std::getenv("VARY") && std::atoi(std::getenv("VARY")) == 1;
  // (reset below so that later tests see simulated_throw's measurements)
  struct Noise {
    const char* name;
    double acuity_arcmin, weber;
  };
  for (const Noise& nz : {Noise{"default 1', 5%", 1.0, 0.05}, Noise{"machine 0.18', 0.15%", 0.18, 0.0015},
                          Noise{"human 1', 10%", 1.0, 0.10}, Noise{"coarse 10', 10%", 10.0, 0.10}}) {
    Scenario s;
    s.acuity_rad = nz.acuity_arcmin * kArcmin;
    s.depth_weber = nz.weber;
    std::printf("== %s, %d runs\n", nz.name, runs);
    auto base = [&](const char* f) {
      TrackerOptions o;
      o.filter = f;
      o.model = s.model;
      o.accel_noise_psd = s.q;
      return o;
    };
    Print("kf", Simulate(s, base("kf"), runs));
    Print("ekf", Simulate(s, base("ekf"), runs));
    Print("ukf", Simulate(s, base("ukf"), runs));
    {
      auto o = base("ukf");
      o.update_iterations = 1;
      Print("ukf iter1", Simulate(s, o, runs));
      o = base("ekf");
      o.update_iterations = 1;
      Print("ekf iter1", Simulate(s, o, runs));
    }
    for (double a : {0.5, 0.1, 1e-3}) {
      auto o = base("ukf");
      o.ukf_alpha = a;
      char buf[64];
      std::snprintf(buf, sizeof buf, "ukf alpha %g", a);
      Print(buf, Simulate(s, o, runs));
    }
    {
      auto o = base("ukf");
      o.ukf_kappa = -3;
      Print("ukf kappa -3", Simulate(s, o, runs));
    }
    for (const char* f : {"kf", "ekf", "ukf"}) {
      auto o = base(f);
      o.gate_probability = 1.0;
      Print((std::string(f) + " no gate").c_str(), Simulate(s, o, runs));
    }
    for (double v : {1.0, 10.0}) {
      for (const char* f : {"kf", "ukf"}) {
        auto o = base(f);
        o.initial_velocity_sigma_mps = v;
        Print((std::string(f) + " v0 sigma " + std::to_string(v)).c_str(), Simulate(s, o, runs));
      }
    }
    for (double q : {0.005, 0.5}) {
      for (const char* f : {"kf", "ukf"}) {
        auto o = base(f);
        o.accel_noise_psd = q;
        Print((std::string(f) + " q " + std::to_string(q)).c_str(), Simulate(s, o, runs));
      }
    }
  }
  g_mode = 0;
  g_vary = false;
}

}  // namespace
}  // namespace eyecatch::estimator
