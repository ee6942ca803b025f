// Plays a simulated bag through rosbag play and checks topics, rates (from the header stamps,
// within 10% of docs/conventions.md), frame_ids and the /tf_static mountings.
#include <asv_msgs/CompassHeading.h>
#include <asv_msgs/EncoderAngle.h>
#include <asv_msgs/ThrusterCommand.h>
#include <geometry_msgs/PointStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/NavSatFix.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace {

struct TopicLog {
  std::vector<double> stamps;
  std::set<std::string> frames;
  std::set<std::string> child_frames;
};

std::mutex g_mutex;
std::map<std::string, TopicLog> g_logs;
std::vector<geometry_msgs::TransformStamped> g_static;
ros::WallTime g_last_message;

template <typename M>
void record(const std::string& topic, const M& msg, const std::string& child = "") {
  std::lock_guard<std::mutex> lock(g_mutex);
  TopicLog& log = g_logs[topic];
  log.stamps.push_back(msg.header.stamp.toSec());
  log.frames.insert(msg.header.frame_id);
  if (!child.empty()) log.child_frames.insert(child);
  g_last_message = ros::WallTime::now();
}

double medianRate(std::vector<double> stamps) {
  std::sort(stamps.begin(), stamps.end());
  std::vector<double> intervals;
  for (std::size_t i = 1; i < stamps.size(); ++i) intervals.push_back(stamps[i] - stamps[i - 1]);
  if (intervals.empty()) return 0.0;
  std::nth_element(intervals.begin(), intervals.begin() + intervals.size() / 2, intervals.end());
  return 1.0 / intervals[intervals.size() / 2];
}

template <typename M>
ros::Subscriber subscribe(
    ros::NodeHandle& nh, const std::string& topic, uint32_t queue,
    const boost::function<void(const boost::shared_ptr<const M>&)>& callback) {
  return nh.subscribe<M>(topic, queue, callback);
}

}  // namespace

TEST(BagPlayback, TopicsRatesFramesAndStaticTransforms) {
  ros::NodeHandle nh;
  std::vector<ros::Subscriber> subs;
  subs.push_back(
      subscribe<sensor_msgs::Imu>(nh, "/imu/data", 1000, [](const sensor_msgs::Imu::ConstPtr& m) {
        record("/imu/data", *m);
        EXPECT_EQ(m->orientation_covariance[0], -1.0);
      }));
  subs.push_back(subscribe<sensor_msgs::NavSatFix>(nh, "/gps/fix", 100,
                                                   [](const sensor_msgs::NavSatFix::ConstPtr& m) {
                                                     record("/gps/fix", *m);
                                                     EXPECT_NEAR(m->latitude, 47.32023, 0.01);
                                                   }));
  subs.push_back(subscribe<asv_msgs::CompassHeading>(
      nh, "/compass/heading", 100,
      [](const asv_msgs::CompassHeading::ConstPtr& m) { record("/compass/heading", *m); }));
  subs.push_back(subscribe<asv_msgs::ThrusterCommand>(
      nh, "/thrusters/command", 100, [](const asv_msgs::ThrusterCommand::ConstPtr& m) {
        record("/thrusters/command", *m);
        EXPECT_EQ(m->names.size(), 2u);
      }));
  subs.push_back(subscribe<nav_msgs::Odometry>(
      nh, "/ground_truth/odometry", 1000, [](const nav_msgs::Odometry::ConstPtr& m) {
        record("/ground_truth/odometry", *m, m->child_frame_id);
      }));
  subs.push_back(subscribe<geometry_msgs::PointStamped>(
      nh, "/ground_truth/prism", 100,
      [](const geometry_msgs::PointStamped::ConstPtr& m) { record("/ground_truth/prism", *m); }));
  subs.push_back(subscribe<sensor_msgs::LaserScan>(
      nh, "/laser/scan", 200, [](const sensor_msgs::LaserScan::ConstPtr& m) {
        record("/laser/scan", *m);
        EXPECT_EQ(m->ranges.size(), 1081u);
        EXPECT_EQ(m->intensities.size(), 1081u);
        EXPECT_NEAR(m->time_increment, 1.0 / (40.0 * 1440.0), 1e-9);
      }));
  subs.push_back(subscribe<asv_msgs::EncoderAngle>(
      nh, "/laser/encoder", 500,
      [](const asv_msgs::EncoderAngle::ConstPtr& m) { record("/laser/encoder", *m); }));
  subs.push_back(subscribe<tf2_msgs::TFMessage>(nh, "/tf_static", 10,
                                                [](const tf2_msgs::TFMessage::ConstPtr& m) {
                                                  std::lock_guard<std::mutex> lock(g_mutex);
                                                  g_static = m->transforms;
                                                }));

  // Wait for the playback to start and then to go quiet for 2 s (a 20 s bag at 4x: ~5 s).
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(45.0);
  ros::AsyncSpinner spinner(2);
  spinner.start();
  while (ros::WallTime::now() < deadline) {
    ros::WallDuration(0.2).sleep();
    std::lock_guard<std::mutex> lock(g_mutex);
    if (!g_last_message.isZero() && (ros::WallTime::now() - g_last_message).toSec() > 2.0) break;
  }
  spinner.stop();

  const std::map<std::string, std::pair<double, std::string>> expected = {
      {"/imu/data", {100.0, "imu_link"}},
      {"/gps/fix", {5.0, "gps_antenna"}},
      {"/compass/heading", {10.0, "compass_link"}},
      {"/thrusters/command", {10.0, "base_link"}},
      {"/ground_truth/odometry", {100.0, "map"}},
      {"/ground_truth/prism", {10.0, "map"}},
      {"/laser/scan", {40.0, "laser"}},
      {"/laser/encoder", {100.0, "laser_mount"}}};
  std::lock_guard<std::mutex> lock(g_mutex);
  for (const auto& e : expected) {
    SCOPED_TRACE(e.first);
    const TopicLog& log = g_logs[e.first];
    ASSERT_GT(log.stamps.size(), 10u);
    const double rate = medianRate(log.stamps);
    std::printf("%s: %zu messages, %.2f Hz (expected %.1f)\n", e.first.c_str(), log.stamps.size(),
                rate, e.second.first);
    EXPECT_NEAR(rate, e.second.first, 0.1 * e.second.first);
    ASSERT_EQ(log.frames.size(), 1u);
    EXPECT_EQ(*log.frames.begin(), e.second.second);
  }
  EXPECT_EQ(g_logs["/ground_truth/odometry"].child_frames, std::set<std::string>{"base_link"});

  std::map<std::string, geometry_msgs::TransformStamped> mounts;
  for (const auto& t : g_static) {
    EXPECT_EQ(t.header.frame_id, t.child_frame_id == "laser_zero" ? "laser_mount" : "base_link");
    mounts[t.child_frame_id] = t;
  }
  // The laser's optical frame on the nodding part (laser at encoder angle 0), 5 cm above the axis.
  ASSERT_EQ(mounts.count("laser_zero"), 1u);
  EXPECT_NEAR(mounts["laser_zero"].transform.translation.z, 0.05, 1e-9);
  for (const char* frame : {"imu_link", "gps_antenna", "compass_link", "prism", "laser_mount"}) {
    EXPECT_EQ(mounts.count(frame), 1u) << frame;
  }
  ASSERT_EQ(mounts.count("prism"), 1u);
  EXPECT_NEAR(mounts["prism"].transform.translation.z, 1.16, 1e-9);  // paper: 1.16 m above the CoG
  EXPECT_NEAR(mounts["prism"].transform.translation.x, 0.0, 1e-9);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_bag_playback");
  return RUN_ALL_TESTS();
}
