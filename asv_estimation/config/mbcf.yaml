# Complementary attitude filter + reduced model-based EKF (paper Section 2.3).
# Every key is required (asv_common::StrictConfig).
# Reorder buffer and sanity limits
frontend:
  reorder_buffer_s: 0.05        # [s] measurements are held this long and released in stamp order (default 0.05)
  max_time_jump_s: 2.0          # [s] a forward stamp gap larger than this resets the filter (default 2.0)
  # Divergence: the filter is reset and the reset counted (status, /diagnostics ERROR, process_bag's
  # summary; process_bag --strict then fails) when its state passes one of these bounds
  max_speed_mps: 30.0           # [m/s] estimated speed above this: no surface vessel's (default 30)
  max_position_std_m: 10000.0   # [m] position standard deviation above this: a blow-up, not the honest growth of an outage (IC: 250 m after 60 s without GPS, test_sensor_faults); beyond the datum bound, it could be anywhere (default 10000)
  max_consecutive_gated: 50     # [-] compass readings or map fixes gated in a row: the state, not the sensor, is off (default 50)
imu:
  max_specific_force_mps2: 196.1  # [m/s^2] |accel| above this (20 g) is rejected as absurd (default 196.1)
  max_angular_rate_radps: 20.0    # [rad/s] |gyro| above this is rejected as absurd (default 20.0)
  gravity_check_s: 1.0            # [s] the mean specific force of the first this much IMU data must be about g and point up in base_link, else every IMU sample is refused (a wrong mounting in TF); 0 = off (default 1.0)
  max_gravity_tilt_rad: 0.5       # [rad] how far from base_link's up it may point: no boat sits or rolls 29 deg on average (default 0.5)
gps:
  lever_arm_flu_m: [0.0, 0.0, 0.5]  # [m] antenna from the CoG in base_link (FLU); TF overrides it in ROS (default [0, 0, 0.5])
  gate_chi2: 16.27                  # [-] Mahalanobis gate, chi^2(3) at 99.9 % (default 16.27)
  min_variance_m2: 0.01             # [m^2] floor on the receiver-reported variance (default 0.01)
compass:
  gate_chi2: 10.83                  # [-] gate, chi^2(1) at 99.9 % (default 10.83)
  default_std_rad: 0.05             # [rad] heading noise when the message gives none (default 0.05)
# Fossen model (paper Eq. 1-4, Table 1)
model:
  mass_kg: 155.0                         # [kg] m (default 155)
  inertia_kgm2: [5.0, 2.0, 190.0]        # [kg m^2] I_phi, I_theta, I_psi (default [5, 2, 190])
  damping: [80.0, 1000.0, 900.0, 0.5, 0.5, 200.0]  # D_x, D_y, D_z [kg/s], D_phi, D_theta, D_psi [kg m^2/s] (Table 1)
  restoring_z: 600.0                     # [kg/s^2] G_z on (down - equilibrium_down_m) (default 600)
  restoring_roll: 70.0                   # [kg m^2/s^2] G_phi (default 70)
  restoring_pitch: 70.0                  # [kg m^2/s^2] G_theta (default 70)
  equilibrium_down_m: 0.0                # [m] down coordinate of the resting CoG in the world frame (default 0)
  integration_dt_s: 0.01                 # [s] fixed Euler step of x_{k+1} = x_k + dt xdot (default 0.01)
  force_noise_density: 20.0              # [N/sqrt(Hz)] unmodelled force tau_e (default 20)
  torque_noise_density: 3.0              # [N m/sqrt(Hz)] unmodelled torque tau_e, waves of a few N m (default 3)
  max_thrust_n: 500.0                    # [N] |command| above this is rejected as absurd (default 500)
  command_timeout_s: 1.0                 # [s] thrust falls to zero without a fresh command (default 1.0)
  thrusters:
    names: [port, starboard]                                 # names used in asv_msgs/ThrusterCommand
    positions_flu_m: [-1.1, 0.5, 0.0, -1.1, -0.5, 0.0]       # [m] x y z per thruster in base_link (FLU)
    directions_flu: [1.0, 0.0, 0.0, 1.0, 0.0, 0.0]           # unit push direction per thruster (FLU)
gravity_mps2: 9.81                  # [m/s^2] local gravity (default 9.81)
cf:
  k_p: 1.0                          # [1/s] proportional gain k_P (default 1.0)
  k_i: 0.05                         # [1/s^2] integral gain k_I of the gyro bias (default 0.05)
  k_accel: 1.0                      # [-] weight k_i of the gravity direction (default 1.0)
  k_compass: 1.0                    # [-] weight k_i of the north direction (default 1.0)
  compensate_model_acceleration: true  # remove the model-predicted thrust/damping acceleration from the accelerometer (default true)
  max_accel_deviation_mps2: 3.0     # [m/s^2] gravity term skipped when | |g_meas| - g | exceeds this (default 3.0)
  max_correction_interval_s: 0.5    # [s] cap on the hold time of one correction (default 0.5)
  accel_bias_time_constant_s: 30.0  # [s] horizontal accelerometer bias learnt from the hull floating level on average (restoring G_phi, G_theta); 0 = off, the paper's filter (default 30)
  max_accel_bias_mps2: 0.5          # [m/s^2] clamp of the learnt bias per axis (default 0.5)
  reported_attitude_std_rad: 0.02   # [rad] attitude accuracy written into the odometry (default 0.02)
  reported_angular_rate_std_radps: 0.02  # [rad/s] rate accuracy written into the odometry (default 0.02)
initial:
  position_std_m: 2.0               # [m] (default 2.0)
  velocity_std_mps: 0.5             # [m/s] (default 0.5)
environment_force:                  # slowly varying wind/current/wave-drift force, world frame (Fossen's bias b)
  enabled: true                     # false = the paper's filter exactly (default true)
  random_walk_n_per_sqrt_s: 0.5     # [N/sqrt(s)] random walk of each north/east component (default 0.5)
  initial_std_n: 20.0               # [N] prior std of each component (default 20)
damping_error:                      # error dD of Table 1's surge/sway damping D_x, D_y (quadratic hull drag, leeway), random walks
  enabled: true                     # false = the filter without these states exactly (default true)
  initial_std_kgps: [40.0, 500.0]   # [kg/s] prior std of dD_x, dD_y, half of Table 1's D_x, D_y (default [40, 500])
  random_walk_kgps_per_sqrt_s: [0.2, 2.0]  # [kg/s/sqrt(s)] how fast the linear-equivalent damping may change with speed or load (default [0.2, 2])
  min_damping_fraction: 0.1         # [-] D + dD is kept at least this fraction of D (default 0.1)
gps_offset:                         # slowly varying GPS error (geometry, ionosphere, multipath), Gauss-Markov state per NED axis
  enabled: true                     # false = the filter without this state exactly (default true)
  horizontal_std_m: 1.5             # [m] stationary std of the north/east offset (default 1.5)
  vertical_std_m: 3.0               # [m] stationary std of the down offset (default 3.0)
  time_constant_s: 300.0            # [s] correlation time (default 300)
map_fix:                            # registrations to the shore map as position fixes (map_fix topic, beyond the paper)
  enabled: true                     # false = fixes refused, the filter without the map exactly (default true)
  max_delay_s: 5.0                  # [s] older fixes (a sweep is registered after it ends) are refused (default 5.0)
  gate_chi2: 16.27                  # [-] chi^2(3) gate at 99.9 % (default 16.27)
  min_variance_m2: 0.25             # [m^2] floor on the registration's variance: its ICP covariance says mm, its error against the truth is ~0.4 m (default 0.25)
  delay_motion_std_mps: 0.05        # [m/s] error of the predicted motion bridging a late fix, per s of delay (default 0.05)
  map_offset_random_walk_m_per_sqrt_s: 0.05  # [m/sqrt(s)] how fast the map's offset may vary along the track: its regions were built at different GPS offsets (default 0.05)
# World frame of the GPS conversion and ROS outputs (read by the ROS wrapper)
world_frame:
  type: local_enu                   # local_enu | lv95 (Swiss EPSG:2056, as in the paper) | utm (default local_enu)
  datum_latitude_deg: 47.32023      # [deg] WGS84 datum of local_enu, height reference of all (default 47.32023)
  datum_longitude_deg: 8.553017     # [deg] WGS84 (default 8.553017)
  datum_height_m: 406.0             # [m] ellipsoidal height of the lake surface (default 406.0)
  max_datum_distance_m: 5000.0      # [m] fixes farther from the datum are refused (counted invalid, named in diagnostics and the summary): the ENU plane leaves the water by d^2/2R (2 m at 5 km) and tilts the vertical by d/R; put the datum where the boat works (default 5000)
  magnetic_declination_rad: 0.035   # [rad] east-positive, added to magnetic compass headings (~2.0 deg at Zurich, WMM 2015) (default 0.035)
output:
  world_frame_id: map               # frame_id of the odometry (default map)
  base_frame_id: base_link          # child_frame_id of the odometry and TF (default base_link)
  publish_tf: true                   # publish TF tf_parent_frame -> base_link; only one filter should (default: mbcf true, others false)
  tf_parent_frame: map              # parent frame of the published TF (default map)
  status_period_s: 1.0              # [s] period of EstimatorStatus and diagnostics (default 1.0)
