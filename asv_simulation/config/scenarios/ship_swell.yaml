# Ship in swell: another vessel than the paper's boat, as a new user's recordings would be. A
# 30 m, 800 t box hull with a small metacentric height rolls slowly (natural roll period
# 18 s, see vessel.cog_from_keel_center) and heaves about +-2 m in a long swell (Hs 2.75 m,
# Tp 12 s); an IMU at 10 Hz, RTK-like GNSS (5 cm white noise, no slow offset, steps,
# multipath or dropouts), a 0.1 deg heading sensor and no thruster log (thruster_command.enabled
# false: the thrusters drive the ship, their commands are not in the bag). No laser (open water,
# no shore scene). It tests that the estimators hold on a vessel they were not tuned for.
# Every key is required (asv_common::StrictConfig); comments give the unit and windy_waves.yaml's
# value as the default. Frames: map = ENU at the datum, base_link = FLU at the centre of gravity
# (CoG); angles in rad, ENU angles from east, counter-clockwise. Simulated by asv_simulation; see
# its README for the physics.
scenario:
  session: swell                         # survey session label [-] (default: october)
  start_epoch_utc: "2013-10-10T10:00:00Z"  # bag stamps start here [ISO 8601 UTC] (default: 2013-10-10T10:00:00Z)
  seed: 1                                # random seed, same seed = same bag bytes [-] (default: 1)
  duration: 600.0                        # simulated time [s] (default: 600.0)
  integration_step: 0.005                # fixed RK4 step [s] (default: 0.005)

# The same datum as the other scenarios: the estimators' world_frame (asv_estimation/config, which
# this scenario must not need changed) holds it and refuses fixes farther than 5 km from it. Only
# the geometry matters to the simulator; the ship sails within 1 km of it.
datum:                                   # origin of map (ENU) on WGS84
  latitude: 47.32023                     # [deg] (default: 47.32023)
  longitude: 8.553017                    # [deg] (default: 8.553017)
  height: 406.0                          # ellipsoidal height of the mean water surface [m] (default: 406.0)

vessel:
  model: nonlinear                       # nonlinear | linear_fossen (TEST-ONLY) [-] (default: nonlinear)
  linear_fossen:                         # used only with model: linear_fossen
    inertia: [5.0, 2.0, 190.0]           # [kg m^2] (default: [5, 2, 190])
    damping: [80.0, 1000.0, 900.0, 0.5, 0.5, 200.0]  # [kg/s] x3, [kg m^2/s] x3 (default: Table 1)
    restoring: [600.0, 70.0, 70.0]       # [kg/s^2], [kg m^2/s^2] x2 (default: [600, 70, 70])
  # Draft m / (rho L B) = 800e3 / (1025 * 30 * 8) = 3.252 m, close to B / sqrt(6) where KM of a
  # box is least: KM = T/2 + B^2/(12 T) (1 - 1/12^2) = 3.255 m then hardly changes as the ship
  # heaves relative to the swell (at half this draft GM changed by 1.5 m per m of immersion, and
  # the ship rolled parametrically). KG 3.138 m leaves GM_T = 0.117 m and
  # T_roll = 2 pi sqrt((I_roll + A_roll) / (m g GM_T)) = 18.0 s. Simulated free decay from 2 deg
  # in flat water (test_physics): 18.1 s. In this swell (seeds 1 / 2 / 3, 600 s) the truth's roll
  # crosses zero upwards every 16.4 / 17.3 / 16.9 s and its spectrum (60 s mean removed) peaks at
  # 16.2 / 14.6 / 15.8 s, the 12 s swell forcing it beside the resonance; roll 1.6 / 1.9 / 2.0 deg
  # RMS (up to 8.4 deg), heave -2.3..+1.8 / -2.9..+2.4 / -3.0..+2.5 m. Such a tender hull is
  # what a loaded cargo ship or a working vessel with deck gear is; heave and pitch periods are
  # 4.2 s and 4.7 s, so the ship follows the 12 s swell up and down.
  mass: 800000.0                         # 800 t [kg] (default: 155.0, paper)
  hull_length: 30.0                      # box hull length [m] (default: 2.5, paper)
  hull_beam: 8.0                         # box hull beam [m] (default: 1.8, paper)
  hull_height: 6.0                       # box hull height, keel to deck [m] (default: 0.9, paper)
  cog_from_keel_center: [0.0, 0.0, 3.138]  # high CoG: small GM_T, slow roll [m] (default: [0, 0, 0.30])
  inertia: [6.67e6, 6.24e7, 6.43e7]      # solid box m (B^2 + H^2) / 12 etc. about the CoG [kg m^2] (default: [45, 80, 110])
  # Surge, sway and heave added mass are equal (37.5 % of m): the model's Munk moments
  # (A_i - A_j) u_i u_j use the velocity through still water, so with unequal values the swell's
  # orbital motion, which the real water shares, turned the ship by up to 40 deg off its track
  # (a real hull's lift and rudder also balance the still-water part).
  added_mass: [3.0e5, 3.0e5, 3.0e5, 8.7e5, 3.0e7, 3.0e7]  # [kg] x3; roll 13 % of I, pitch, yaw [kg m^2] (default: [8, 40, 300, 10, 30, 20])
  # Roll 8 %, heave 12 %, pitch 10 % of critical; surge 18 kN + 45 kN at 3 m/s; yaw time
  # constant (I + A) / D = 16 s, so the 2 x 3 m lever of the shafts turns the ship at up to
  # 2 deg/s (about 80 m radius at 3 m/s). Damping acts on the velocity through still water, so
  # heave damping is kept low: in reality the swell's orbital motion is not resisted.
  linear_damping: [6000.0, 8.0e4, 4.0e5, 4.2e5, 2.5e7, 6.0e6]  # [kg/s] x3, [kg m^2/s] x3 (default: [20, 200, 900, 160, 300, 100])
  quadratic_damping: [5000.0, 5.0e4, 2.0e5, 1.0e6, 1.0e8, 2.0e7]  # [kg/m] x3, [kg m^2] x3 (default: [40, 400, 500, 20, 50, 100])
  hydrostatic_columns_along: 10          # 3 m apart: the shortest waves (4.8 s) are 36 m long [-] (default: 8)
  hydrostatic_columns_across: 12         # [-] (default: 6)
  wave_slope_force: true                 # the swell's pressure gradient on the hull's sides: a tender hull rolls with m g GM alpha, not m g BM alpha (README) [-] (default: false)
  water_density: 1025.0                  # sea water [kg/m^3] (default: 1000.0)
  gravity: 9.81                          # [m/s^2] (default: 9.81)
  air_density: 1.225                     # [kg/m^3] (default: 1.225)
  frontal_area: 48.0                     # freeboard and superstructure seen from ahead [m^2] (default: 0.9)
  lateral_area: 150.0                    # seen from the side [m^2] (default: 1.6)
  drag_coefficient_longitudinal: 0.8     # [-] (default: 0.8)
  drag_coefficient_lateral: 1.0          # [-] (default: 1.0)
  wind_center_of_effort: [-2.0, 0.0, 4.0]  # superstructure aft, 4 m above the water [m] (default: [0.1, 0, 0.45])
  initial_position: [0.0, 0.0]           # CoG at start, map east/north [m] (default: [0, 0])
  initial_yaw: 0.0                       # ENU yaw at start [rad] (default: 0.0 = facing east)

thrusters:                               # two shaft lines; names are the ThrusterCommand names
  port:
    position: [-14.0, 3.0, -1.6]         # propeller from the CoG, base_link [m] (default: [-1.1, 0.5, -0.4])
    direction: [1.0, 0.0, 0.0]           # unit thrust axis, base_link [-] (default: [1, 0, 0])
    time_constant: 2.0                   # engine and propeller spin-up [s] (default: 0.3)
    min_thrust: -25000.0                 # astern [N] (default: -30.0)
    max_thrust: 50000.0                  # ahead: 2 x 50 kN give ~3.9 m/s [N] (default: 60.0)
  starboard:
    position: [-14.0, -3.0, -1.6]        # [m] (default: [-1.1, -0.5, -0.4])
    direction: [1.0, 0.0, 0.0]           # [-] (default: [1, 0, 0])
    time_constant: 2.0                   # [s] (default: 0.3)
    min_thrust: -25000.0                 # [N] (default: -30.0)
    max_thrust: 50000.0                  # [N] (default: 60.0)

waves:                                   # swell: JONSWAP, long-crested, deep water
  enabled: true                          # [-] (default: true)
  significant_height: 2.75               # Hs: heave up to about +-2 m [m] (default: 0.22)
  peak_period: 12.0                      # Tp: 225 m long swell [s] (default: 2.5)
  peak_enhancement: 3.3                  # JONSWAP gamma [-] (default: 3.3)
  direction_to: 1.2                      # mean travel direction, ENU [rad] (default: 0.6)
  spreading_exponent: 10.0               # narrow swell spread [-] (default: 3.0)
  frequency_components: 16               # [-] (default: 16)
  direction_components: 4                # [-] (default: 4)
  min_frequency_factor: 0.6              # down to 20 s periods: the roll resonance gets some energy [-] (default: 0.6)
  max_frequency_factor: 2.5              # [-] (default: 2.5)

wind:
  enabled: true                          # [-] (default: true)
  mean_speed: 7.0                        # [m/s] (default: 6.0)
  direction_to: 1.0                      # where the air goes, ENU [rad] (default: 0.6)
  gust_speed_std: 1.75                   # 25 % gust intensity [m/s] (default: 1.5)
  gust_time_constant: 8.0                # [s] (default: 8.0)
  direction_std: 0.15                    # [rad] (default: 0.15)
  direction_time_constant: 60.0          # [s] (default: 60.0)

current:
  enabled: true                          # [-] (default: true)
  velocity: [0.2, 0.1]                   # tidal stream east/north [m/s] (default: [0.03, 0.02])

autopilot:                               # LOS guidance + PID heading + PI speed, reads the true state
  rate: 10.0                             # control rate [Hz] (default: 10.0)
  lookahead: 150.0                       # LOS lookahead, 5 ship lengths [m] (default: 8.0)
  acceptance_radius: 100.0               # the turn starts this far from the corner: about the turning radius [m] (default: 4.0)
  # Heading loop on (I_yaw + A_yaw) r_dot + D_yaw r = N: 0.1 rad/s closed-loop bandwidth, damping
  # ratio 0.9; the speed loop's integral carries the ~63 kN of cruise resistance.
  heading_kp: 9.4e5                      # [N m/rad] (default: 40.0)
  heading_ki: 9.4e3                      # [N m/(rad s)] (default: 2.0)
  heading_kd: 1.1e7                      # on yaw rate [N m s/rad] (default: 60.0)
  speed_kp: 1.0e5                        # [N s/m] (default: 80.0)
  speed_ki: 8.0e3                        # [N/m] (default: 15.0)
  integrator_limit: 15.0                 # cap of both integrals [rad s], [m] (default: 5.0)

mission:                                 # segments in order; track = waypoints, drift = thrusters off
  survey_box:
    type: track                          # [-]
    speed: 3.0                           # through the water, ~6 kn [m/s] (default: 1.0)
    # A 600 m x 400 m box in open water: head, beam and following swell in turn.
    waypoints: [600.0, 0.0, 600.0, 400.0, 0.0, 400.0, 0.0, 0.0]  # [m]

frames:                                  # mountings in base_link, published on /tf_static
  imu_link:
    translation: [2.0, 0.5, -1.5]        # in the engine room, turned across the ship [m] (default: [0.30, 0.10, 0.15])
    rotation_rpy: [0.0, 0.0, 1.5707963267948966]  # ZYX roll, pitch, yaw [rad] (default: [0, 0, pi/2])
  gps_antenna:
    translation: [-4.0, 0.0, 6.0]        # on the mast above the wheelhouse [m] (default: [-0.60, 0, 1.00])
    rotation_rpy: [0.0, 0.0, 0.0]        # [rad] (default: [0, 0, 0])
  compass_link:
    translation: [-3.0, 0.0, 4.0]        # heading sensor on the wheelhouse roof [m] (default: [0.20, -0.30, 0.40])
    rotation_rpy: [0.0, 0.0, 0.0]        # [rad] (default: [0, 0, 0])
  prism:
    translation: [0.0, 0.0, 3.0]         # unused at sea, kept for the topic set [m] (default: [0, 0, 1.16])
    rotation_rpy: [0.0, 0.0, 0.0]        # [rad] (default: [0, 0, 0])
  laser_mount:
    translation: [14.0, 0.0, 2.0]        # bow; no laser in this scenario [m] (default: [1.30, 0, 0.45])
    rotation_rpy: [0.0, 0.0, 0.0]        # [rad] (default: [0, 0, 0])

imu:                                     # /imu/data, imu_link
  rate: 10.0                             # a motion sensor logged at 10 Hz [Hz] (default: 100.0)
  clock_offset: 0.0                      # stamp - true time [s] (default: 0.0)
  stamp_jitter_std: 0.0005               # [s] (default: 0.0005)
  gyro_noise_density: 0.0003             # [rad/s/sqrt(Hz)] (default: 0.0003)
  gyro_bias_random_walk: 0.00002         # [rad/s^2/sqrt(Hz)] (default: 2e-5)
  gyro_turn_on_bias_std: 0.002           # [rad/s] (default: 0.002)
  accel_noise_density: 0.002             # [m/s^2/sqrt(Hz)] (default: 0.002)
  accel_bias_random_walk: 0.0002         # [m/s^3/sqrt(Hz)] (default: 2e-4)
  accel_turn_on_bias_std: 0.05           # [m/s^2] (default: 0.05)

compass:                                 # /compass/heading, compass_link: a GNSS-compass-grade heading
  rate: 10.0                             # [Hz] (default: 10.0)
  clock_offset: 0.0                      # [s] (default: 0.02)
  stamp_jitter_std: 0.001                # [s] (default: 0.001)
  noise_std: 0.00175                     # 0.1 deg [rad] (default: 0.02)
  bias: 0.0                              # constant deviation [rad] (default: 0.0)
  true_north: true                       # referenced to true north [-] (default: true)

gps:                                     # /gps/fix, gps_antenna: RTK-like, white noise only
  rate: 5.0                              # [Hz] (default: 5.0)
  clock_offset: 0.0                      # stamped at the measurement epoch (PPS time) [s] (default: 0.10)
  stamp_jitter_std: 0.002                # [s] (default: 0.002)
  white_horizontal_std: 0.05             # per axis [m] (default: 0.5)
  white_vertical_std: 0.10               # RTK height is about twice as noisy [m] (default: 1.0)
  offset_horizontal_std: 0.0             # no Gauss-Markov offset [m] (default: 1.2)
  offset_vertical_std: 0.0               # [m] (default: 2.0)
  offset_time_constant: 300.0            # unused with zero offsets [s] (default: 300.0)
  step_mean_interval: 0.0                # no constellation steps [s] (default: 240.0)
  step_horizontal_std: 0.0               # [m] (default: 0.8)
  step_vertical_std: 0.0                 # [m] (default: 1.2)
  multipath_probability: 0.0             # no outliers at sea [-] (default: 0.005)
  multipath_min: 0.0                     # [m] (default: 3.0)
  multipath_max: 0.0                     # [m] (default: 8.0)
  dropout_mean_interval: 0.0             # no dropouts [s] (default: 300.0)
  dropout_mean_duration: 0.0             # [s] (default: 3.0)
  reported_horizontal_std: 0.05          # the receiver reports its true accuracy [m] (default: 2.0)
  reported_vertical_std: 0.10            # [m] (default: 4.0)

theodolite:                              # /ground_truth/prism, map (unused at sea)
  rate: 10.0                             # [Hz] (default: 10.0)
  clock_offset: 0.0                      # [s] (default: 0.0)
  stamp_jitter_std: 0.0                  # [s] (default: 0.0)
  noise_std: 0.002                       # per axis [m] (default: 0.002, paper)

thruster_command:                        # /thrusters/command, base_link
  enabled: false                         # no thrust log on this vessel: the topic is not in the bag [-] (default: true)
  rate: 10.0                             # [Hz] (default: 10.0)
  clock_offset: 0.0                      # [s] (default: 0.0)
  stamp_jitter_std: 0.0005               # [s] (default: 0.0005)

ground_truth:                            # /ground_truth/odometry, map -> base_link, exact stamps
  rate: 100.0                            # [Hz] (default: 100.0)

laser:                                   # /laser/scan: off (the shore scene is the lake's)
  enabled: false                         # [-] (default: true)
  rate: 40.0                             # [Hz] (default: 40.0, UTM-30LX)
  clock_offset: 0.0                      # [s] (default: 0.0)
  stamp_jitter_std: 0.0002               # [s] (default: 0.0002)
  beam_count: 1081                       # [-] (default: 1081)
  field_of_view: 4.71238898038469        # [rad] (default: 4.712389)
  revolution_steps: 1440                 # [-] (default: 1440)
  range_min: 0.1                         # [m] (default: 0.1)
  range_max: 30.0                        # [m] (default: 30.0)
  intensity_noise_fraction: 0.05         # [-] (default: 0.05)
  optical_offset: [0.0, 0.0, 0.05]       # [m] (default: [0, 0, 0.05])
  optical_rotation_rpy: [0.0, 0.005, 0.0]  # [rad] (default: [0, 0.005, 0])
  nod_center: 0.0                        # [rad] (default: 0.0)
  nod_amplitude: 0.35                    # [rad] (default: 0.35)
  nod_period: 4.0                        # [s] (default: 4.0)

encoder:                                 # /laser/encoder: only with the laser
  rate: 100.0                            # [Hz] (default: 100.0)
  clock_offset: -0.003                   # [s] (default: -0.003)
  stamp_jitter_std: 0.0003               # [s] (default: 0.0003)
  resolution: 0.0015339807878856412      # [rad] (default: 2 pi / 4096)
  noise_std: 0.0                         # [rad] (default: 0.0)
