#include "ros_conversions.h"

#include <cmath>
#include <limits>

namespace asv_estimation {
namespace ros_conversions {

ImuSample imuFromMsg(const sensor_msgs::Imu& msg, const Eigen::Quaterniond& q_base_imu) {
  ImuSample s;
  s.stamp = msg.header.stamp.toSec();
  const Eigen::Vector3d w(msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z);
  const Eigen::Vector3d a(msg.linear_acceleration.x, msg.linear_acceleration.y,
                          msg.linear_acceleration.z);
  s.angular_velocity_frd = frames::frdFromFlu(q_base_imu * w);
  s.specific_force_frd = frames::frdFromFlu(q_base_imu * a);
  return s;
}

GpsSample gpsFromMsg(const sensor_msgs::NavSatFix& msg, const GeodeticConverter& converter) {
  GpsSample s;
  s.stamp = msg.header.stamp.toSec();
  s.has_fix = msg.status.status >= sensor_msgs::NavSatStatus::STATUS_FIX;
  Eigen::Vector3d enu;
  if (!converter.toWorld(msg.latitude, msg.longitude, msg.altitude, &enu)) {
    s.antenna_position_ned.setConstant(std::nan(""));  // rejected as invalid by the core
  } else {
    s.antenna_position_ned = frames::nedFromEnu(enu);
  }
  Eigen::Matrix3d cov_enu = Eigen::Matrix3d::Zero();
  if (msg.position_covariance_type != sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) cov_enu(r, c) = msg.position_covariance[3 * r + c];
    }
    if (msg.position_covariance_type == sensor_msgs::NavSatFix::COVARIANCE_TYPE_APPROXIMATED ||
        msg.position_covariance_type == sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN) {
      cov_enu = Eigen::Matrix3d(cov_enu.diagonal().asDiagonal());
    }
  }
  s.covariance_ned = frames::nedCovarianceFromEnu(cov_enu);
  return s;
}

CompassSample compassFromMsg(const asv_msgs::CompassHeading& msg, double mount_yaw_flu,
                             double magnetic_declination, double grid_convergence) {
  CompassSample s;
  s.stamp = msg.header.stamp.toSec();
  // The message promises [-pi, pi); a reading beyond one turn is corrupt, not a heading to wrap
  // (wrapped, 100 rad would become a plausible -0.53 rad): the core rejects the NaN as invalid.
  if (!(std::abs(msg.heading) <= 2.0 * M_PI)) {
    s.heading = std::numeric_limits<double>::quiet_NaN();
    s.variance = msg.variance;
    return s;
  }
  double heading = msg.heading;
  if (!msg.true_north) heading += magnetic_declination;
  heading += grid_convergence;
  s.heading =
      std::isfinite(heading) ? frames::bodyHeadingFromCompass(heading, mount_yaw_flu) : heading;
  s.variance = msg.variance;
  return s;
}

ThrustSample thrustFromMsg(const asv_msgs::ThrusterCommand& msg,
                           const std::vector<std::string>& configured_names) {
  ThrustSample s;
  s.stamp = msg.header.stamp.toSec();
  if (msg.names.size() != msg.thrust.size() || msg.names.size() != configured_names.size()) {
    return s;
  }
  s.thrust.resize(configured_names.size());
  for (std::size_t i = 0; i < configured_names.size(); ++i) {
    bool found = false;
    for (std::size_t j = 0; j < msg.names.size(); ++j) {
      if (msg.names[j] == configured_names[i]) {
        s.thrust[i] = msg.thrust[j];
        found = true;
      }
    }
    if (!found) {
      s.thrust.clear();
      return s;
    }
  }
  return s;
}

void fillOdometry(const NavState& state, const std::string& world_frame,
                  const std::string& base_frame, nav_msgs::Odometry* msg) {
  const frames::EnuOdometry o = frames::toEnu(state);
  msg->header.stamp.fromSec(o.stamp);
  msg->header.frame_id = world_frame;
  msg->child_frame_id = base_frame;
  msg->pose.pose.position.x = o.position_enu.x();
  msg->pose.pose.position.y = o.position_enu.y();
  msg->pose.pose.position.z = o.position_enu.z();
  msg->pose.pose.orientation.w = o.orientation_enu_flu.w();
  msg->pose.pose.orientation.x = o.orientation_enu_flu.x();
  msg->pose.pose.orientation.y = o.orientation_enu_flu.y();
  msg->pose.pose.orientation.z = o.orientation_enu_flu.z();
  msg->twist.twist.linear.x = o.linear_velocity_flu.x();
  msg->twist.twist.linear.y = o.linear_velocity_flu.y();
  msg->twist.twist.linear.z = o.linear_velocity_flu.z();
  msg->twist.twist.angular.x = o.angular_velocity_flu.x();
  msg->twist.twist.angular.y = o.angular_velocity_flu.y();
  msg->twist.twist.angular.z = o.angular_velocity_flu.z();
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) {
      msg->pose.covariance[6 * r + c] = o.pose_covariance(r, c);
      msg->twist.covariance[6 * r + c] = o.twist_covariance(r, c);
    }
  }
}

}  // namespace ros_conversions
}  // namespace asv_estimation
