// Loads GroundTruthTfBroadcaster into a nodelet manager (ground_truth_tf.test), feeds it
// odometry with known poses (and a NaN one and a repeated stamp), and checks TF map -> base_link.
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <cmath>
#include <limits>

namespace {

nav_msgs::Odometry poseAt(const ros::Time& stamp, double x, double y, double yaw) {
  nav_msgs::Odometry m;
  m.header.stamp = stamp;
  m.header.frame_id = "map";
  m.child_frame_id = "base_link";
  m.pose.pose.position.x = x;
  m.pose.pose.position.y = y;
  m.pose.pose.position.z = 0.1;
  m.pose.pose.orientation.w = std::cos(yaw / 2.0);
  m.pose.pose.orientation.z = std::sin(yaw / 2.0);
  return m;
}

}  // namespace

TEST(GroundTruthTf, OdometryBecomesMapToBaseLink) {
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<nav_msgs::Odometry>("/ground_truth/odometry", 100);
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20.0);
  while (pub.getNumSubscribers() == 0 && ros::WallTime::now() < deadline)
    ros::WallDuration(0.05).sleep();
  ASSERT_GT(pub.getNumSubscribers(), 0u) << "the nodelet never subscribed";

  const ros::Time t0 = ros::Time::now();
  ros::Time probe;
  for (int i = 0; i < 40; ++i) {
    const ros::Time stamp = t0 + ros::Duration(0.05 * i);
    pub.publish(poseAt(stamp, 1.0 + 0.1 * i, -2.0, 0.05 * i));
    if (i == 20) {
      probe = stamp;
      // Bad input the broadcaster must drop: a repeated stamp with another pose, and NaN.
      pub.publish(poseAt(stamp, 100.0, 100.0, 1.0));
      pub.publish(
          poseAt(stamp + ros::Duration(0.01), std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0));
    }
    ros::WallDuration(0.02).sleep();
  }
  geometry_msgs::TransformStamped t;
  ASSERT_TRUE(buffer.canTransform("map", "base_link", probe, ros::Duration(5.0)));
  t = buffer.lookupTransform("map", "base_link", probe);
  EXPECT_NEAR(t.transform.translation.x, 1.0 + 0.1 * 20, 1e-9);
  EXPECT_NEAR(t.transform.translation.y, -2.0, 1e-9);
  EXPECT_NEAR(t.transform.translation.z, 0.1, 1e-9);
  EXPECT_NEAR(2.0 * std::atan2(t.transform.rotation.z, t.transform.rotation.w), 0.05 * 20, 1e-9);
  // Between the probe and the next valid pose, TF interpolates the valid ones (no NaN leaked).
  const ros::Time between = probe + ros::Duration(0.025);
  ASSERT_TRUE(buffer.canTransform("map", "base_link", between, ros::Duration(2.0)));
  t = buffer.lookupTransform("map", "base_link", between);
  EXPECT_NEAR(t.transform.translation.x, 1.0 + 0.1 * 20.5, 1e-6);
  EXPECT_TRUE(std::isfinite(t.transform.translation.y));
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_ground_truth_tf");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
