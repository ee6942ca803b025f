// The one place where the cores' NED world / FRD body frames meet REP-103 (ENU map, FLU
// base_link). Every conversion of the package goes through these functions.
#pragma once

#include "asv_estimation/types.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>

namespace asv_estimation {
namespace frames {

/// Axis permutation ENU <-> NED (its own inverse): (e, n, u) <-> (n, e, -d).
inline Eigen::Matrix3d enuFromNed() {
  Eigen::Matrix3d m;
  m << 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, -1.0;
  return m;
}
/// Axis flip FLU <-> FRD (its own inverse).
inline Eigen::Matrix3d fluFromFrd() {
  return Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
}

inline Eigen::Vector3d nedFromEnu(const Eigen::Vector3d& enu) {
  return Eigen::Vector3d(enu.y(), enu.x(), -enu.z());
}
inline Eigen::Vector3d enuFromNed(const Eigen::Vector3d& ned) {
  return Eigen::Vector3d(ned.y(), ned.x(), -ned.z());
}
inline Eigen::Vector3d frdFromFlu(const Eigen::Vector3d& flu) {
  return Eigen::Vector3d(flu.x(), -flu.y(), -flu.z());
}
inline Eigen::Vector3d fluFromFrd(const Eigen::Vector3d& frd) {
  return frdFromFlu(frd);
}

/// Covariance of an ENU vector expressed in NED (and back: the map is its own inverse).
inline Eigen::Matrix3d nedCovarianceFromEnu(const Eigen::Matrix3d& enu_cov) {
  const Eigen::Matrix3d t = enuFromNed();
  return t * enu_cov * t.transpose();
}

/// R_enu_flu of R_ned_frd.
inline Eigen::Quaterniond enuFluFromNedFrd(const Eigen::Quaterniond& q_ned_frd) {
  return Eigen::Quaterniond(enuFromNed() * q_ned_frd.toRotationMatrix() * fluFromFrd())
      .normalized();
}
inline Eigen::Quaterniond nedFrdFromEnuFlu(const Eigen::Quaterniond& q_enu_flu) {
  return Eigen::Quaterniond(enuFromNed() * q_enu_flu.toRotationMatrix() * fluFromFrd())
      .normalized();
}

/// Compass heading [rad] (clockwise from north, NED yaw of the body x axis) of an ENU/FLU
/// attitude, and the ENU yaw (counter-clockwise from east) of a heading.
inline double enuYawFromHeading(double heading) {
  return M_PI / 2.0 - heading;
}

/// Yaw [rad] (counter-clockwise, about the reference's z) of base_link's x axis from a sensor's
/// orientation in its own reference frame (sensor_msgs/Imu orientation, q_ref_sensor) and its
/// mounting (TF base_link -> sensor, q_base_sensor): q_ref_base = q_ref_sensor q_base_sensor^-1.
inline double baseYawFromSensorOrientation(const Eigen::Quaterniond& q_ref_sensor,
                                           const Eigen::Quaterniond& q_base_sensor) {
  const Eigen::Vector3d x_axis =
      (q_ref_sensor.normalized() * q_base_sensor.normalized().inverse()) * Eigen::Vector3d::UnitX();
  return std::atan2(x_axis.y(), x_axis.x());
}

/// Heading [rad] of the body x axis from a compass whose frame is yawed by `mount_yaw_flu`
/// [rad] (counter-clockwise about base_link z, from TF) relative to base_link: the compass x axis
/// points `mount_yaw_flu` to port of the bow, i.e. its clockwise heading is smaller by that.
inline double bodyHeadingFromCompass(double compass_heading, double mount_yaw_flu) {
  double h = compass_heading + mount_yaw_flu;
  h = std::fmod(h + M_PI, 2.0 * M_PI);
  if (h < 0.0) h += 2.0 * M_PI;
  return h - M_PI;
}

/// Odometry in REP-103 frames: pose of base_link (FLU) in the ENU world, twist in base_link.
struct EnuOdometry {
  double stamp = 0.0;
  Eigen::Vector3d position_enu = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation_enu_flu = Eigen::Quaterniond::Identity();
  Eigen::Vector3d linear_velocity_flu = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity_flu = Eigen::Vector3d::Zero();
  /// [x, y, z, rotation about world x, y, z] as in nav_msgs/Odometry.
  Eigen::Matrix<double, 6, 6> pose_covariance = Eigen::Matrix<double, 6, 6>::Identity();
  /// [vx, vy, vz, wx, wy, wz] in base_link.
  Eigen::Matrix<double, 6, 6> twist_covariance = Eigen::Matrix<double, 6, 6>::Identity();
};

inline EnuOdometry toEnu(const NavState& s) {
  EnuOdometry o;
  o.stamp = s.stamp;
  o.position_enu = enuFromNed(s.position_ned);
  o.orientation_enu_flu = enuFluFromNedFrd(s.orientation_ned_frd);
  o.linear_velocity_flu = fluFromFrd(s.velocity_frd);
  o.angular_velocity_flu = fluFromFrd(s.angular_velocity_frd);
  // Position and world-frame rotation errors both transform with the ENU<-NED map; body
  // velocities and rates with the FLU<-FRD map.
  Eigen::Matrix<double, 6, 6> world = Eigen::Matrix<double, 6, 6>::Zero();
  world.block<3, 3>(0, 0) = enuFromNed();
  world.block<3, 3>(3, 3) = enuFromNed();
  o.pose_covariance = world * s.pose_covariance * world.transpose();
  Eigen::Matrix<double, 6, 6> body = Eigen::Matrix<double, 6, 6>::Zero();
  body.block<3, 3>(0, 0) = fluFromFrd();
  body.block<3, 3>(3, 3) = fluFromFrd();
  o.twist_covariance = body * s.twist_covariance * body.transpose();
  return o;
}

}  // namespace frames
}  // namespace asv_estimation
