// Parameters of the estimator cores and their loading through asv_common::StrictConfig.
// The shipped config/*.yaml files hold every key with its unit and default.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace asv_common {
class StrictConfig;
}

namespace asv_estimation {

/// Reorder buffer and sanity limits shared by the three filters.
struct FrontendParams {
  double reorder_buffer_s = 0.05;  // [s] measurements are held this long to sort them
  double max_time_jump_s = 2.0;    // [s] a larger forward gap resets the filter
  // Divergence (Estimator::divergences): an initialized filter whose state passes one of these
  // bounds is reset, counted and reported, never published as an estimate.
  double max_speed_mps = 30.0;        // [m/s] estimated speed above this (no surface vessel's)
  double max_position_std_m = 1.0e4;  // [m] position standard deviation above this
  int max_consecutive_gated = 50;     // compass or map fixes gated in a row (GPS: see gateGps)
  // Start-up gravity check: the mean specific force over the first gravity_check_s of IMU data
  // must point within max_gravity_tilt_rad of body up and be about g, else the mounting (or the
  // accelerometer) is wrong and every IMU sample is refused.
  double gravity_check_s = 1.0;       // [s]
  double max_gravity_tilt_rad = 0.5;  // [rad] (29 deg: no boat sits or rolls that far on average)
  double max_specific_force_mps2 = 196.1;  // [m/s^2] |accel| above this (20 g) is absurd
  double max_angular_rate_radps = 20.0;    // [rad/s] |gyro| above this is absurd
  double gps_gate_chi2 = 16.27;            // [-] chi^2(3) at 99.9 %
  double gps_min_variance_m2 = 0.01;       // [m^2] floor on the reported GPS variance
  double compass_gate_chi2 = 10.83;        // [-] chi^2(1) at 99.9 %
  double compass_default_std_rad = 0.05;   // [rad] used when the message gives no variance
  Eigen::Vector3d gps_lever_arm_frd = Eigen::Vector3d::Zero();  // [m] antenna from CoG, FRD
};

/// IMU-centric filter.
struct IcParams {
  FrontendParams frontend;
  double gravity_mps2 = 9.81;            // [m/s^2]
  double gyro_noise_density = 2e-3;      // [rad/s/sqrt(Hz)]
  double accel_noise_density = 2e-2;     // [m/s^2/sqrt(Hz)]
  double gyro_bias_random_walk = 2e-5;   // [rad/s^2/sqrt(Hz)]
  double accel_bias_random_walk = 2e-4;  // [m/s^3/sqrt(Hz)]
  double initial_position_std_m = 2.0;
  double initial_velocity_std_mps = 0.5;
  double initial_roll_pitch_std_rad = 0.05;
  double initial_yaw_std_rad = 0.1;
  double initial_gyro_bias_std_radps = 0.01;
  double initial_accel_bias_std_mps2 = 0.1;
};

struct ThrusterGeometry {
  std::string name;
  Eigen::Vector3d position_frd = Eigen::Vector3d::Zero();    // [m] from the CoG
  Eigen::Vector3d direction_frd = Eigen::Vector3d::UnitX();  // unit, positive thrust
};

/// Default thruster geometry of docs/conventions.md (two thrusters 1.1 m aft, 0.5 m port/stbd).
std::vector<ThrusterGeometry> defaultThrusters();

/// Fossen model of Eq. 1-4 (Table 1 defaults) and its discretization.
struct BoatModelParams {
  double mass_kg = 155.0;
  Eigen::Vector3d inertia_kgm2 = Eigen::Vector3d(5.0, 2.0, 190.0);  // I_phi, I_theta, I_psi
  // D_x, D_y, D_z [kg/s], D_phi, D_theta, D_psi [kg m^2/s]
  Eigen::Matrix<double, 6, 1> damping =
      (Eigen::Matrix<double, 6, 1>() << 80.0, 1000.0, 900.0, 0.5, 0.5, 200.0).finished();
  double restoring_z = 600.0;         // G_z [kg/s^2] on (down - equilibrium_down)
  double restoring_roll = 70.0;       // G_phi [kg m^2/s^2]
  double restoring_pitch = 70.0;      // G_theta [kg m^2/s^2]
  double equilibrium_down_m = 0.0;    // [m] down coordinate of the CoG at rest in the world frame
  double integration_dt_s = 0.01;     // [s] fixed Euler step
  double force_noise_density = 20.0;  // [N/sqrt(Hz)] unmodelled force tau_e
  double torque_noise_density = 3.0;  // [N m/sqrt(Hz)] unmodelled torque tau_e
  double max_thrust_n = 500.0;        // [N] larger commands are absurd
  double command_timeout_s = 1.0;     // [s] thrust falls to zero without fresh commands
  std::vector<ThrusterGeometry> thrusters = defaultThrusters();
  // False: no thruster commands exist (another vessel's bag, no thrust log). The thrusters'
  // force is then unknown and carried by the environment-force state (see
  // carryUnknownThrustInEnvironmentForce); commands, if any arrive, are ignored.
  bool thrust_commands = true;
  // How the unknown thrust may act, as accelerations (times the mass they are forces), so that
  // one value suits a dinghy and a ship: the random walk of its horizontal acceleration, its
  // prior, and the white noise of the yaw acceleration that differential thrust gives.
  double unknown_thrust_accel_random_walk_mps2_per_sqrt_s = 0.2;
  double unknown_thrust_initial_accel_std_mps2 = 0.5;
  double unknown_thrust_yaw_accel_noise_radps2_per_sqrt_hz = 0.1;
};

/// Slowly varying environmental force on the hull in the world frame: wind, current and wave
/// drift, Fossen's bias b (Fossen & Strand 1999), horizontal north/east components, as a random
/// walk. Without it an unmodelled steady force (6 m/s of wind pushes the boat by ~0.3 m/s) makes
/// the model's velocity wrong for as long as it blows and the position lag the GPS by metres.
/// Disabled, the filters are exactly the paper's (the state is kept and stays zero).
struct EnvironmentForceParams {
  bool enabled = true;
  double random_walk_n_per_sqrt_s = 0.5;  // [N/sqrt(s)] how fast the force may change
  double initial_std_n = 20.0;            // [N] prior on each component at initialization
};

/// Error of Table 1's linear surge and sway damping D_x, D_y as states (a random walk each):
/// m nu_1_dot = ... - (D + diag(dD_x, dD_y, 0)) nu_1. Table 1 is a fit for the paper's boat; a
/// real hull's drag is quadratic in the speed through the water (its linear equivalent changes
/// with speed and leeway) and the sway damping governs how far a side force (beam wind) pushes
/// the boat sideways. With D fixed, the world-frame force b_e absorbs D_y's error on a straight
/// leg as a force across the hull, which points along the hull after a turn (measured: 91 N,
/// 0.85 m/s, 50 m in a 60 s GPS outage). The states are estimated while the GPS is present (the
/// GPS track against the compass heading gives the leeway) and carried with their uncertainty
/// through an outage. Disabled, the filters are exactly the previous ones (the states stay zero).
struct DampingErrorParams {
  bool enabled = true;
  Eigen::Vector2d initial_std_kgps = Eigen::Vector2d(40.0, 500.0);  // [kg/s] surge, sway prior
  // [kg/s/sqrt(s)] how fast the linear-equivalent damping may change (speed, load)
  Eigen::Vector2d random_walk_kgps_per_sqrt_s = Eigen::Vector2d(0.2, 2.0);
  // [-] D + dD is kept at least this fraction of Table 1's D (a hull always damps)
  double min_damping_fraction = 0.1;
};

/// Slowly varying error of the GPS fixes (satellite geometry, ionosphere, multipath) as a
/// first-order Gauss-Markov state per NED axis, p_gps = p + R lever + b_gps + white noise. Such an
/// error is common to minutes of fixes: averaging them cannot remove it, and a filter that takes
/// the fixes as independent claims a position accuracy of decimetres while it is off by the
/// offset (measured: 1.8 m error at 0.5 m 1-sigma on the windy mission with the GPS present).
/// The state is not observable from the GPS alone; it keeps the position covariance honest and
/// lets a slow drift of the fixes be an offset instead of a velocity. Disabled, the filters are
/// exactly the previous ones (the state stays zero).
struct GpsOffsetParams {
  bool enabled = true;
  double horizontal_std_m = 1.5;   // [m] stationary std of the north and east offsets
  double vertical_std_m = 3.0;     // [m] stationary std of the down offset
  double time_constant_s = 300.0;  // [s] correlation time
};

/// Registrations of laser sweeps to the shore map as position fixes (beyond the paper). The map
/// carries an offset (map = world + offset: the GPS error of the poses it was built with), a
/// constant state of MB3D and MBCF; with GPS (world + GPS offset) beside it, the filter tells
/// the two offsets apart as far as the map's anchor allows (see Estimator::addMapFix).
struct MapFixParams {
  bool enabled = true;       // false = fixes are refused: the filter without the map
  double max_delay_s = 5.0;  // [s] fixes older than this (behind the filter) are refused
  double gate_chi2 = 16.27;  // [-] chi^2(3) at 99.9 %
  // [m^2] floor on the registration's variance: ICP reports millimetres where, against the
  // simulated truth, a sweep's registration is off by ~0.4 m (a map built at several offsets).
  double min_variance_m2 = 0.25;
  double delay_motion_std_mps = 0.05;  // [m/s] error of the predicted motion that bridges a delay
  // [m/sqrt(s)] how fast the map's offset may differ along the track: the map was built from
  // poses whose GPS offset drifted, so its regions disagree by decimetres to a metre.
  double map_offset_random_walk_m_per_sqrt_s = 0.05;
};

/// Model-based 3-D filter.
struct Mb3dParams {
  FrontendParams frontend;
  BoatModelParams model;
  double gyro_measurement_std_radps = 0.02;  // [rad/s] per sample
  double gyro_bias_random_walk = 2e-5;       // [rad/s^2/sqrt(Hz)]
  double initial_position_std_m = 2.0;
  double initial_velocity_std_mps = 0.5;
  double initial_angular_rate_std_radps = 0.1;
  double initial_roll_pitch_std_rad = 0.05;
  double initial_yaw_std_rad = 0.1;
  double initial_gyro_bias_std_radps = 0.01;
  EnvironmentForceParams environment_force;
  DampingErrorParams damping_error;
  GpsOffsetParams gps_offset;
  MapFixParams map_fix;
};

/// Complementary attitude filter + reduced model-based EKF.
struct MbcfParams {
  FrontendParams frontend;
  BoatModelParams model;
  double gravity_mps2 = 9.81;
  double k_p = 1.0;                           // [1/s] proportional gain
  double k_i = 0.05;                          // [1/s^2] integral (bias) gain
  double k_accel = 1.0;                       // [-] weight of the gravity direction
  double k_compass = 1.0;                     // [-] weight of the north direction
  bool compensate_model_acceleration = true;  // remove the model's acceleration from the accel
  double max_accel_deviation_mps2 = 3.0;      // [m/s^2] gravity term skipped beyond this residual
  double max_correction_interval_s = 0.5;     // [s] cap of the hold time of one correction
  // Horizontal accelerometer bias learnt from the hull's hydrostatic equilibrium (the boat floats
  // level on average): time constant of that average [s], 0 = off (the paper's filter).
  double accel_bias_time_constant_s = 30.0;
  double max_accel_bias_mps2 = 0.5;         // [m/s^2] the learnt bias is clamped to this per axis
  double reported_attitude_std_rad = 0.02;  // [rad] attitude accuracy put in the odometry
  double reported_angular_rate_std_radps = 0.02;  // [rad/s] rate accuracy put in the odometry
  double initial_position_std_m = 2.0;
  double initial_velocity_std_mps = 0.5;
  EnvironmentForceParams environment_force;
  DampingErrorParams damping_error;
  GpsOffsetParams gps_offset;
  MapFixParams map_fix;
};

/// World frame and output settings of the ROS wrappers (kept ROS-free so that the headless
/// runner and the tests read the same file).
struct OutputParams {
  std::string world_frame_type = "local_enu";  // local_enu | lv95 | utm
  double datum_latitude_deg = 47.32023;        // [deg] WGS84
  double datum_longitude_deg = 8.553017;       // [deg] WGS84
  double datum_height_m = 406.0;               // [m] ellipsoidal
  // [m] fixes farther from the datum are refused: the frames are local (the ENU plane leaves the
  // water by d^2 / 2R, 2 m at 5 km, and tilts the vertical by d / R)
  double max_datum_distance_m = 5000.0;
  double magnetic_declination_rad = 0.0;  // [rad] east-positive, for magnetic headings
  std::string world_frame_id = "map";
  std::string base_frame_id = "base_link";
  bool publish_tf = false;
  std::string tf_parent_frame = "map";
  double status_period_s = 1.0;  // [s] EstimatorStatus and diagnostics period
};

// Loaders read every key of their section and record errors in `config`; the caller calls
// config.finish() after reading its own keys so that one attempt names every problem.
FrontendParams loadFrontendParams(asv_common::StrictConfig& config);
BoatModelParams loadBoatModelParams(asv_common::StrictConfig& config);
IcParams loadIcParams(asv_common::StrictConfig& config);
Mb3dParams loadMb3dParams(asv_common::StrictConfig& config);
MbcfParams loadMbcfParams(asv_common::StrictConfig& config);
EnvironmentForceParams loadEnvironmentForceParams(asv_common::StrictConfig& config);
DampingErrorParams loadDampingErrorParams(asv_common::StrictConfig& config);
GpsOffsetParams loadGpsOffsetParams(asv_common::StrictConfig& config);
MapFixParams loadMapFixParams(asv_common::StrictConfig& config);
OutputParams loadOutputParams(asv_common::StrictConfig& config);

}  // namespace asv_estimation
