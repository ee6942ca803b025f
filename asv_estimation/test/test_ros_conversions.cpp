// Message conversions of the ROS wrappers (no master needed).
#include "../src/ros/ros_conversions.h"
#include "asv_estimation/ic_filter.h"
#include "asv_estimation/mb3d_filter.h"
#include "asv_estimation/so3.h"

#include <gtest/gtest.h>

namespace asv_estimation {
namespace {

TEST(RosConversions, ThrustIsReorderedByNameAndIncompleteCommandsAreInvalid) {
  asv_msgs::ThrusterCommand msg;
  msg.header.stamp.fromSec(12.5);
  msg.names = {"starboard", "port"};
  msg.thrust = {10.0, 30.0};
  const std::vector<std::string> configured = {"port", "starboard"};
  ThrustSample s = ros_conversions::thrustFromMsg(msg, configured);
  ASSERT_EQ(s.thrust.size(), 2u);
  EXPECT_DOUBLE_EQ(s.thrust[0], 30.0);
  EXPECT_DOUBLE_EQ(s.thrust[1], 10.0);
  EXPECT_DOUBLE_EQ(s.stamp, 12.5);
  msg.names = {"starboard", "bow"};  // unknown name
  EXPECT_TRUE(ros_conversions::thrustFromMsg(msg, configured).thrust.empty());
  // The core counts the empty vector as invalid.
  Mb3dFilter filter{Mb3dParams()};
  EXPECT_FALSE(filter.addThrust(ros_conversions::thrustFromMsg(msg, configured)));
  EXPECT_EQ(filter.counters(Sensor::kThrusters).rejected_invalid, 1u);
}

TEST(RosConversions, GpsFixToNedWithCovarianceAndNoFixFlag) {
  GeodeticConverter local(GeodeticConverter::Frame::kLocalEnu, GeodeticDatum());
  sensor_msgs::NavSatFix msg;
  msg.header.stamp.fromSec(3.0);
  msg.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  msg.latitude = GeodeticDatum().latitude_deg;
  msg.longitude = GeodeticDatum().longitude_deg;
  msg.altitude = GeodeticDatum().height_m + 2.0;                            // 2 m up
  msg.position_covariance = {4.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 9.0};  // E, N, U
  msg.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
  GpsSample s = ros_conversions::gpsFromMsg(msg, local);
  EXPECT_TRUE(s.has_fix);
  EXPECT_LT((s.antenna_position_ned - Eigen::Vector3d(0.0, 0.0, -2.0)).norm(), 1e-6);
  EXPECT_DOUBLE_EQ(s.covariance_ned(0, 0), 1.0);  // north
  EXPECT_DOUBLE_EQ(s.covariance_ned(1, 1), 4.0);  // east
  EXPECT_DOUBLE_EQ(s.covariance_ned(2, 2), 9.0);  // down
  msg.status.status = sensor_msgs::NavSatStatus::STATUS_NO_FIX;
  EXPECT_FALSE(ros_conversions::gpsFromMsg(msg, local).has_fix);
  msg.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  msg.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN;
  IcFilter filter{IcParams()};
  EXPECT_FALSE(filter.addGps(ros_conversions::gpsFromMsg(msg, local)));  // covariance 0
  msg.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
  msg.latitude = std::nan("");
  EXPECT_FALSE(filter.addGps(ros_conversions::gpsFromMsg(msg, local)));
  EXPECT_EQ(filter.counters(Sensor::kGps).rejected_invalid, 2u);
}

TEST(RosConversions, CompassMountDeclinationAndGridConvergence) {
  asv_msgs::CompassHeading msg;
  msg.heading = 0.5;
  msg.true_north = false;
  // Mounted 0.1 rad to port (CCW): body heading = reading + 0.1; declination 0.03 east adds;
  // grid convergence -0.01 adds.
  const CompassSample s = ros_conversions::compassFromMsg(msg, 0.1, 0.03, -0.01);
  EXPECT_NEAR(s.heading, 0.5 + 0.1 + 0.03 - 0.01, 1e-12);
  msg.true_north = true;
  EXPECT_NEAR(ros_conversions::compassFromMsg(msg, 0.1, 0.03, 0.0).heading, 0.6, 1e-12);
  msg.heading = 3.1;  // wraps into [-pi, pi)
  EXPECT_NEAR(ros_conversions::compassFromMsg(msg, 0.1, 0.0, 0.0).heading, 3.2 - 2.0 * M_PI, 1e-12);
}

TEST(RosConversions, ImuMountedUpsideDownIsRotatedIntoFrd) {
  sensor_msgs::Imu msg;
  msg.linear_acceleration.z = -9.81;  // imu_link z points down
  msg.angular_velocity.z = -0.2;      // so a positive (left) FLU yaw rate reads negative
  const Eigen::Quaterniond upside_down(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  const ImuSample s = ros_conversions::imuFromMsg(msg, upside_down);
  EXPECT_LT((s.specific_force_frd - Eigen::Vector3d(0.0, 0.0, -9.81)).norm(), 1e-12);
  EXPECT_LT((s.angular_velocity_frd - Eigen::Vector3d(0.0, 0.0, -0.2)).norm(), 1e-12);
}

TEST(RosConversions, OdometryIsMapToBaseLinkInEnuFlu) {
  NavState state;
  state.stamp = 7.25;
  state.position_ned = Eigen::Vector3d(1.0, 2.0, 3.0);
  state.orientation_ned_frd = Eigen::Quaterniond(rotationFromEuler(0.0, 0.0, 0.0));  // north
  state.velocity_frd = Eigen::Vector3d(1.0, 0.0, 0.0);
  nav_msgs::Odometry msg;
  ros_conversions::fillOdometry(state, "map", "base_link", &msg);
  EXPECT_EQ(msg.header.frame_id, "map");
  EXPECT_EQ(msg.child_frame_id, "base_link");
  EXPECT_DOUBLE_EQ(msg.header.stamp.toSec(), 7.25);
  EXPECT_DOUBLE_EQ(msg.pose.pose.position.x, 2.0);   // east
  EXPECT_DOUBLE_EQ(msg.pose.pose.position.y, 1.0);   // north
  EXPECT_DOUBLE_EQ(msg.pose.pose.position.z, -3.0);  // up
  // Heading north = ENU yaw +90 deg: q = (cos 45, 0, 0, sin 45).
  EXPECT_NEAR(msg.pose.pose.orientation.w, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(msg.pose.pose.orientation.z, std::sqrt(0.5), 1e-12);
  EXPECT_DOUBLE_EQ(msg.twist.twist.linear.x, 1.0);  // forward, in base_link
}

}  // namespace
}  // namespace asv_estimation
