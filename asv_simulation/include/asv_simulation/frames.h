// The one place where the simulator's frame conventions meet the outside world.
//
// The physics runs directly in the stack's own frames: `map` is East-North-Up and `base_link` is
// Forward-Left-Up at the centre of gravity (docs/conventions.md, REP-103). Sensors that report in
// the navigation convention (a compass reads clockwise from north, like the paper's NED yaw) and
// the FRD body axes of the paper are converted here and nowhere else, so test_frames.cpp can pin
// every convention against REP-103 facts.
#pragma once

#include <Eigen/Geometry>
#include <cmath>

namespace asv_simulation {
namespace frames {

constexpr double kPi = 3.14159265358979323846;

/// Wraps an angle into [-pi, pi) [rad].
inline double wrapToPi(double angle_rad) {
  double wrapped = std::fmod(angle_rad + kPi, 2.0 * kPi);
  if (wrapped < 0.0) wrapped += 2.0 * kPi;
  return wrapped - kPi;
}

/// ENU (map) vector to NED: swaps east/north and flips up.
inline Eigen::Vector3d enuToNed(const Eigen::Vector3d& enu) {
  return Eigen::Vector3d(enu.y(), enu.x(), -enu.z());
}
inline Eigen::Vector3d nedToEnu(const Eigen::Vector3d& ned) {
  return Eigen::Vector3d(ned.y(), ned.x(), -ned.z());
}
/// FLU (base_link) vector to the paper's FRD body axes; the map is its own inverse.
inline Eigen::Vector3d fluToFrd(const Eigen::Vector3d& flu) {
  return Eigen::Vector3d(flu.x(), -flu.y(), -flu.z());
}
inline Eigen::Vector3d frdToFlu(const Eigen::Vector3d& frd) {
  return fluToFrd(frd);
}

/// Rotation from ZYX Euler angles (roll about x, pitch about y, yaw about z; frame: map ENU,
/// body FLU), returning the orientation of base_link in map.
inline Eigen::Quaterniond quaternionFromEulerZyx(double roll_rad, double pitch_rad,
                                                 double yaw_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()));
}

/// ZYX Euler angles (roll, pitch, yaw) [rad] of base_link in map; yaw is ENU: 0 = east,
/// counter-clockwise positive. Pitch stays in (-pi/2, pi/2), which a boat never leaves.
inline Eigen::Vector3d eulerZyxFromQuaternion(const Eigen::Quaterniond& q_map_base) {
  const Eigen::Quaterniond q = q_map_base.normalized();
  const double roll = std::atan2(2.0 * (q.w() * q.x() + q.y() * q.z()),
                                 1.0 - 2.0 * (q.x() * q.x() + q.y() * q.y()));
  const double sin_pitch = 2.0 * (q.w() * q.y() - q.z() * q.x());
  const double pitch = std::asin(std::max(-1.0, std::min(1.0, sin_pitch)));
  const double yaw = std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                                1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
  return Eigen::Vector3d(roll, pitch, yaw);
}

/// Compass heading [rad] clockwise from north in [-pi, pi) of a forward axis with ENU yaw
/// [rad] (counter-clockwise from east): heading = pi/2 - yaw.
inline double compassHeadingFromEnuYaw(double enu_yaw_rad) {
  return wrapToPi(kPi / 2.0 - enu_yaw_rad);
}
inline double enuYawFromCompassHeading(double heading_rad) {
  return wrapToPi(kPi / 2.0 - heading_rad);
}

/// Horizontal unit vector in map (ENU) pointing along an ENU angle [rad] from east.
inline Eigen::Vector3d horizontalDirection(double enu_angle_rad) {
  return Eigen::Vector3d(std::cos(enu_angle_rad), std::sin(enu_angle_rad), 0.0);
}

/// Pose of the `laser` scan frame in `laser_mount` for an encoder angle [rad] (positive tilts
/// the scan plane up, asv_msgs/EncoderAngle): a rotation by -angle about the mount's y axis
/// (a right-handed +y rotation would tip +x down), then the fixed pose of the optical frame on
/// the rotating part, which /tf_static carries as laser_mount -> laser_zero (the laser frame
/// at encoder angle 0).
inline Eigen::Isometry3d laserInMount(double encoder_angle_rad,
                                      const Eigen::Isometry3d& mount_from_laser_zero) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.rotate(Eigen::AngleAxisd(-encoder_angle_rad, Eigen::Vector3d::UnitY()));
  return pose * mount_from_laser_zero;
}

}  // namespace frames
}  // namespace asv_simulation
