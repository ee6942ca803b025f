// Measurement, state and bookkeeping types of the estimator cores (ROS-free).
//
// Inside the cores the world frame is North-East-Down (NED) and the body frame is
// Forward-Right-Down (FRD) at the centre of gravity, as in the paper; frames.h converts to the
// REP-103 ENU/FLU frames of the ROS outputs. Times are double seconds (message stamps).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace asv_estimation {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// IMU sample rotated into the body axes (FRD). The lever arm of the IMU is not compensated: the
/// IC filter treats the accelerometer as if it sat at the centre of gravity.
struct ImuSample {
  double stamp = 0.0;                                              // [s]
  Eigen::Vector3d angular_velocity_frd = Eigen::Vector3d::Zero();  // [rad/s]
  Eigen::Vector3d specific_force_frd = Eigen::Vector3d::Zero();    // [m/s^2], at rest (0,0,-g)
};

/// GPS antenna position already converted to the metric world frame (NED axes).
struct GpsSample {
  double stamp = 0.0;                                              // [s]
  Eigen::Vector3d antenna_position_ned = Eigen::Vector3d::Zero();  // [m]
  Eigen::Matrix3d covariance_ned = Eigen::Matrix3d::Identity();    // [m^2]
  bool has_fix = true;  // false for NO_FIX: rejected as invalid
};

/// Heading of the body x axis, mounting offset of the compass already removed.
struct CompassSample {
  double stamp = 0.0;     // [s]
  double heading = 0.0;   // [rad] clockwise from north (NED yaw)
  double variance = 0.0;  // [rad^2]; <= 0 means unknown: the configured noise is used
};

/// Commanded thrust per configured thruster, in the order of the configuration's names.
struct ThrustSample {
  double stamp = 0.0;          // [s]
  std::vector<double> thrust;  // [N]
};

/// Position of the CoG (base_link) in the shore map's frame (NED axes), from registering a laser
/// sweep to the map. The map's coordinates are the world's plus the map's offset (the GPS error
/// its first session built it with): map = world + offset.
struct MapFixSample {
  double stamp = 0.0;                                            // [s] of the registered sweep
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();        // [m] in the map frame
  Eigen::Matrix3d covariance_ned = Eigen::Matrix3d::Identity();  // [m^2] of the registration
};

enum class Sensor : std::size_t { kImu = 0, kGps = 1, kCompass = 2, kThrusters = 3, kMapFix = 4 };
constexpr std::size_t kSensorCount = 5;
const char* sensorName(Sensor sensor);

/// Per-sensor bookkeeping (maps onto asv_msgs/SensorStatus).
struct SensorCounters {
  std::uint64_t accepted = 0;
  std::uint64_t rejected_invalid = 0;       // NaN/Inf, absurd values, bad covariance, no fix
  std::uint64_t rejected_out_of_order = 0;  // older than the reorder buffer, duplicate stamps
  std::uint64_t rejected_gate = 0;          // failed the chi-squared gate
  std::vector<double> last_innovation;      // [sensor units]
  double last_nis = 0.0;                    // [-]
};

/// Filter output in the internal frames (NED world, FRD body at the centre of gravity).
struct NavState {
  double stamp = 0.0;                                                       // [s]
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();                   // [m]
  Eigen::Quaterniond orientation_ned_frd = Eigen::Quaterniond::Identity();  // R_ned_frd
  Eigen::Vector3d velocity_frd = Eigen::Vector3d::Zero();                   // [m/s] in body axes
  Eigen::Vector3d angular_velocity_frd = Eigen::Vector3d::Zero();           // [rad/s]
  Eigen::Vector3d gyro_bias_frd = Eigen::Vector3d::Zero();                  // [rad/s]
  /// Covariance of [position_ned [m], world-frame attitude error about N,E,D [rad]].
  Matrix6d pose_covariance = Matrix6d::Identity();
  /// Covariance of [velocity_frd [m/s], angular_velocity_frd [rad/s]].
  Matrix6d twist_covariance = Matrix6d::Identity();
  /// Estimated GPS offset (fix minus true antenna position) and its variances, NED [m], [m^2];
  /// zero for filters without that state.
  Eigen::Vector3d gps_offset_ned = Eigen::Vector3d::Zero();
  Eigen::Vector3d gps_offset_variance_ned = Eigen::Vector3d::Zero();
  /// Estimated offset of the shore map (map minus world coordinates) and its variances, NED;
  /// valid only while map_offset_known (a map has been anchored, see Estimator::addMapFix).
  bool map_offset_known = false;
  Eigen::Vector3d map_offset_ned = Eigen::Vector3d::Zero();
  Eigen::Vector3d map_offset_variance_ned = Eigen::Vector3d::Zero();
};

}  // namespace asv_estimation
