# asv_map_anchoring: batch smoother of one session (trajectory, GPS offset per time, map anchor).
# Every key is required (asv_common::StrictConfig); the values below are the defaults.
smoother:
  grid_step_s: 1.0                       # [s] time between smoother states; at most tau/10 (default: 1.0)
  gps_offset:                            # GPS offset g: first-order Gauss-Markov per axis
    time_constant_s: 300.0               # [s] correlation time tau (default: 300.0)
    horizontal_std_m: 1.5                # [m] stationary std per horizontal axis (E, N) (default: 1.5)
    vertical_std_m: 2.3                  # [m] stationary std, up (default: 2.3)
  gps_fix:                               # fix z = p + g + white noise, at base_link
    white_horizontal_std_m: 0.5          # [m] white noise per horizontal axis (default: 0.5)
    white_vertical_std_m: 1.0            # [m] white noise, up (default: 1.0)
    robust_loss_scale: 3.0               # [sigma] Huber threshold on the whitened 3D fix residual (default: 3.0)
    outlier_gate: 8.0                    # [sigma] fixes beyond it after a first solve are dropped: multipath (default: 8.0)
  odometry:                              # relative motion of the estimator's trajectory between grid states
    horizontal_std_per_step_m: 0.02      # [m] per grid step and horizontal axis (default: 0.02)
    vertical_std_per_step_m: 0.02        # [m] per grid step, up (default: 0.02)
    max_gap_s: 1.0                       # [s] longest gap between estimator samples bridged by interpolation (default: 1.0)
  registration:                          # accepted registrations to the map: r = p + a + noise
    min_std_m: 0.05                      # [m] floor on the std of each axis (default: 0.05)
  map_start:                             # only for the session that started the map (anchor_session --map-started-at)
    std_m: 0.5                           # [m] std of anchor - GPS offset at the first sweep (estimator vs raw GPS there) (default: 0.5)
  solver:
    max_iterations: 50                   # [-] Levenberg-Marquardt iterations (default: 50)
