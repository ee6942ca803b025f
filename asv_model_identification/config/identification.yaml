# Model identification (asv_model_identification identify_model). Every key is required
# (asv_common::StrictConfig); the comment gives the unit and the default (the value of this file).
identification:
  window_s: 2.0                 # [s] length of one prediction window; about one roll period (default 2.0)
  window_stride_s: 2.0          # [s] start-to-start spacing of the windows; < window_s overlaps them (default 2.0)
  check_period_s: 0.1           # [s] spacing of the compared samples inside a window (default 0.1)
  integration_dt_s: 0.01        # [s] longest RK4 step of the window prediction (default 0.01)
  max_sample_gap_s: 0.1         # [s] a window may not span a larger gap of the motion data (default 0.1)
  max_prior_factor: 100.0       # [-] each parameter stays within prior/f .. prior*f (default 100)
  max_relative_std: 0.2         # [-] sigma/value above this marks a parameter undetermined; it keeps the prior (default 0.2)
  min_thrust_n: 1.0             # [N] the thrusters count as used above this command (default 1.0)
  min_windows: 10               # [-] fewer usable windows is too little data (default 10)
  max_iterations: 50            # [-] Levenberg-Marquardt iterations per solve, two solves (default 50)
  fit_equilibrium_down: true    # [-] also fit the resting down coordinate of the CoG (default true)
