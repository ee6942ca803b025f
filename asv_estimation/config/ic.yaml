# IMU-centric error-state EKF (paper Section 2.1). Every key is required (asv_common::StrictConfig).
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
  gyro_noise_density: 0.002         # [rad/s/sqrt(Hz)] gyro white noise (default 0.002)
  accel_noise_density: 0.02         # [m/s^2/sqrt(Hz)] accelerometer white noise (default 0.02)
  gyro_bias_random_walk: 2.0e-5     # [rad/s^2/sqrt(Hz)] (default 2e-5)
  accel_bias_random_walk: 2.0e-4    # [m/s^3/sqrt(Hz)] (default 2e-4)
gps:
  lever_arm_flu_m: [0.0, 0.0, 0.5]  # [m] antenna from the CoG in base_link (FLU); TF overrides it in ROS (default [0, 0, 0.5])
  gate_chi2: 16.27                  # [-] Mahalanobis gate, chi^2(3) at 99.9 % (default 16.27)
  min_variance_m2: 0.01             # [m^2] floor on the receiver-reported variance (default 0.01)
compass:
  gate_chi2: 10.83                  # [-] gate, chi^2(1) at 99.9 % (default 10.83)
  default_std_rad: 0.05             # [rad] heading noise when the message gives none (default 0.05)
gravity_mps2: 9.81                  # [m/s^2] local gravity (default 9.81)
initial:
  position_std_m: 2.0               # [m] (default 2.0)
  velocity_std_mps: 0.5             # [m/s] (default 0.5)
  roll_pitch_std_rad: 0.05          # [rad] (default 0.05)
  yaw_std_rad: 0.1                  # [rad] (default 0.1)
  gyro_bias_std_radps: 0.01         # [rad/s] (default 0.01)
  accel_bias_std_mps2: 0.1          # [m/s^2] (default 0.1)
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
  publish_tf: false                   # publish TF tf_parent_frame -> base_link; only one filter should (default: mbcf true, others false)
  tf_parent_frame: map              # parent frame of the published TF (default map)
  status_period_s: 1.0              # [s] period of EstimatorStatus and diagnostics (default 1.0)
