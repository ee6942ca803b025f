// Parameters of the anchoring smoother. Every value comes from config/anchor_smoother.yaml through
// asv_common::StrictConfig (no defaults in code: a missing key stops start-up).
#pragma once

#include <string>

namespace asv_common {
class StrictConfig;
}

namespace asv_map_anchoring {

struct SmootherParams {
  double grid_step_s = 0.0;  // [s] time between smoother states

  // GPS offset g: first-order Gauss-Markov process per axis.
  double offset_time_constant_s = 0.0;   // [s] correlation time tau
  double offset_horizontal_std_m = 0.0;  // [m] stationary std per horizontal axis (E, N)
  double offset_vertical_std_m = 0.0;    // [m] stationary std, up

  // GPS fix = position + offset + white noise.
  double gps_white_horizontal_std_m = 0.0;  // [m] per horizontal axis
  double gps_white_vertical_std_m = 0.0;    // [m]
  double gps_robust_loss_scale = 0.0;       // [sigma] Huber threshold on the whitened residual norm
  double gps_outlier_gate = 0.0;  // [sigma] fixes beyond it after the first solve are dropped

  // Relative motion of the estimator between grid states.
  double odometry_horizontal_std_per_step_m = 0.0;  // [m] per grid step, per horizontal axis
  double odometry_vertical_std_per_step_m = 0.0;    // [m] per grid step
  double odometry_max_gap_s = 0.0;  // [s] longest gap between estimator samples bridged

  // Registrations to the map (position of base_link in map coordinates).
  double registration_min_std_m = 0.0;  // [m] floor on each axis (ICP covariances are optimistic)

  // Session that started the map: std of a - g(t_start), i.e. of the estimator's deviation from
  // the raw GPS at the map's first sweep.
  double map_start_std_m = 0.0;  // [m] per axis

  int solver_max_iterations = 0;  // [-] Levenberg-Marquardt iterations
};

/// Reads the "smoother" keys; errors are collected in `config` (call finish() afterwards).
SmootherParams readSmootherParams(asv_common::StrictConfig* config);

/// Checks a programmatically built parameter set; throws std::invalid_argument naming the first
/// absurd value (non-finite, non-positive, or a grid step not small against tau).
void validate(const SmootherParams& params);

}  // namespace asv_map_anchoring
