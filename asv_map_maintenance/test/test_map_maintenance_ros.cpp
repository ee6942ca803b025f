// rostest of the node: synthetic sweeps on /laser/sweep with a known prior error must come back
// corrected on icp_odom; the map topics and every service behave as documented.
#include "asv_map_maintenance/map_io.h"
#include "test_scenes.h"

#include <asv_map_maintenance/CorrectPose.h>
#include <asv_map_maintenance/GetBoundedMap.h>
#include <asv_map_maintenance/MapFile.h>
#include <asv_map_maintenance/SetMode.h>
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>

namespace {

sensor_msgs::PointCloud2 toCloud(const std::vector<Eigen::Vector3f>& points,
                                 const std::vector<Eigen::Vector3f>& origins,
                                 const ros::Time& stamp) {
  sensor_msgs::PointCloud2 c;
  c.header.stamp = stamp;
  c.header.frame_id = "map";
  // The assembler's layout: x y z intensity t_offset origin_x origin_y origin_z (float32).
  const char* names[] = {"x",        "y",        "z",        "intensity",
                         "t_offset", "origin_x", "origin_y", "origin_z"};
  for (int i = 0; i < 8; ++i) {
    sensor_msgs::PointField f;
    f.name = names[i];
    f.offset = 4 * i;
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    c.fields.push_back(f);
  }
  c.height = 1;
  c.width = static_cast<uint32_t>(points.size());
  c.point_step = 32;
  c.row_step = c.point_step * c.width;
  c.data.resize(c.row_step);
  for (std::size_t i = 0; i < points.size(); ++i) {
    float v[8] = {points[i].x(), points[i].y(),  points[i].z(),  100.f,
                  0.f,           origins[i].x(), origins[i].y(), origins[i].z()};
    std::memcpy(&c.data[i * 32], v, 32);
  }
  return c;
}

sensor_msgs::PointCloud2 toCloud(const asv_map_maintenance::Sweep& s, const ros::Time& stamp) {
  return toCloud(s.points, s.origins, stamp);
}

Eigen::Isometry3d pose(double yaw, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = t;
  return T;
}

// Sweep taken at `truth`, assembled with the (identity) prior published on TF.
asv_map_maintenance::Sweep sweepAt(const Eigen::Isometry3d& truth, unsigned seed) {
  asv_test::ScanPattern pattern;
  pattern.seed = seed;
  pattern.azimuth_step_rad = 0.0111f + 0.001f * seed;
  pattern.range_noise_m = 0.005f;
  const Eigen::Vector3f o = (truth * Eigen::Vector3d(0, 0, 1.5)).cast<float>();
  auto s = asv_test::castSweep(asv_test::harbourScene(), o, o, pattern, 0.0);
  asv_map_maintenance::transformSweep(truth.inverse(), &s);
  return s;
}

template <typename Pred>
bool waitFor(Pred pred, double timeout_s) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::ok() && ros::WallTime::now() < end) {
    ros::spinOnce();
    if (pred()) return true;
    ros::WallDuration(0.01).sleep();
  }
  return false;
}

}  // namespace

TEST(MapMaintenanceNode, CorrectsPriorAndServesTheMap) {
  ros::NodeHandle nh;
  tf2_ros::StaticTransformBroadcaster tf_pub;
  geometry_msgs::TransformStamped prior;
  prior.header.stamp = ros::Time(0);
  prior.header.frame_id = "map";
  prior.child_frame_id = "base_link";
  prior.transform.rotation.w = 1.0;  // the estimator believes the boat sits at the origin
  tf_pub.sendTransform(prior);

  std::vector<nav_msgs::Odometry> odoms;
  auto odom_sub = nh.subscribe<nav_msgs::Odometry>(
      "icp_odom", 10, [&](const nav_msgs::OdometryConstPtr& m) { odoms.push_back(*m); });
  sensor_msgs::PointCloud2ConstPtr last_map;
  auto map_sub = nh.subscribe<sensor_msgs::PointCloud2>(
      "point_map", 1, [&](const sensor_msgs::PointCloud2ConstPtr& m) { last_map = m; });
  auto sweep_pub = nh.advertise<sensor_msgs::PointCloud2>("laser/sweep", 2);
  ASSERT_TRUE(waitFor([&] { return sweep_pub.getNumSubscribers() > 0; }, 20.0))
      << "node did not subscribe to /laser/sweep";
  // The node's icp_odom must be connected too, or the first corrected pose can be lost under load.
  ASSERT_TRUE(waitFor([&] { return odom_sub.getNumPublishers() > 0; }, 20.0))
      << "node did not advertise icp_odom";

  // First sweep: the boat truly is at the origin -> it becomes the map.
  ros::Time stamp = ros::Time::now();
  sweep_pub.publish(toCloud(sweepAt(Eigen::Isometry3d::Identity(), 1), stamp));
  ASSERT_TRUE(waitFor([&] { return odoms.size() == 1; }, 10.0));
  // Second sweep, 2 s later: the boat is at (0.3, -0.2) m, yaw 0.006 rad while TF says origin
  // (within what the shipped pose_source model lets the prior drift in 2 s: 0.14 m, 2.8 mrad
  // per axis, so consistent at p = 0.999).
  constexpr double kTrueYawRad = 0.006;
  const Eigen::Isometry3d truth = pose(kTrueYawRad, {0.3, -0.2, 0.0});
  sweep_pub.publish(toCloud(sweepAt(truth, 2), stamp + ros::Duration(2.0)));
  ASSERT_TRUE(waitFor([&] { return odoms.size() == 2; }, 10.0));
  const auto& o = odoms.back();
  EXPECT_EQ(o.header.frame_id, "map");
  EXPECT_EQ(o.child_frame_id, "base_link");
  const Eigen::Vector3d t(o.pose.pose.position.x, o.pose.pose.position.y, o.pose.pose.position.z);
  const double yaw = 2.0 * std::atan2(o.pose.pose.orientation.z, o.pose.pose.orientation.w);
  std::printf("[node] corrected pose error %.4f m, yaw error %.5f rad, sigma_x %.4f m\n",
              (t - truth.translation()).norm(), yaw - kTrueYawRad, std::sqrt(o.pose.covariance[0]));
  EXPECT_LT((t - truth.translation()).norm(), 0.02);
  // The sweep is weighed by its residual RMS (a real sweep's distortion does not average down),
  // so with a noise-only residual of ~8 mm it moves the prior's yaw two thirds of the way
  // (ICP alone is exact here: test_icp_synthetic). The next sweeps' priors carry the rest.
  EXPECT_NEAR(yaw, kTrueYawRad, 0.003);
  EXPECT_GT(o.pose.covariance[0], 0.0);
  EXPECT_LT(o.pose.covariance[0], 1e-3);
  // A duplicate stamp is refused: no third odometry.
  sweep_pub.publish(toCloud(sweepAt(truth, 3), stamp + ros::Duration(2.0)));
  ros::WallDuration(1.0).sleep();
  ros::spinOnce();
  EXPECT_EQ(odoms.size(), 2u);

  // The full map reached the subscriber, with P(dynamic) as a field.
  ASSERT_TRUE(waitFor([&] { return last_map != nullptr && last_map->width > 1000; }, 5.0));
  bool has_p = false;
  for (const auto& f : last_map->fields) has_p |= f.name == "p_dynamic";
  EXPECT_TRUE(has_p);

  const std::string ns = "/map_maintenance/";
  std_srvs::Trigger trig;
  ASSERT_TRUE(ros::service::call(ns + "get_mode", trig));
  EXPECT_EQ(trig.response.message, "mapping");
  asv_map_maintenance::SetMode set_mode;
  set_mode.request.mode = "slam";
  ASSERT_TRUE(ros::service::call(ns + "set_mode", set_mode));
  EXPECT_FALSE(set_mode.response.success);
  set_mode.request.mode = "localization";
  ASSERT_TRUE(ros::service::call(ns + "set_mode", set_mode));
  EXPECT_TRUE(set_mode.response.success);
  ASSERT_TRUE(ros::service::call(ns + "get_mode", trig));
  EXPECT_EQ(trig.response.message, "localization");

  asv_map_maintenance::GetBoundedMap bounded;
  bounded.request.center.x = 10.0;
  bounded.request.center.y = 5.0;
  bounded.request.radius_m = 4.0;
  ASSERT_TRUE(ros::service::call(ns + "get_bounded_map", bounded));
  ASSERT_TRUE(bounded.response.success) << bounded.response.message;
  ASSERT_GT(bounded.response.map.width, 100u);
  for (uint32_t i = 0; i < bounded.response.map.width; ++i) {
    float xyz[3];
    std::memcpy(xyz, &bounded.response.map.data[i * bounded.response.map.point_step], 12);
    ASSERT_LE(std::hypot(std::hypot(xyz[0] - 10.f, xyz[1] - 5.f), xyz[2]), 4.0f + 1e-4f);
  }
  bounded.request.radius_m = -1.0;
  ASSERT_TRUE(ros::service::call(ns + "get_bounded_map", bounded));
  EXPECT_FALSE(bounded.response.success);

  const std::string path =
      "/tmp/asv_map_maintenance_rostest_" + std::to_string(::getpid()) + ".pcd";
  asv_map_maintenance::MapFile file;
  file.request.path = path;
  ASSERT_TRUE(ros::service::call(ns + "save_map", file));
  ASSERT_TRUE(file.response.success) << file.response.message;
  EXPECT_TRUE(std::ifstream(path).good());
  EXPECT_TRUE(std::ifstream(path.substr(0, path.size() - 4) + "_static.pcd").good());
  // A truncated copy is refused with a clear message; the map stays.
  std::string data;
  {
    std::ifstream in(path, std::ios::binary);
    data.assign((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  const std::string bad = path + ".truncated.pcd";
  std::ofstream(bad, std::ios::binary) << data.substr(0, data.size() / 2);
  file.request.path = bad;
  ASSERT_TRUE(ros::service::call(ns + "load_map", file));
  EXPECT_FALSE(file.response.success);
  EXPECT_NE(file.response.message.find("truncated"), std::string::npos) << file.response.message;
  file.request.path = path;
  ASSERT_TRUE(ros::service::call(ns + "load_map", file));
  EXPECT_TRUE(file.response.success) << file.response.message;

  asv_map_maintenance::CorrectPose correct;
  correct.request.pose.header.frame_id = "odom";
  ASSERT_TRUE(ros::service::call(ns + "correct_pose", correct));
  EXPECT_FALSE(correct.response.success);
  correct.request.pose.header.frame_id = "map";
  correct.request.pose.header.stamp = stamp;
  correct.request.pose.pose.orientation.w = 1.0;
  ASSERT_TRUE(ros::service::call(ns + "correct_pose", correct));
  EXPECT_TRUE(correct.response.success) << correct.response.message;

  ASSERT_TRUE(ros::service::call(ns + "reset", trig));
  EXPECT_TRUE(trig.response.success);
  bounded.request.radius_m = 4.0;
  ASSERT_TRUE(ros::service::call(ns + "get_bounded_map", bounded));
  EXPECT_EQ(bounded.response.map.width, 0u);  // empty after reset

  // Rays without return on laser/sweep_no_return, paired by stamp: a boat with open water behind
  // it leaves; only the rays can see its map points through (no reading lies behind them).
  set_mode.request.mode = "mapping";
  ASSERT_TRUE(ros::service::call(ns + "set_mode", set_mode));
  auto rays_pub = nh.advertise<sensor_msgs::PointCloud2>("laser/sweep_no_return", 2);
  ASSERT_TRUE(waitFor([&] { return rays_pub.getNumSubscribers() > 0; }, 20.0))
      << "node did not subscribe to laser/sweep_no_return";
  asv_test::Scene water = asv_test::harbourScene();
  water.has_ground = false;
  asv_test::Scene with_boat = water;
  const asv_test::Box boat{{0.f, 12.f, 0.f}, {2.f, 15.f, 1.2f}};
  with_boat.boxes.push_back(boat);
  asv_test::ScanPattern pattern;
  pattern.keep_misses = true;
  const Eigen::Vector3f origin(0.f, 4.f, 1.5f);  // prior on TF: identity, the truth here
  const auto before = asv_test::castSweep(with_boat, origin, origin, pattern, 0.0);
  const auto after = asv_test::castSweep(water, origin, origin, pattern, 0.0);
  ASSERT_GT(after.no_return_ends.size(), 1000u);
  last_map.reset();
  odoms.clear();
  sweep_pub.publish(toCloud(before, stamp + ros::Duration(10.0)));
  ASSERT_TRUE(waitFor([&] { return odoms.size() == 1; }, 10.0));
  // The persistence rule (dynamic.rule) calls a point seen once gone after about four clear
  // misses: eight sweeps of open water where the boat was.
  constexpr int kAfterSweeps = 8;
  ros::Time last_stamp;
  for (int k = 0; k < kAfterSweeps; ++k) {
    last_stamp = stamp + ros::Duration(12.0 + 2.0 * k);
    rays_pub.publish(toCloud(after.no_return_ends, after.no_return_origins, last_stamp));
    sweep_pub.publish(toCloud(after, last_stamp));
    ASSERT_TRUE(waitFor([&] { return odoms.size() == 2u + k; }, 10.0)) << k;
  }
  ASSERT_TRUE(
      waitFor([&] { return last_map != nullptr && last_map->header.stamp == last_stamp; }, 5.0));
  std::size_t boat_points = 0, seen_through = 0;
  int p_offset = -1;
  for (const auto& f : last_map->fields)
    if (f.name == "p_dynamic") p_offset = static_cast<int>(f.offset);
  ASSERT_GE(p_offset, 0);
  for (uint32_t i = 0; i < last_map->width; ++i) {
    float xyz[3], p_dynamic = 0.f;
    const std::uint8_t* point = &last_map->data[i * last_map->point_step];
    std::memcpy(xyz, point, 12);
    std::memcpy(&p_dynamic, point + p_offset, 4);
    const Eigen::Vector3f q(xyz[0], xyz[1], xyz[2]);
    if (!((q.array() >= boat.min.array() - 0.05f).all() &&
          (q.array() <= boat.max.array() + 0.05f).all()))
      continue;
    ++boat_points;
    seen_through += p_dynamic > 0.5f ? 1 : 0;  // seen through: above the prior
  }
  std::printf("[node] boat points %zu, %zu seen through by the rays without return\n", boat_points,
              seen_through);
  ASSERT_GT(boat_points, 50u);
  EXPECT_GE(seen_through, boat_points * 8 / 10);

  for (const std::string& f : {path, bad, path.substr(0, path.size() - 4) + "_static.pcd",
                               path.substr(0, path.size() - 4) + "_dynamic.pcd"}) {
    std::remove(f.c_str());
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_map_maintenance_ros");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
