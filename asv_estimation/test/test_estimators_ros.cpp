// rostest: the three nodelets in one manager, fed with synthetic messages of a boat at rest at a
// known position and heading; checks every /<filter>/odometry: published, finite, in map ->
// base_link, at the GPS position (less the antenna lever arm) and the compass heading.
#include "asv_estimation/geodesy.h"

#include <asv_msgs/CompassHeading.h>
#include <asv_msgs/EstimatorStatus.h>
#include <asv_msgs/ThrusterCommand.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <mutex>

namespace {

constexpr double kHeading = 30.0 * M_PI / 180.0;  // [rad] clockwise from north
constexpr double kCompassMountYaw = 0.1;          // [rad] CCW, compass_link in base_link
constexpr double kLat = 47.32023 + 1e-4, kLon = 8.553017 + 1e-4;
constexpr double kAntennaHeight = 406.0 + 0.5;  // CoG on the datum, antenna 0.5 m above

geometry_msgs::TransformStamped mount(const std::string& child, double x, double y, double z,
                                      double roll, double yaw) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = ros::Time::now();
  t.header.frame_id = "base_link";
  t.child_frame_id = child;
  t.transform.translation.x = x;
  t.transform.translation.y = y;
  t.transform.translation.z = z;
  tf2::Quaternion q;
  q.setRPY(roll, 0.0, yaw);
  t.transform.rotation.x = q.x();
  t.transform.rotation.y = q.y();
  t.transform.rotation.z = q.z();
  t.transform.rotation.w = q.w();
  return t;
}

struct Listener {
  std::mutex mutex;
  std::map<std::string, nav_msgs::Odometry> last;
  std::map<std::string, int> count;
  std::map<std::string, bool> initialized;
  std::map<std::string, asv_msgs::EstimatorStatus> status;
  std::map<std::string, int> diagnostics;  // /diagnostics entries per estimator
};

TEST(Estimators, AllThreePublishOdometryInRep103Frames) {
  ros::NodeHandle nh;
  Listener listener;
  std::vector<ros::Subscriber> subs;
  for (const std::string name : {"ic", "mb3d", "mbcf"}) {
    subs.push_back(nh.subscribe<nav_msgs::Odometry>(
        "/" + name + "/odometry", 10, [&listener, name](const nav_msgs::OdometryConstPtr& m) {
          std::lock_guard<std::mutex> lock(listener.mutex);
          listener.last[name] = *m;
          ++listener.count[name];
        }));
    subs.push_back(nh.subscribe<asv_msgs::EstimatorStatus>(
        "/" + name + "/status", 10, [&listener, name](const asv_msgs::EstimatorStatusConstPtr& m) {
          std::lock_guard<std::mutex> lock(listener.mutex);
          listener.initialized[name] = m->initialized;
          listener.status[name] = *m;
        }));
  }
  subs.push_back(nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 50, [&listener](const diagnostic_msgs::DiagnosticArrayConstPtr& m) {
        std::lock_guard<std::mutex> lock(listener.mutex);
        for (const auto& s : m->status)
          for (const std::string name : {"ic", "mb3d", "mbcf"})
            if (s.name.find(name + " estimator") != std::string::npos) ++listener.diagnostics[name];
      }));
  const ros::WallTime listening_from = ros::WallTime::now();
  ros::Publisher imu_pub = nh.advertise<sensor_msgs::Imu>("/imu/data", 100);
  ros::Publisher gps_pub = nh.advertise<sensor_msgs::NavSatFix>("/gps/fix", 10);
  ros::Publisher compass_pub = nh.advertise<asv_msgs::CompassHeading>("/compass/heading", 10);
  ros::Publisher thrust_pub = nh.advertise<asv_msgs::ThrusterCommand>("/thrusters/command", 10);
  ros::Publisher map_fix_pub = nh.advertise<nav_msgs::Odometry>("/map_fix", 10);
  asv_estimation::GeodeticConverter local(asv_estimation::GeodeticConverter::Frame::kLocalEnu,
                                          asv_estimation::GeodeticDatum());
  Eigen::Vector3d antenna_enu;
  ASSERT_TRUE(local.toWorld(kLat, kLon, kAntennaHeight, &antenna_enu));
  const Eigen::Vector3d cog_enu = antenna_enu - Eigen::Vector3d(0.0, 0.0, 0.5);
  tf2_ros::Buffer tf_buffer;
  tf2_ros::TransformListener tf_listener(tf_buffer);
  tf2_ros::StaticTransformBroadcaster static_tf;
  // The IMU is mounted upside down: a wrapper ignoring TF would start the boat capsized.
  static_tf.sendTransform(std::vector<geometry_msgs::TransformStamped>{
      mount("imu_link", 0.2, 0.0, 0.1, M_PI, 0.0), mount("gps_antenna", 0.0, 0.0, 0.5, 0.0, 0.0),
      mount("compass_link", 0.0, 0.0, 0.3, 0.0, kCompassMountYaw)});
  ros::AsyncSpinner spinner(1);
  spinner.start();
  ros::Duration(1.0).sleep();  // let the nodelets connect

  ros::Rate rate(100.0);
  for (int k = 0; k < 600 && ros::ok(); ++k) {
    const ros::Time now = ros::Time::now();
    sensor_msgs::ImuPtr imu(new sensor_msgs::Imu);
    imu->header.stamp = now;
    imu->header.frame_id = "imu_link";
    imu->orientation_covariance[0] = -1.0;
    imu->linear_acceleration.z = -9.81;  // upside down: +g along base_link z reads -g here
    imu_pub.publish(imu);
    if (k % 10 == 0) {
      asv_msgs::CompassHeadingPtr c(new asv_msgs::CompassHeading);
      c->header.stamp = now;
      c->header.frame_id = "compass_link";
      c->heading = kHeading - kCompassMountYaw;  // the compass x axis points 0.1 rad to port
      c->variance = 1e-4;
      c->true_north = true;
      compass_pub.publish(c);
      asv_msgs::ThrusterCommandPtr t(new asv_msgs::ThrusterCommand);
      t->header.stamp = now;
      t->names = {"starboard", "port"};
      t->thrust = {0.0, 0.0};
      thrust_pub.publish(t);
    }
    if (k % 20 == 0) {
      sensor_msgs::NavSatFixPtr fix(new sensor_msgs::NavSatFix);
      fix->header.stamp = now;
      fix->header.frame_id = "gps_antenna";
      fix->status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
      fix->latitude = kLat;
      fix->longitude = kLon;
      fix->altitude = kAntennaHeight;
      fix->position_covariance = {0.04, 0.0, 0.0, 0.0, 0.04, 0.0, 0.0, 0.0, 0.09};
      fix->position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
      gps_pub.publish(fix);
    }
    if (k >= 200 && k % 50 == 0) {
      // A registration of the sweep that ended 0.5 s ago, at the true position in the map frame
      // (estimators.test anchors MB3D's map 0.1 m east, MBCF's to its own estimate).
      nav_msgs::OdometryPtr m(new nav_msgs::Odometry);
      m->header.stamp = now - ros::Duration(0.5);
      m->header.frame_id = "map";
      m->child_frame_id = "base_link";
      m->pose.pose.position.x = cog_enu.x();
      m->pose.pose.position.y = cog_enu.y();
      m->pose.pose.position.z = cog_enu.z();
      m->pose.pose.orientation.w = 1.0;
      for (int i = 0; i < 6; ++i) m->pose.covariance[7 * i] = 0.01;
      map_fix_pub.publish(m);
    }
    rate.sleep();
  }
  ros::Duration(1.5).sleep();  // one more status period

  const double listened_s = (ros::WallTime::now() - listening_from).toSec();
  std::lock_guard<std::mutex> lock(listener.mutex);
  for (const std::string name : {"ic", "mb3d", "mbcf"}) {
    SCOPED_TRACE(name);
    // At output.status_period_s (1 s): every period, not every other one (the updater's own
    // rate limit dropped ~40 %). One period of slack for the start and the end.
    EXPECT_GE(listener.diagnostics[name], static_cast<int>(listened_s) - 1) << listened_s << " s";
    EXPECT_EQ(listener.status[name].divergences, 0u) << listener.status[name].last_divergence;
    ASSERT_GT(listener.count[name], 100) << "odometry of " << name << " not published";
    EXPECT_TRUE(listener.initialized[name]);
    const nav_msgs::Odometry& o = listener.last[name];
    EXPECT_EQ(o.header.frame_id, "map");
    EXPECT_EQ(o.child_frame_id, "base_link");
    const auto& p = o.pose.pose.position;
    ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    for (double c : o.pose.covariance) ASSERT_TRUE(std::isfinite(c));
    EXPECT_NEAR(p.x, cog_enu.x(), 0.5);  // east
    EXPECT_NEAR(p.y, cog_enu.y(), 0.5);  // north
    EXPECT_NEAR(p.z, cog_enu.z(), 0.5);
    const auto& q = o.pose.pose.orientation;
    double roll, pitch, yaw;
    tf2::Matrix3x3(tf2::Quaternion(q.x, q.y, q.z, q.w)).getRPY(roll, pitch, yaw);
    EXPECT_NEAR(roll, 0.0, 0.05);
    EXPECT_NEAR(pitch, 0.0, 0.05);
    EXPECT_NEAR(yaw, M_PI / 2.0 - kHeading, 0.05);  // ENU yaw, counter-clockwise from east
    EXPECT_NEAR(o.twist.twist.linear.x, 0.0, 0.2);
    EXPECT_GT(o.pose.covariance[0], 0.0);
  }
  // The map fixes reach MB3D and MBCF (8 published, 0.5 s late), never IC (no map-offset state).
  for (const std::string name : {"ic", "mb3d", "mbcf"}) {
    SCOPED_TRACE(name);
    const asv_msgs::SensorStatus* map_fix = nullptr;
    for (const asv_msgs::SensorStatus& s : listener.status[name].sensors)
      if (s.sensor == "map_fix") map_fix = &s;
    if (name == "ic") {
      EXPECT_EQ(map_fix, nullptr) << "IC reports map fixes it cannot fuse";
      continue;
    }
    ASSERT_NE(map_fix, nullptr);
    EXPECT_GE(map_fix->accepted, 6u);
    EXPECT_EQ(map_fix->rejected_invalid + map_fix->rejected_out_of_order, 0u);
  }
  // Only mbcf publishes TF by default (config/mbcf.yaml): map -> base_link at its pose.
  geometry_msgs::TransformStamped t;
  ASSERT_NO_THROW(t = tf_buffer.lookupTransform("map", "base_link", ros::Time(0)));
  EXPECT_NEAR(t.transform.translation.x, listener.last["mbcf"].pose.pose.position.x, 0.05);
  EXPECT_NEAR(t.transform.translation.y, listener.last["mbcf"].pose.pose.position.y, 0.05);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_estimators_ros");
  return RUN_ALL_TESTS();
}
