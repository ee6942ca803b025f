// The Gauss-Markov discretisation against its closed form, and the smoother's offset propagation
// against the analytic posterior of a single observed offset.
#include <gtest/gtest.h>

#include <cmath>

#include "asv_map_anchoring/anchor_smoother.h"
#include "asv_map_anchoring/gauss_markov.h"

namespace am = asv_map_anchoring;

TEST(GaussMarkov, ClosedForm) {
  const am::GaussMarkovStep s = am::gaussMarkovStep(1.0, 300.0, 1.5);
  EXPECT_NEAR(s.phi, std::exp(-1.0 / 300.0), 1e-15);
  EXPECT_NEAR(s.process_variance, 2.25 * (1.0 - std::exp(-2.0 / 300.0)), 1e-15);
  // Stationarity: var(g_{k+1}) = phi^2 sigma^2 + q = sigma^2, for small and large steps.
  for (double dt : {1e-6, 0.2, 1.0, 300.0, 3000.0}) {
    const am::GaussMarkovStep t = am::gaussMarkovStep(dt, 300.0, 1.5);
    EXPECT_NEAR(t.phi * t.phi * 2.25 + t.process_variance, 2.25, 1e-12) << dt;
  }
  // Composition: two steps of dt are one step of 2 dt (exact, unlike an Euler step).
  const am::GaussMarkovStep one = am::gaussMarkovStep(7.0, 300.0, 1.5);
  const am::GaussMarkovStep two = am::gaussMarkovStep(14.0, 300.0, 1.5);
  EXPECT_NEAR(one.phi * one.phi, two.phi, 1e-15);
  EXPECT_NEAR(one.phi * one.phi * one.process_variance + one.process_variance, two.process_variance,
              1e-14);
  // Continuous-time limit: q -> 2 sigma^2 dt / tau, without cancellation at tiny dt.
  const am::GaussMarkovStep tiny = am::gaussMarkovStep(1e-9, 300.0, 1.5);
  EXPECT_NEAR(tiny.process_variance / (2.0 * 2.25 * 1e-9 / 300.0), 1.0, 1e-6);
}

// One GPS fix observes g at the first state: away from it the offset's marginal variance relaxes
// towards the stationary one as sigma^2 (1 - phi^(2k) (1 - r)), r the posterior/prior variance
// ratio at the fix. Checks the GM factor, its prior and the covariance extraction together against
// that closed form.
TEST(GaussMarkov, OffsetUncertaintyRelaxesAsTheProcess) {
  am::SmootherParams p;
  p.grid_step_s = 1.0;
  p.offset_time_constant_s = 50.0;
  p.offset_horizontal_std_m = 1.0;
  p.offset_vertical_std_m = 2.0;
  p.gps_white_horizontal_std_m = 0.5;
  p.gps_white_vertical_std_m = 1.0;
  p.gps_robust_loss_scale = 1e6;
  p.gps_outlier_gate = 1e6;
  p.odometry_horizontal_std_per_step_m = 1e-5;
  p.odometry_vertical_std_per_step_m = 1e-5;
  p.odometry_max_gap_s = 1.0;
  p.registration_min_std_m = 0.01;
  p.map_start_std_m = 0.5;
  p.solver_max_iterations = 20;
  am::SessionInput in;
  for (int k = 0; k <= 200; ++k) in.estimator.push_back({double(k), Eigen::Vector3d(k, 0, 0)});
  // One fix at the first state; p_0 is pinned by a registration and a tight anchor prior, and
  // the (near-exact) odometry carries p everywhere: g_k beyond the fix is known through the
  // process alone.
  in.gps.push_back({0.0, Eigen::Vector3d(0.3, -0.2, 0.1)});
  in.registrations.push_back(
      {0.0, Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Matrix3d::Identity() * 1e-4});
  in.anchor_prior.available = true;
  in.anchor_prior.mean.setZero();
  in.anchor_prior.covariance = Eigen::Matrix3d::Identity() * 1e-6;
  const am::SmootherResult r = am::smoothSession(in, p);
  // p_0 is known to ~1e-2 m through the registration and the tight anchor: g_0 is observed by the
  // fix with variance v0 = 1 / (1/sigma^2 + 1/(sw^2 + var(p0))).
  const double var_p0 = r.states[0].position_std.x() * r.states[0].position_std.x();
  const double v0 = 1.0 / (1.0 / 1.0 + 1.0 / (0.25 + var_p0));
  EXPECT_NEAR(r.states[0].offset_std.x(), std::sqrt(v0), 1e-3);
  for (int k : {10, 50, 100, 200}) {
    const double phi2k = std::exp(-2.0 * k / 50.0);
    const double expected = 1.0 - phi2k * (1.0 - v0);
    EXPECT_NEAR(r.states[k].offset_std.x() * r.states[k].offset_std.x(), expected, 2e-3) << k;
  }
  // The offset's mean decays with phi^k from the value at the fix.
  for (int k : {25, 50}) {
    EXPECT_NEAR(r.states[k].offset.x(), r.states[0].offset.x() * std::exp(-double(k) / 50.0), 1e-6)
        << k;
  }
}
