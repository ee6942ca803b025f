// Message <-> core conversions of the ROS wrappers (frames through asv_estimation/frames.h).
#pragma once

#include "asv_estimation/frames.h"
#include "asv_estimation/geodesy.h"
#include "asv_estimation/types.h"

#include <asv_msgs/CompassHeading.h>
#include <asv_msgs/EstimatorStatus.h>
#include <asv_msgs/ThrusterCommand.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace asv_estimation {
namespace ros_conversions {

/// IMU axes rotated into base_link (R_base_imu from TF), then to FRD. Lever arm not compensated.
ImuSample imuFromMsg(const sensor_msgs::Imu& msg, const Eigen::Quaterniond& q_base_imu);

/// GPS fix in the world frame (NED axes). NO_FIX or an unknown covariance yields a sample the core
/// rejects as invalid (has_fix false or zero covariance). Returns false when the position cannot
/// be converted (then the caller counts it invalid through the core as well).
GpsSample gpsFromMsg(const sensor_msgs::NavSatFix& msg, const GeodeticConverter& converter);

/// Body heading of a compass message: mounting yaw from TF, declination for magnetic headings,
/// grid convergence of the world frame. A reading beyond +-2 pi (or NaN/Inf) gives a NaN heading,
/// which the core rejects as invalid.
CompassSample compassFromMsg(const asv_msgs::CompassHeading& msg, double mount_yaw_flu,
                             double magnetic_declination, double grid_convergence);

/// Thrust in the configured order; an unknown or missing name gives an empty vector (invalid).
ThrustSample thrustFromMsg(const asv_msgs::ThrusterCommand& msg,
                           const std::vector<std::string>& configured_names);

void fillOdometry(const NavState& state, const std::string& world_frame,
                  const std::string& base_frame, nav_msgs::Odometry* msg);

}  // namespace ros_conversions
}  // namespace asv_estimation
