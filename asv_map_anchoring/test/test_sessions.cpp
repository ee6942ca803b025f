// The smoother against simulated truth: three sessions months apart refine the map anchor; a
// session without registration equals an independent GPS/odometry Kalman-RTS smoother; multipath
// fixes do not move the anchor.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cstdio>

#include "asv_common/strict_config.h"
#include "asv_map_anchoring/anchor_smoother.h"
#include "asv_map_anchoring/gauss_markov.h"
#include "synthetic_session.h"

namespace am = asv_map_anchoring;
using am::test::SyntheticConfig;
using am::test::SyntheticSession;

namespace {

am::SmootherParams shippedParams() {
  asv_common::StrictConfig c =
      asv_common::StrictConfig::fromFile(ASV_MAP_ANCHORING_CONFIG_DIR "/anchor_smoother.yaml");
  const am::SmootherParams p = am::readSmootherParams(&c);
  c.finish();
  return p;
}

Eigen::Vector3d interpolate(const std::vector<am::TimedPosition>& s, double t) {
  auto hi = std::upper_bound(s.begin(), s.end(), t,
                             [](double v, const am::TimedPosition& x) { return v < x.t; });
  if (hi == s.begin()) return s.front().position;
  if (hi == s.end()) return s.back().position;
  auto lo = hi - 1;
  const double w = (t - lo->t) / (hi->t - lo->t);
  return (1.0 - w) * lo->position + w * hi->position;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double horizontal(const Eigen::Vector3d& v) {
  return v.head<2>().norm();
}

}  // namespace

TEST(Sessions, ThreeSessionsMonthsApartRefineTheAnchor) {
  const am::SmootherParams params = shippedParams();
  SyntheticConfig cfg;
  cfg.registration_gaps_s = {{120.0, 200.0}, {380.0, 430.0}};  // open water, one wall
  const Eigen::Vector3d anchor_true = am::test::mappingSessionAnchor(cfg, 7);
  std::printf("true anchor [%.3f %.3f %.3f] m\n", anchor_true.x(), anchor_true.y(),
              anchor_true.z());

  am::AnchorPrior prior;  // first session: the GPS-offset statistics
  double previous_std_trace = std::numeric_limits<double>::infinity();
  double previous_error = horizontal(anchor_true);  // the first prior's mean is 0
  for (unsigned session = 1; session <= 3; ++session) {
    SyntheticSession s = am::test::simulateSession(cfg, anchor_true, 1000 + session);
    s.input.anchor_prior = prior;
    const am::SmootherResult r = am::smoothSession(s.input, params);
    ASSERT_TRUE(r.anchor_observed);
    EXPECT_TRUE(r.converged) << r.solver_report;
    const Eigen::Vector3d error = r.anchor - anchor_true;
    const Eigen::Vector3d stated_std = r.anchor_covariance.diagonal().cwiseSqrt();
    std::printf(
        "session %u: anchor error [%.3f %.3f %.3f] m (horizontal %.3f), stated std [%.3f %.3f "
        "%.3f] m\n",
        session, error.x(), error.y(), error.z(), horizontal(error), stated_std.x(), stated_std.y(),
        stated_std.z());
    for (int a = 0; a < 3; ++a) EXPECT_LT(std::abs(error[a]), 2.0 * stated_std[a]) << "axis " << a;
    EXPECT_LT(stated_std.trace(), previous_std_trace);
    EXPECT_LT(horizontal(error), previous_error) << "session " << session;
    previous_std_trace = stated_std.trace();
    previous_error = horizontal(error);

    // Trajectory: smoothed vs raw GPS, horizontal, against truth.
    std::vector<double> smoothed_error, gps_error;
    int covered = 0;
    double std_registered = 0.0, std_gap = 0.0;
    int n_registered = 0, n_gap = 0;
    for (const am::GridState& g : r.states) {
      const Eigen::Vector3d e = g.position - interpolate(s.truth, g.t);
      smoothed_error.push_back(horizontal(e));
      covered +=
          std::abs(e.x()) < 2.0 * g.position_std.x() && std::abs(e.y()) < 2.0 * g.position_std.y();
      const double tau = g.t - cfg.t_start_s;
      if (tau > 150.0 && tau < 170.0) {
        std_gap += g.position_std.x();
        ++n_gap;
      } else if (tau > 250.0 && tau < 350.0) {
        std_registered += g.position_std.x();
        ++n_registered;
      }
    }
    for (const am::TimedPosition& z : s.input.gps)
      gps_error.push_back(horizontal(z.position - interpolate(s.truth, z.t)));
    std_gap /= n_gap;
    std_registered /= n_registered;
    const double smoothed_median = median(smoothed_error), gps_median = median(gps_error);
    const double coverage = static_cast<double>(covered) / r.states.size();
    std::printf(
        "session %u: median horizontal error smoothed %.3f m, raw GPS %.3f m (%.0f%% below); "
        "position std east: registered %.3f m, mid-gap %.3f m; 2-sigma coverage %.2f\n",
        session, smoothed_median, gps_median, 100.0 * (1.0 - smoothed_median / gps_median),
        std_registered, std_gap, coverage);
    // With accurate odometry an 80 s gap adds little: the std is dominated by the anchor's.
    EXPECT_GE(std_gap, std_registered);
    EXPECT_GT(coverage, 0.8);
    if (session == 3) {
      EXPECT_LT(smoothed_median, 0.5 * gps_median);
    }

    prior.available = true;
    prior.mean = r.anchor;
    prior.covariance = r.anchor_covariance;
  }
}

// Independent reference: per axis, a 2-state (p, g) Kalman filter + Rauch-Tung-Striebel smoother
// over the same grid, the same nearest-state association and the same noise model.
struct RtsAxis {
  std::vector<double> mean_p, std_p, mean_g;
};

RtsAxis rtsSmoother(const SyntheticSession& s, const am::SmootherParams& prm, int axis) {
  const double dt = prm.grid_step_s, t0 = s.input.estimator.front().t;
  const int n = static_cast<int>(std::floor((s.input.estimator.back().t - t0) / dt)) + 1;
  const bool vertical = axis == 2;
  const double sg = vertical ? prm.offset_vertical_std_m : prm.offset_horizontal_std_m;
  const double sw = vertical ? prm.gps_white_vertical_std_m : prm.gps_white_horizontal_std_m;
  const double so =
      vertical ? prm.odometry_vertical_std_per_step_m : prm.odometry_horizontal_std_per_step_m;
  const am::GaussMarkovStep gm = am::gaussMarkovStep(dt, prm.offset_time_constant_s, sg);
  std::vector<std::vector<double>> targets(n);
  std::vector<double> o(n);
  for (int k = 0; k < n; ++k) o[k] = interpolate(s.input.estimator, t0 + k * dt)[axis];
  for (const am::TimedPosition& z : s.input.gps) {
    const int k = std::min(n - 1, static_cast<int>(std::lround((z.t - t0) / dt)));
    targets[k].push_back(z.position[axis] - (interpolate(s.input.estimator, z.t)[axis] - o[k]));
  }
  using M2 = Eigen::Matrix2d;
  using V2 = Eigen::Vector2d;
  M2 F;
  F << 1.0, 0.0, 0.0, gm.phi;
  const M2 Q = V2(so * so, gm.process_variance).asDiagonal();
  const Eigen::RowVector2d H(1.0, 1.0);
  std::vector<V2> m(n), m_pred(n);
  std::vector<M2> P(n), P_pred(n);
  for (int k = 0; k < n; ++k) {
    if (k == 0) {
      m_pred[0] = V2(targets[0].empty() ? 0.0 : targets[0][0], 0.0);
      P_pred[0] = V2(1e8, sg * sg).asDiagonal();  // diffuse position, stationary offset
    } else {
      m_pred[k] = F * m[k - 1] + V2(o[k] - o[k - 1], 0.0);
      P_pred[k] = F * P[k - 1] * F.transpose() + Q;
    }
    V2 mk = m_pred[k];
    M2 Pk = P_pred[k];
    for (double z : targets[k]) {
      const double S = (H * Pk * H.transpose())(0, 0) + sw * sw;
      const V2 K = Pk * H.transpose() / S;
      mk += K * (z - (H * mk)(0, 0));
      Pk = (M2::Identity() - K * H) * Pk;
    }
    m[k] = mk;
    P[k] = Pk;
  }
  RtsAxis out;
  out.mean_p.resize(n);
  out.std_p.resize(n);
  out.mean_g.resize(n);
  V2 ms = m[n - 1];
  M2 Ps = P[n - 1];
  for (int k = n - 1; k >= 0; --k) {
    if (k < n - 1) {
      const M2 C = P[k] * F.transpose() * P_pred[k + 1].inverse();
      ms = m[k] + C * (ms - m_pred[k + 1]);
      Ps = P[k] + C * (Ps - P_pred[k + 1]) * C.transpose();
    }
    out.mean_p[k] = ms[0];
    out.std_p[k] = std::sqrt(Ps(0, 0));
    out.mean_g[k] = ms[1];
  }
  return out;
}

TEST(Sessions, WithoutRegistrationTheSmootherIsTheGpsOdometrySmoother) {
  am::SmootherParams params = shippedParams();
  params.gps_robust_loss_scale = 1e6;  // the reference is linear-Gaussian
  params.gps_outlier_gate = 1e6;
  SyntheticConfig cfg;
  cfg.duration_s = 300.0;
  const Eigen::Vector3d anchor_true(0.8, -1.1, 0.4);
  const SyntheticSession with_map = am::test::simulateSession(cfg, anchor_true, 42);
  SyntheticSession without_map = with_map;
  without_map.input.registrations.clear();
  am::AnchorPrior prior;
  prior.available = true;
  prior.mean = Eigen::Vector3d(0.5, -0.9, 0.2);
  prior.covariance = Eigen::Vector3d(0.36, 0.36, 0.81).asDiagonal();
  without_map.input.anchor_prior = prior;

  const am::SmootherResult r = am::smoothSession(without_map.input, params);
  EXPECT_FALSE(r.anchor_observed);
  EXPECT_LT((r.anchor - prior.mean).norm(), 1e-9);
  EXPECT_LT((r.anchor_covariance - prior.covariance).norm(), 1e-6);
  double max_mean_diff = 0.0, max_offset_diff = 0.0, max_std_rel = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    const RtsAxis ref = rtsSmoother(without_map, params, axis);
    ASSERT_EQ(ref.mean_p.size(), r.states.size());
    for (std::size_t k = 0; k < r.states.size(); ++k) {
      max_mean_diff = std::max(max_mean_diff, std::abs(r.states[k].position[axis] - ref.mean_p[k]));
      max_offset_diff =
          std::max(max_offset_diff, std::abs(r.states[k].offset[axis] - ref.mean_g[k]));
      max_std_rel =
          std::max(max_std_rel, std::abs(r.states[k].position_std[axis] / ref.std_p[k] - 1.0));
    }
  }
  std::printf("vs Kalman-RTS: max |dp| %.2e m, max |dg| %.2e m, max relative std difference %.2e\n",
              max_mean_diff, max_offset_diff, max_std_rel);
  EXPECT_LT(max_mean_diff, 1e-4);
  EXPECT_LT(max_offset_diff, 1e-4);
  EXPECT_LT(max_std_rel, 1e-4);

  // The same session with its registrations: every state is more certain.
  SyntheticSession registered = with_map;
  registered.input.anchor_prior = prior;
  const am::SmootherResult rr = am::smoothSession(registered.input, params);
  double min_ratio = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < r.states.size(); ++k)
    for (int a = 0; a < 3; ++a)
      min_ratio = std::min(min_ratio, r.states[k].position_std[a] / rr.states[k].position_std[a]);
  std::printf("position std without / with registrations: at least %.2f\n", min_ratio);
  EXPECT_GT(min_ratio, 1.0);
}

TEST(Sessions, MultipathBurstDoesNotMoveTheAnchor) {
  const am::SmootherParams robust = shippedParams();
  am::SmootherParams plain = robust;
  plain.gps_robust_loss_scale = 1e6;
  plain.gps_outlier_gate = 1e6;
  SyntheticConfig cfg;
  cfg.duration_s = 300.0;
  cfg.registration_gaps_s = {{100.0, 160.0}};
  const SyntheticSession clean = am::test::simulateSession(cfg, Eigen::Vector3d(1.0, -0.5, 0.3), 9);
  SyntheticSession corrupt = clean;
  int injected = 0;
  for (am::TimedPosition& z : corrupt.input.gps) {
    const double tau = z.t - cfg.t_start_s;
    if (tau >= 120.0 && tau < 128.0) {  // 8 s of reflections off the shore, 25 m off
      z.position += Eigen::Vector3d(25.0, -12.0, 8.0);
      ++injected;
    }
  }
  const am::SmootherResult r_clean = am::smoothSession(clean.input, robust);
  const am::SmootherResult r_robust = am::smoothSession(corrupt.input, robust);
  const am::SmootherResult r_plain_clean = am::smoothSession(clean.input, plain);
  const am::SmootherResult r_plain = am::smoothSession(corrupt.input, plain);
  const double moved_robust = (r_robust.anchor - r_clean.anchor).norm();
  const double moved_plain = (r_plain.anchor - r_plain_clean.anchor).norm();
  std::printf(
      "%d multipath fixes move the anchor by %.4f m with the Huber loss, %.4f m without; "
      "%d fixes gated out\n",
      injected, moved_robust, moved_plain, r_robust.input.gps_rejected_outlier);
  // The burst, plus at most a few clean fixes at the same states that the first pass pulled away.
  EXPECT_GE(r_robust.input.gps_rejected_outlier, injected);
  EXPECT_LE(r_robust.input.gps_rejected_outlier, injected + injected / 4);
  EXPECT_LT(moved_robust, 0.005);
  EXPECT_LT(moved_robust, 0.2 * moved_plain);

  // A single reflected fix, 30 m off: gated out, the anchor unmoved.
  SyntheticSession single = clean;
  single.input.gps[1200].position += Eigen::Vector3d(-30.0, 10.0, 5.0);
  const am::SmootherResult r_single = am::smoothSession(single.input, robust);
  const double moved_single = (r_single.anchor - r_clean.anchor).norm();
  std::printf("one multipath fix moves the anchor by %.2e m (%d gated)\n", moved_single,
              r_single.input.gps_rejected_outlier);
  EXPECT_EQ(r_single.input.gps_rejected_outlier, 1);
  EXPECT_LT(moved_single, 1e-3);  // what losing one fix of 1500 changes, no more
}

// Honest under bad geometry: with a well-known anchor, a long stretch without registration (open
// water) rests on GPS + the propagated offset + drifting odometry; the stated std grows there and
// still covers the true error.
TEST(Sessions, PositionStdGrowsWithoutRegistration) {
  am::SmootherParams params = shippedParams();
  params.odometry_horizontal_std_per_step_m = 0.05;
  params.odometry_vertical_std_per_step_m = 0.05;
  SyntheticConfig cfg;
  cfg.duration_s = 600.0;
  cfg.estimator_drift_std_m_per_sqrt_s = 0.05;
  cfg.registration_gaps_s = {{150.0, 450.0}};
  const Eigen::Vector3d anchor_true(0.6, -0.4, 0.2);
  int covered = 0, in_gap = 0;
  double std_registered = 0.0, std_gap = 0.0;
  int n_registered = 0;
  for (unsigned seed : {31u, 32u, 33u}) {
    SyntheticSession s = am::test::simulateSession(cfg, anchor_true, seed);
    s.input.anchor_prior.available = true;
    s.input.anchor_prior.mean = anchor_true + Eigen::Vector3d(0.03, -0.02, 0.04);
    s.input.anchor_prior.covariance = Eigen::Matrix3d::Identity() * 0.05 * 0.05;
    const am::SmootherResult r = am::smoothSession(s.input, params);
    for (const am::GridState& g : r.states) {
      const double tau = g.t - cfg.t_start_s;
      const Eigen::Vector3d e = g.position - interpolate(s.truth, g.t);
      if (tau > 250.0 && tau < 350.0) {
        std_gap += g.position_std.x();
        ++in_gap;
        covered += std::abs(e.x()) < 2.0 * g.position_std.x();
      } else if (tau > 30.0 && tau < 120.0) {
        std_registered += g.position_std.x();
        ++n_registered;
      }
    }
  }
  std_gap /= in_gap;
  std_registered /= n_registered;
  const double coverage = static_cast<double>(covered) / in_gap;
  std::printf(
      "east position std: registered %.3f m, mid-gap (300 s open water) %.3f m; mid-gap "
      "2-sigma coverage of the true error %.2f\n",
      std_registered, std_gap, coverage);
  EXPECT_GT(std_gap, 3.0 * std_registered);
  EXPECT_GT(coverage, 0.85);
}

// The session that started the map: the anchor is the GPS offset of the first sweep (plus the
// estimator's deviation from the GPS there). Registrations fix a - g along the whole session but
// nothing absolute: the level of a rests on the zero-mean offset statistics alone, whose
// information over a session of length T is (1 + T / (2 tau)) / sigma^2 (Ornstein-Uhlenbeck).
// The smoother must state exactly that, not the tighter std of an independent prior on a.
TEST(Sessions, MapStartingSessionStatesTheOffsetStatisticsHonestly) {
  const am::SmootherParams params = shippedParams();
  SyntheticConfig cfg;
  cfg.registration_gaps_s = {{120.0, 200.0}};
  const double map_start_tau = 1.3;  // the first registration stamp of the simulator
  const double info_factor = 1.0 + cfg.duration_s / (2.0 * params.offset_time_constant_s);
  const Eigen::Vector3d expected_std =
      Eigen::Vector3d(params.offset_horizontal_std_m, params.offset_horizontal_std_m,
                      params.offset_vertical_std_m) /
      std::sqrt(info_factor);
  std::mt19937_64 rng(77);
  std::normal_distribution<double> deviation(0.0, 0.3);
  for (unsigned seed : {51u, 52u, 53u}) {
    // The offset path depends on the seed only, not on the anchor: simulate it first.
    const SyntheticSession probe = am::test::simulateSession(cfg, Eigen::Vector3d::Zero(), seed);
    const Eigen::Vector3d g_start = interpolate(probe.true_offset, cfg.t_start_s + map_start_tau);
    const Eigen::Vector3d anchor_true =
        g_start + Eigen::Vector3d(deviation(rng), deviation(rng), deviation(rng));
    SyntheticSession s = am::test::simulateSession(cfg, anchor_true, seed);
    s.input.map_start_time_s = cfg.t_start_s + map_start_tau;
    const am::SmootherResult r = am::smoothSession(s.input, params);
    const Eigen::Vector3d error = r.anchor - anchor_true;
    const Eigen::Vector3d stated_std = r.anchor_covariance.diagonal().cwiseSqrt();
    std::printf(
        "map-starting session %u: anchor error %.3f %.3f %.3f m, std %.3f %.3f %.3f m "
        "(analytic %.3f %.3f %.3f m)\n",
        seed, error.x(), error.y(), error.z(), stated_std.x(), stated_std.y(), stated_std.z(),
        expected_std.x(), expected_std.y(), expected_std.z());
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(stated_std[a] / expected_std[a], 1.0, 0.03) << "axis " << a;
      EXPECT_LT(std::abs(error[a]), 3.0 * stated_std[a]) << "axis " << a;
    }
    // Treating a as independent of this session's offsets would claim more than the data hold.
    SyntheticSession independent = s;
    independent.input.map_start_time_s = std::numeric_limits<double>::quiet_NaN();
    const am::SmootherResult ri = am::smoothSession(independent.input, params);
    EXPECT_LT(std::sqrt(ri.anchor_covariance(0, 0)), 0.9 * stated_std.x());
    SyntheticSession contradictory = s;
    contradictory.input.anchor_prior.available = true;
    EXPECT_THROW(am::smoothSession(contradictory.input, params), am::InputError);
  }
}
