# Rough water: windy_waves' round trip with twice its waves (Hs 0.45 m), 9 m/s wind, a compass
# reading 2 deg off, and a boat that is not the one the estimators assume: 15 % heavier (mass,
# inertia and added mass x1.15) and 30 % more damped (linear and quadratic damping x1.3) than
# windy_waves' 155 kg boat, whose mass asv_estimation/config (paper Table 1) holds, as a loaded
# boat with a fouled hull would be. The estimators keep their configs, so this measures what the
# model error and an unknown compass bias cost them.
# Every key is required (asv_common::StrictConfig);
# comments give the unit and the default (the value of this file). Frames: map = ENU at the
# datum, base_link = FLU at the centre of gravity (CoG); angles in rad, ENU angles from east,
# counter-clockwise. Simulated by asv_simulation; see its README for the physics.
scenario:
  session: october                       # survey session label [-] (default: october)
  start_epoch_utc: "2013-10-10T10:00:00Z"  # bag stamps start here [ISO 8601 UTC] (default: 2013-10-10T10:00:00Z)
  seed: 1                                # random seed, same seed = same bag bytes [-] (default: 1)
  duration: 600.0                        # simulated time [s] (default: 600.0)
  integration_step: 0.005                # fixed RK4 step [s] (default: 0.005)

datum:                                   # origin of map (ENU) on WGS84
  latitude: 47.32023                     # [deg] (default: 47.32023)
  longitude: 8.553017                    # [deg] (default: 8.553017)
  height: 406.0                          # ellipsoidal height of the lake surface [m] (default: 406.0)

vessel:
  model: nonlinear                       # nonlinear | linear_fossen (TEST-ONLY: the boat is the paper's linear model, Eq. 1-4) [-] (default: nonlinear)
  linear_fossen:                         # used only with model: linear_fossen; mass is vessel.mass; equilibrium CoG at map z = 0
    inertia: [5.0, 2.0, 190.0]           # I_phi, I_theta, I_psi [kg m^2] (default: [5, 2, 190], paper Table 1)
    damping: [80.0, 1000.0, 900.0, 0.5, 0.5, 200.0]  # D_x, D_y, D_z [kg/s], D_phi, D_theta, D_psi [kg m^2/s] (default: Table 1)
    restoring: [600.0, 70.0, 70.0]       # G_z [kg/s^2], G_phi, G_theta [kg m^2/s^2] (default: [600, 70, 70], Table 1)
  mass: 178.25                           # 155 kg x 1.15 [kg] (default: 155.0, paper)
  hull_length: 2.5                       # box hull length [m] (default: 2.5, paper)
  hull_beam: 1.8                         # box hull beam [m] (default: 1.8, paper)
  hull_height: 0.9                       # box hull height [m] (default: 0.9, paper)
  cog_from_keel_center: [0.0, 0.0, 0.30] # CoG from the centre of the hull bottom, FLU [m] (default: [0, 0, 0.30])
  inertia: [51.75, 92.0, 126.5]          # windy_waves x 1.15; principal inertia about the CoG, roll/pitch/yaw [kg m^2] (default: [45, 80, 110])
  added_mass: [9.2, 46.0, 345.0, 11.5, 34.5, 23.0]        # windy_waves x 1.15; surge, sway, heave [kg]; roll, pitch, yaw [kg m^2] (default: [8, 40, 300, 10, 30, 20])
  linear_damping: [26.0, 260.0, 1170.0, 208.0, 390.0, 130.0]  # windy_waves x 1.3 [kg/s] x3, [kg m^2/s] x3 (default: [20, 200, 900, 160, 300, 100])
  quadratic_damping: [52.0, 520.0, 650.0, 26.0, 65.0, 130.0] # windy_waves x 1.3 [kg/m] x3, [kg m^2] x3 (default: [40, 400, 500, 20, 50, 100])
  hydrostatic_columns_along: 8           # buoyancy columns along the bottom [-] (default: 8)
  hydrostatic_columns_across: 6          # buoyancy columns across the bottom [-] (default: 6)
  wave_slope_force: false                # pressure gradient of a sloped surface on the hull's sides; off keeps this stiff boat's bags as they were (README) [-] (default: false)
  water_density: 1000.0                  # fresh water [kg/m^3] (default: 1000.0)
  gravity: 9.81                          # [m/s^2] (default: 9.81)
  air_density: 1.225                     # [kg/m^3] (default: 1.225)
  frontal_area: 0.9                      # above-water area seen from ahead [m^2] (default: 0.9)
  lateral_area: 1.6                      # above-water area seen from the side [m^2] (default: 1.6)
  drag_coefficient_longitudinal: 0.8     # [-] (default: 0.8)
  drag_coefficient_lateral: 1.0          # [-] (default: 1.0)
  wind_center_of_effort: [0.1, 0.0, 0.45]  # where the wind force acts, base_link [m] (default: [0.1, 0, 0.45])
  initial_position: [0.0, 0.0]           # CoG at start, map east/north [m] (default: [0, 0])
  initial_yaw: 0.0                       # ENU yaw at start [rad] (default: 0.0 = facing east)

thrusters:                               # names are the ThrusterCommand names (docs/conventions.md)
  port:
    position: [-1.1, 0.5, -0.4]          # propeller from the CoG, base_link [m] (default: [-1.1, 0.5, -0.4])
    direction: [1.0, 0.0, 0.0]           # unit thrust axis, base_link [-] (default: [1, 0, 0])
    time_constant: 0.3                   # first-order thrust lag [s] (default: 0.3)
    min_thrust: -30.0                    # reverse limit [N] (default: -30.0)
    max_thrust: 60.0                     # forward limit [N] (default: 60.0)
  starboard:
    position: [-1.1, -0.5, -0.4]         # [m] (default: [-1.1, -0.5, -0.4])
    direction: [1.0, 0.0, 0.0]           # [-] (default: [1, 0, 0])
    time_constant: 0.3                   # [s] (default: 0.3)
    min_thrust: -30.0                    # [N] (default: -30.0)
    max_thrust: 60.0                     # [N] (default: 60.0)

waves:                                   # JONSWAP spectrum, cos^2s spread, deep water
  enabled: true                          # [-] (default: true)
  significant_height: 0.45               # Hs [m] (default: 0.22)
  peak_period: 2.5                       # Tp [s] (default: 2.5)
  peak_enhancement: 3.3                  # JONSWAP gamma [-] (default: 3.3)
  direction_to: 0.6                      # mean travel direction, ENU [rad] (default: 0.6)
  spreading_exponent: 3.0                # s of cos^2s [-] (default: 3.0)
  frequency_components: 16               # [-] (default: 16)
  direction_components: 4                # [-] (default: 4)
  min_frequency_factor: 0.6              # lowest frequency / peak frequency [-] (default: 0.6)
  max_frequency_factor: 2.5              # highest frequency / peak frequency [-] (default: 2.5)

wind:
  enabled: true                          # [-] (default: true)
  mean_speed: 9.0                        # [m/s] (default: 6.0)
  direction_to: 0.6                      # where the air goes, ENU [rad] (default: 0.6)
  gust_speed_std: 2.25                   # windy_waves' 25 % gust intensity at 9 m/s [m/s] (default: 1.5)
  gust_time_constant: 8.0                # [s] (default: 8.0)
  direction_std: 0.15                    # [rad] (default: 0.15)
  direction_time_constant: 60.0          # [s] (default: 60.0)

current:
  enabled: true                          # [-] (default: true)
  velocity: [0.03, 0.02]                 # water velocity east/north [m/s] (default: [0.03, 0.02])

autopilot:                               # LOS guidance + PID heading + PI speed, reads the true state
  rate: 10.0                             # control rate [Hz] (default: 10.0)
  lookahead: 8.0                         # LOS lookahead [m] (default: 8.0)
  acceptance_radius: 4.0                 # waypoint reached within [m] (default: 4.0)
  heading_kp: 40.0                       # [N m/rad] (default: 40.0)
  heading_ki: 2.0                        # [N m/(rad s)] (default: 2.0)
  heading_kd: 60.0                       # on yaw rate [N m s/rad] (default: 60.0)
  speed_kp: 80.0                         # [N s/m] (default: 80.0)
  speed_ki: 15.0                         # [N/m] (default: 15.0)
  integrator_limit: 5.0                  # cap of both integrals [rad s], [m] (default: 5.0)

mission:                                 # segments in order; track = waypoints, drift = thrusters off
  outbound:
    type: track                          # [-]
    speed: 1.0                           # through the water [m/s] (default: 1.0)
    waypoints: [20.0, 50.0, 60.0, 58.0, 110.0, 60.0, 165.0, 62.0, 210.0, 55.0]  # along the shore, past pole, boathouse, boat, willow [m]
  drift_stop:
    type: drift                          # [-]
    duration: 45.0                       # [s] (default: 45.0)
  return:
    type: track                          # [-]
    speed: 1.0                           # [m/s] (default: 1.0)
    waypoints: [150.0, 20.0, 60.0, 0.0, 0.0, 0.0]        # back offshore [m]

frames:                                  # mountings in base_link, published on /tf_static
  imu_link:
    translation: [0.30, 0.10, 0.15]      # [m] (default: [0.30, 0.10, 0.15])
    rotation_rpy: [0.0, 0.0, 1.5707963267948966]  # ZYX roll, pitch, yaw [rad] (default: [0, 0, pi/2])
  gps_antenna:
    translation: [-0.60, 0.0, 1.00]      # [m] (default: [-0.60, 0, 1.00])
    rotation_rpy: [0.0, 0.0, 0.0]        # [rad] (default: [0, 0, 0])
  compass_link:
    translation: [0.20, -0.30, 0.40]     # [m] (default: [0.20, -0.30, 0.40])
    rotation_rpy: [0.0, 0.0, 0.0]        # [rad] (default: [0, 0, 0])
  prism:
    translation: [0.0, 0.0, 1.16]        # 1.16 m above the CoG (paper) [m] (default: [0, 0, 1.16])
    rotation_rpy: [0.0, 0.0, 0.0]        # [rad] (default: [0, 0, 0])
  laser_mount:
    translation: [1.30, 0.0, 0.45]       # nodding axis at the bow [m] (default: [1.30, 0, 0.45])
    rotation_rpy: [0.0, 0.0, 0.0]        # [rad] (default: [0, 0, 0])

imu:                                     # /imu/data, imu_link
  rate: 100.0                            # [Hz] (default: 100.0)
  clock_offset: 0.0                      # stamp - true time [s] (default: 0.0)
  stamp_jitter_std: 0.0005               # [s] (default: 0.0005)
  gyro_noise_density: 0.0003             # [rad/s/sqrt(Hz)] (default: 0.0003)
  gyro_bias_random_walk: 0.00002         # [rad/s^2/sqrt(Hz)] (default: 2e-5)
  gyro_turn_on_bias_std: 0.002           # [rad/s] (default: 0.002)
  accel_noise_density: 0.002             # [m/s^2/sqrt(Hz)] (default: 0.002)
  accel_bias_random_walk: 0.0002         # [m/s^3/sqrt(Hz)] (default: 2e-4)
  accel_turn_on_bias_std: 0.05           # [m/s^2] (default: 0.05)

compass:                                 # /compass/heading, compass_link
  rate: 10.0                             # [Hz] (default: 10.0)
  clock_offset: 0.02                     # [s] (default: 0.02)
  stamp_jitter_std: 0.001                # [s] (default: 0.001)
  noise_std: 0.02                        # white heading noise [rad] (default: 0.02)
  bias: 0.0349                           # 2 deg, uncorrected deviation: no filter is told [rad] (default: 0.0)
  true_north: true                       # referenced to true north [-] (default: true)

gps:                                     # /gps/fix, gps_antenna; paper: mean error 1.9 m, non-Gaussian
  rate: 5.0                              # [Hz] (default: 5.0)
  clock_offset: 0.10                     # receiver latency shows as a later stamp [s] (default: 0.10)
  stamp_jitter_std: 0.002                # [s] (default: 0.002)
  white_horizontal_std: 0.5              # per axis [m] (default: 0.5)
  white_vertical_std: 1.0                # [m] (default: 1.0)
  offset_horizontal_std: 1.2             # Gauss-Markov offset per axis [m] (default: 1.2)
  offset_vertical_std: 2.0               # [m] (default: 2.0)
  offset_time_constant: 300.0            # [s] (default: 300.0)
  step_mean_interval: 240.0              # mean time between constellation changes [s], 0 = none (default: 240.0)
  step_horizontal_std: 0.8               # offset after a change, per axis [m] (default: 0.8)
  step_vertical_std: 1.2                 # [m] (default: 1.2)
  multipath_probability: 0.005           # outlier chance per fix [-] (default: 0.005)
  multipath_min: 3.0                     # outlier size [m] (default: 3.0)
  multipath_max: 8.0                     # [m] (default: 8.0)
  dropout_mean_interval: 300.0           # mean time between dropouts [s], 0 = none (default: 300.0)
  dropout_mean_duration: 3.0             # [s] (default: 3.0)
  reported_horizontal_std: 2.0           # std the receiver reports in the covariance [m] (default: 2.0)
  reported_vertical_std: 4.0             # [m] (default: 4.0)

theodolite:                              # /ground_truth/prism, map (Leica TS15 tracking the prism)
  rate: 10.0                             # [Hz] (default: 10.0)
  clock_offset: 0.0                      # [s] (default: 0.0)
  stamp_jitter_std: 0.0                  # [s] (default: 0.0)
  noise_std: 0.002                       # per axis [m] (default: 0.002, paper)

thruster_command:                        # /thrusters/command, base_link
  enabled: true                          # log the autopilot's commands; false = no /thrusters/command in the bag (the thrusters still push the boat) [-] (default: true)
  rate: 10.0                             # [Hz] (default: 10.0)
  clock_offset: 0.0                      # [s] (default: 0.0)
  stamp_jitter_std: 0.0005               # [s] (default: 0.0005)

ground_truth:                            # /ground_truth/odometry, map -> base_link, exact stamps
  rate: 100.0                            # [Hz] (default: 100.0)

laser:                                   # /laser/scan, frame laser (moves with the nod, see frames.h)
  enabled: true                          # simulate the nodding laser [-] (default: true)
  rate: 40.0                             # scans per second [Hz] (default: 40.0, UTM-30LX)
  clock_offset: 0.0                      # [s] (default: 0.0)
  stamp_jitter_std: 0.0002               # [s] (default: 0.0002)
  beam_count: 1081                       # [-] (default: 1081)
  field_of_view: 4.71238898038469        # 270 deg [rad] (default: 4.712389)
  revolution_steps: 1440                 # mirror steps per turn: time_increment = 1/(rate*steps) [-] (default: 1440)
  range_min: 0.1                         # [m] (default: 0.1)
  range_max: 30.0                        # [m] (default: 30.0)
  intensity_noise_fraction: 0.05         # relative std of intensity [-] (default: 0.05)
  optical_offset: [0.0, 0.0, 0.05]       # optical centre from the nodding axis (laser_mount -> laser_zero) [m] (default: [0, 0, 0.05])
  optical_rotation_rpy: [0.0, 0.005, 0.0]  # scan-plane misalignment on the rotating part, ZYX [rad] (default: [0, 0.005, 0])
  nod_center: 0.0                        # mean tilt, positive up [rad] (default: 0.0)
  nod_amplitude: 0.35                    # half range [rad] (default: 0.35)
  nod_period: 4.0                        # up + down sweep, ~2 s per sweep [s] (default: 4.0)

encoder:                                 # /laser/encoder, frame laser_mount, motor clock
  rate: 100.0                            # [Hz] (default: 100.0)
  clock_offset: -0.003                   # motor controller clock [s] (default: -0.003)
  stamp_jitter_std: 0.0003               # [s] (default: 0.0003)
  resolution: 0.0015339807878856412      # one count of a 4096-count encoder [rad] (default: 2 pi / 4096)
  noise_std: 0.0                         # [rad] (default: 0.0)
