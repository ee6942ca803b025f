// Simulated sessions with known truth for the tests and the benchmark: a boat patrolling along the
// shore, raw GPS = truth + exact Gauss-Markov offset (5 Hz) + white noise, an estimator whose
// trajectory has an arbitrary absolute offset and a slow random-walk drift (accurate relative
// motion only), and registrations to a map whose anchor error is `anchor_true`, missing in
// stretches (open water). Deterministic for a given seed.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "asv_map_anchoring/anchor_smoother.h"

namespace asv_map_anchoring {
namespace test {

struct SyntheticConfig {
  double t_start_s = 1.0e4;   // [s]
  double duration_s = 600.0;  // [s]
  double estimator_rate_hz = 10.0;
  double gps_rate_hz = 5.0;
  double gps_white_horizontal_std_m = 0.5, gps_white_vertical_std_m = 1.0;
  double offset_horizontal_std_m = 1.5, offset_vertical_std_m = 2.3;
  double offset_time_constant_s = 300.0;
  double estimator_drift_std_m_per_sqrt_s = 0.01;  // random walk of the estimator's error
  double registration_period_s = 3.0;
  double registration_std_m = 0.1;
  std::vector<std::pair<double, double>> registration_gaps_s;  // relative to t_start
};

struct SyntheticSession {
  SessionInput input;                      // anchor_prior left unset
  std::vector<TimedPosition> truth;        // base_link, world, at the estimator's stamps
  std::vector<TimedPosition> true_offset;  // GPS offset at the fix stamps
};

inline Eigen::Vector3d truePosition(double tau_s) {
  // Patrol along a shore line with turns: about 1 m/s, smooth, small heave.
  const double w1 = 2.0 * M_PI / 300.0, w2 = 2.0 * M_PI / 170.0;
  return Eigen::Vector3d(45.0 * std::sin(w1 * tau_s), 20.0 * std::sin(w2 * tau_s) + 0.02 * tau_s,
                         0.05 * std::sin(0.5 * tau_s));
}

/// Exact Gauss-Markov sample path, one value per stamp, started from the stationary law.
inline std::vector<Eigen::Vector3d> gaussMarkovPath(const std::vector<double>& stamps,
                                                    const Eigen::Vector3d& stationary_std,
                                                    double tau_s, std::mt19937_64* rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<Eigen::Vector3d> path(stamps.size());
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      if (i == 0) {
        path[i][a] = stationary_std[a] * n01(*rng);
      } else {
        const double phi = std::exp(-(stamps[i] - stamps[i - 1]) / tau_s);
        path[i][a] =
            phi * path[i - 1][a] + stationary_std[a] * std::sqrt(1.0 - phi * phi) * n01(*rng);
      }
    }
  }
  return path;
}

/// Anchor error of a map built from one GPS session: that session's average offset.
inline Eigen::Vector3d mappingSessionAnchor(const SyntheticConfig& c, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> stamps;
  for (double t = 0.0; t <= c.duration_s; t += 1.0) stamps.push_back(t);
  const auto path =
      gaussMarkovPath(stamps,
                      Eigen::Vector3d(c.offset_horizontal_std_m, c.offset_horizontal_std_m,
                                      c.offset_vertical_std_m),
                      c.offset_time_constant_s, &rng);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& g : path) mean += g;
  return mean / static_cast<double>(path.size());
}

inline SyntheticSession simulateSession(const SyntheticConfig& c,
                                        const Eigen::Vector3d& anchor_true, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  SyntheticSession s;
  // Estimator: truth + constant offset + random-walk drift.
  const Eigen::Vector3d estimator_offset(7.0, -4.0, 1.0);
  Eigen::Vector3d drift = Eigen::Vector3d::Zero();
  const double de = 1.0 / c.estimator_rate_hz;
  const int estimator_samples = static_cast<int>(std::lround(c.duration_s * c.estimator_rate_hz));
  for (int i = 0; i <= estimator_samples; ++i) {
    const double tau = i * de;
    for (int a = 0; a < 3; ++a)
      drift[a] += c.estimator_drift_std_m_per_sqrt_s * std::sqrt(de) * n01(rng);
    const Eigen::Vector3d p = truePosition(tau);
    s.truth.push_back({c.t_start_s + tau, p});
    s.input.estimator.push_back({c.t_start_s + tau, p + estimator_offset + drift});
  }
  // GPS, 5 Hz, the first fix 0.05 s after the estimator starts (stamps never coincide).
  std::vector<double> stamps;
  for (int i = 0; 0.05 + i / c.gps_rate_hz <= c.duration_s; ++i)
    stamps.push_back(0.05 + i / c.gps_rate_hz);
  const auto offset =
      gaussMarkovPath(stamps,
                      Eigen::Vector3d(c.offset_horizontal_std_m, c.offset_horizontal_std_m,
                                      c.offset_vertical_std_m),
                      c.offset_time_constant_s, &rng);
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    const Eigen::Vector3d white(c.gps_white_horizontal_std_m * n01(rng),
                                c.gps_white_horizontal_std_m * n01(rng),
                                c.gps_white_vertical_std_m * n01(rng));
    s.input.gps.push_back({c.t_start_s + stamps[i], truePosition(stamps[i]) + offset[i] + white});
    s.true_offset.push_back({c.t_start_s + stamps[i], offset[i]});
  }
  // Registrations (stamps of sweeps), missing inside the gaps.
  for (int i = 0; 1.3 + i * c.registration_period_s <= c.duration_s; ++i) {
    const double tau = 1.3 + i * c.registration_period_s;
    bool in_gap = false;
    for (const auto& gap : c.registration_gaps_s) in_gap |= tau >= gap.first && tau < gap.second;
    if (in_gap) continue;
    Registration r;
    r.t = c.t_start_s + tau;
    r.position_map = truePosition(tau) + anchor_true +
                     c.registration_std_m * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    r.covariance = Eigen::Matrix3d::Identity() * c.registration_std_m * c.registration_std_m;
    s.input.registrations.push_back(r);
  }
  return s;
}

}  // namespace test
}  // namespace asv_map_anchoring
