// Batch smoother of one session (issue 10): estimates, on a regular time grid t_k,
//   p_k  position of base_link in the true world (ENU of the datum) [m],
//   g_k  GPS offset (fix minus true position) [m], first-order Gauss-Markov per axis,
//   a    the map's anchor error: map coordinates = true world + a [m], shared by the session,
// from
//   GPS fixes        z = p(t) + g(t) + white noise         (Huber loss, then fixes beyond an
//                                                           outlier gate dropped: multipath),
//   relative motion  p_{k+1} - p_k = o(t_{k+1}) - o(t_k) + noise (o: the estimator's trajectory),
//   registrations    r = p(t) + a + noise                  (accepted ones, with covariance),
//   the GM process   g_{k+1} = phi g_k + w, and the stationary prior on g_0,
//   the anchor prior from earlier sessions (mean + covariance); for a map's first session the
//   prior is the GPS-offset statistics (the map was built from GPS: a ~ N(0, diag(sigma_g^2))),
//   or, for the session that started the map, the tie a = g(t_start) + noise (map_start_time_s).
// A measurement at time t is attached to the nearest grid state k; the estimator's motion between
// t_k and t is added to it (o(t) - o(t_k)), and the offset is taken as constant over half a cell.
// Where no registration exists the trajectory rests on GPS and the propagated offset only, and the
// per-time covariance says so.
#pragma once

#include <Eigen/Core>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "asv_map_anchoring/params.h"

namespace asv_map_anchoring {

struct TimedPosition {
  double t = 0.0;                                      // [s]
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // [m] ENU
};

struct Registration {
  double t = 0.0;                                            // [s]
  Eigen::Vector3d position_map = Eigen::Vector3d::Zero();    // [m] base_link in map coordinates
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  // [m^2]
};

struct AnchorPrior {
  bool available = false;  // false for a map's first session: the GPS-offset statistics are used
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();            // [m]
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  // [m^2]
};

struct SessionInput {
  std::vector<TimedPosition> estimator;     // the estimator's trajectory (relative motion only)
  std::vector<TimedPosition> gps;           // raw GPS fixes at base_link, world ENU
  std::vector<Registration> registrations;  // accepted registrations to the map
  AnchorPrior anchor_prior;
  // The session that started the map: the stamp [s] of its first sweep, NaN otherwise. The map
  // then inherits the offset of that moment, a = g(t_start) + (estimator - GPS there), which
  // replaces the GPS-statistics prior of a first session (an anchor prior must then be absent).
  double map_start_time_s = std::numeric_limits<double>::quiet_NaN();
};

struct GridState {
  double t = 0.0;                                          // [s]
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // [m] corrected, true-world ENU
  Eigen::Vector3d position_std = Eigen::Vector3d::Zero();  // [m] per axis, marginal
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();        // [m] GPS offset g_k
  Eigen::Vector3d offset_std = Eigen::Vector3d::Zero();    // [m] per axis, marginal
  int gps_fixes = 0;                                       // fixes attached to this state
  int registrations = 0;                                   // registrations attached to this state
};

struct ResidualStats {
  int count = 0;
  double rms_whitened = 0.0;  // [-] RMS over residual components in sigma (about 1 if consistent)
  double max_whitened = 0.0;  // [-] largest residual block norm [sigma]
  double rms_m = 0.0;         // [m] RMS of the unwhitened residual norm
};

struct InputCounters {
  int gps_used = 0, gps_rejected_non_finite = 0, gps_rejected_outside_session = 0,
      gps_rejected_order = 0;
  int gps_rejected_outlier = 0;  // beyond the outlier gate at the first pass's solution
  int registrations_used = 0, registrations_rejected_non_finite = 0,
      registrations_rejected_covariance = 0, registrations_rejected_outside_session = 0,
      registrations_rejected_order = 0;
};

struct SmootherResult {
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();             // [m] a
  Eigen::Matrix3d anchor_covariance = Eigen::Matrix3d::Zero();  // [m^2]
  bool anchor_observed = false;  // false without registrations: a is its prior, untouched
  std::vector<GridState> states;
  ResidualStats gps, registration, odometry, gauss_markov;
  int gps_downweighted = 0;  // fixes beyond the robust-loss threshold (multipath candidates)
  InputCounters input;
  int solver_iterations = 0;
  bool converged = false;
  std::string solver_report;  // Ceres brief report
};

class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Runs the smoother. Throws InputError (clear message) for an unusable session: fewer than two
/// estimator samples, non-finite or non-increasing estimator stamps, a gap in the estimator
/// trajectory longer than odometry_max_gap_s, no usable GPS fix, a non-positive-definite prior;
/// std::runtime_error if Ceres cannot compute the covariance. Individual bad fixes and
/// registrations are rejected and counted in result.input.
SmootherResult smoothSession(const SessionInput& input, const SmootherParams& params);

}  // namespace asv_map_anchoring
