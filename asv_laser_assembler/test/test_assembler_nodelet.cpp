// rostest (nodelet and node): the assembler fed live (wall-clock stamps) from the analytic scene
// through /laser/scan, /laser/encoder and TF, with a few bad messages slipped in. Checks laziness
// (of the scanner subscriptions, and of the rays without return: assembled only once
// /laser/sweep_no_return has a subscriber, here from the first sweep on), the PointCloud2 layout,
// the geometry, and that /diagnostics counts exactly the bad messages.
// (The full bad-input matrix runs in process on the same pipeline: test_assembler_pipeline.cpp.)
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include <asv_msgs/EncoderAngle.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include "analytic_scene.h"
#include "asv_laser_assembler/geometry_fit.h"
#include "stamped_transform.h"

namespace asv_laser_assembler {
namespace {

geometry_msgs::TransformStamped transform(const ros::Time& stamp, const std::string& parent,
                                          const std::string& child, const Eigen::Vector3d& p,
                                          const Eigen::Quaterniond& q) {
  return test::stampedTransform(stamp, parent, child, p, q);
}

TEST(AssemblerNodelet, PublishesMotionCompensatedSweepsOnlyWhenSubscribed) {
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  test::Simulator sim;
  sim.range_noise = 0.01;
  sim.motion.nod_period = 2.0;  // reversals 0.5 s, 1.5 s, 2.5 s after the start

  std::mutex diagnostics_mutex;
  diagnostic_msgs::DiagnosticStatus last_status;
  bool have_status = false;
  int worst_level = -1;  // over the run: WARN (bad messages, start-up losses) while active
  ros::Subscriber diagnostics_sub = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 10, [&](const diagnostic_msgs::DiagnosticArrayConstPtr& a) {
        std::lock_guard<std::mutex> lock(diagnostics_mutex);
        for (const diagnostic_msgs::DiagnosticStatus& s : a->status) {
          if (s.name.find("laser assembler") != std::string::npos) {
            last_status = s;
            have_status = true;
            worst_level = std::max(worst_level, static_cast<int>(s.level));
          }
        }
      });
  ros::Publisher scan_pub = nh.advertise<sensor_msgs::LaserScan>("/laser/scan", 50);
  ros::Publisher encoder_pub = nh.advertise<asv_msgs::EncoderAngle>("/laser/encoder", 200);
  tf2_ros::StaticTransformBroadcaster static_tf;
  tf2_ros::TransformBroadcaster tf;
  static_tf.sendTransform(transform(ros::Time::now(), "base_link", "laser_mount",
                                    sim.calibration.base_to_mount.translation(),
                                    Eigen::Quaterniond(sim.calibration.base_to_mount.linear())));

  // Lazy: the nodelet is up (its /laser/sweep is advertised) but does not listen to the scanner.
  const ros::WallTime wait_until = ros::WallTime::now() + ros::WallDuration(15.0);
  while (ros::master::check() && ros::WallTime::now() < wait_until) {
    ros::master::V_TopicInfo topics;
    ros::master::getTopics(topics);
    bool advertised = false;
    for (const auto& t : topics) advertised = advertised || t.name == "/laser/sweep";
    if (advertised) break;
    ros::WallDuration(0.05).sleep();
  }
  ros::WallDuration(0.3).sleep();
  EXPECT_EQ(scan_pub.getNumSubscribers(), 0u);
  EXPECT_EQ(encoder_pub.getNumSubscribers(), 0u);

  std::mutex mutex;
  std::vector<sensor_msgs::PointCloud2ConstPtr> clouds;
  ros::Subscriber sweep_sub = nh.subscribe<sensor_msgs::PointCloud2>(
      "/laser/sweep", 10, [&](const sensor_msgs::PointCloud2ConstPtr& c) {
        std::lock_guard<std::mutex> lock(mutex);
        clouds.push_back(c);
      });
  const ros::WallTime connect_until = ros::WallTime::now() + ros::WallDuration(10.0);
  while ((scan_pub.getNumSubscribers() == 0 || encoder_pub.getNumSubscribers() == 0) &&
         ros::WallTime::now() < connect_until) {
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_EQ(scan_pub.getNumSubscribers(), 1u);
  ASSERT_EQ(encoder_pub.getNumSubscribers(), 1u);

  // The rays without return are subscribed to once the first sweep is out: until then the
  // nodelet must not assemble them (counted in beams_no_return), and that sweep gets none.
  std::vector<sensor_msgs::PointCloud2ConstPtr> ray_clouds;
  ros::Subscriber rays_sub;
  std::size_t infinite_beams_after_first_sweep = 0;  // of the good scans from 0.5 s on

  // Live feed: the scene's time t runs with the ROS clock from `start`.
  const ros::Time start = ros::Time::now();
  const double duration = 3.2;  // [s]
  int next_sample = -5;         // 100 Hz encoder and TF, from t = -0.05 s
  int next_scan = 0;            // 40 Hz
  ros::Rate rate(1000.0);
  double now = -1.0;
  while (ros::ok() && now < duration + 0.4) {
    now = (ros::Time::now() - start).toSec();
    if (!rays_sub) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!clouds.empty()) {
        rays_sub = nh.subscribe<sensor_msgs::PointCloud2>(
            "/laser/sweep_no_return", 10, [&](const sensor_msgs::PointCloud2ConstPtr& c) {
              std::lock_guard<std::mutex> lock(mutex);
              ray_clouds.push_back(c);
            });
      }
    }
    // TF and encoder go out up to 50 ms ahead of the clock, each scan once its last beam is past.
    while (next_sample * 0.01 <= now + 0.05 && next_sample * 0.01 <= duration + 0.3) {
      const double t = next_sample * 0.01;
      const ros::Time stamp = start + ros::Duration(t);
      tf.sendTransform(
          transform(stamp, "map", "base_link", sim.motion.position(t), sim.motion.attitude(t)));
      asv_msgs::EncoderAngle enc;
      const double te = t + sim.calibration.encoder_time_offset;
      enc.header.stamp = start + ros::Duration(te);
      enc.header.frame_id = "laser_mount";
      enc.angle = sim.encoderReading(te);
      encoder_pub.publish(enc);
      ++next_sample;
    }
    const double scan_t = next_scan * sim.scan_period;
    if (scan_t + 0.02 <= now && scan_t < duration) {
      const test::SimulatedScan s = sim.scan(scan_t);
      if (next_scan == 20 || next_scan == 40 || next_scan == 60) {
        // Bad messages between the good ones (stamps in between, so nothing good is displaced):
        // a NaN angle_max, wrong-sized intensities, a scan stamped two hours ahead, and a NaN
        // encoder angle. The good scans around them must still assemble as before.
        sensor_msgs::LaserScanPtr bad(new sensor_msgs::LaserScan);
        bad->header.stamp = start + ros::Duration(scan_t - 0.5 * sim.scan_period);
        bad->header.frame_id = "laser";
        bad->angle_min = sim.angle_min;
        bad->angle_increment = sim.angle_increment;
        bad->angle_max = sim.angle_min + (sim.num_beams - 1) * sim.angle_increment;
        bad->time_increment = sim.time_increment;
        bad->scan_time = sim.scan_period;
        bad->range_min = 0.02;
        bad->range_max = 60.0;
        bad->ranges = s.ranges;
        bad->intensities = s.intensities;
        if (next_scan == 20) bad->angle_max = NAN;
        if (next_scan == 40) bad->intensities.resize(10);
        if (next_scan == 60) bad->header.stamp += ros::Duration(7200.0);
        scan_pub.publish(bad);
        asv_msgs::EncoderAngle enc;
        enc.header.stamp = start + ros::Duration(scan_t - 0.005);
        enc.header.frame_id = "laser_mount";
        enc.angle = NAN;
        if (next_scan == 20) encoder_pub.publish(enc);
      }
      sensor_msgs::LaserScanPtr scan(new sensor_msgs::LaserScan);
      scan->header.stamp = start + ros::Duration(scan_t);
      scan->header.frame_id = "laser";
      scan->angle_min = sim.angle_min;
      scan->angle_increment = sim.angle_increment;
      scan->angle_max = sim.angle_min + (sim.num_beams - 1) * sim.angle_increment;
      scan->time_increment = sim.time_increment;
      scan->scan_time = sim.scan_period;
      scan->range_min = 0.02;
      scan->range_max = 60.0;
      scan->ranges = s.ranges;
      scan->intensities = s.intensities;
      scan_pub.publish(scan);
      if (scan_t >= 0.5) {
        infinite_beams_after_first_sweep += static_cast<std::size_t>(
            std::count(s.ranges.begin(), s.ranges.end(), std::numeric_limits<float>::infinity()));
      }
      ++next_scan;
    }
    rate.sleep();
  }
  ros::WallDuration(0.5).sleep();
  sweep_sub.shutdown();
  rays_sub.shutdown();
  // Lazy the other way too: without subscribers the nodelet lets go of the scanner topics.
  const ros::WallTime release_until = ros::WallTime::now() + ros::WallDuration(10.0);
  // (Both: each publisher learns of its own disconnection, one after the other.)
  while ((scan_pub.getNumSubscribers() > 0 || encoder_pub.getNumSubscribers() > 0) &&
         ros::WallTime::now() < release_until) {
    ros::WallDuration(0.01).sleep();
  }
  EXPECT_EQ(scan_pub.getNumSubscribers(), 0u);
  EXPECT_EQ(encoder_pub.getNumSubscribers(), 0u);

  // /diagnostics (every ros.diagnostics_period = 1 s) counts exactly the bad messages.
  const ros::WallTime diagnostics_until = ros::WallTime::now() + ros::WallDuration(1.5);
  while (ros::WallTime::now() < diagnostics_until) ros::WallDuration(0.05).sleep();
  std::uint64_t rays_assembled = 0;
  {
    std::lock_guard<std::mutex> lock(diagnostics_mutex);
    ASSERT_TRUE(have_status);
    const auto value = [&](const std::string& key) {
      for (const diagnostic_msgs::KeyValue& kv : last_status.values) {
        if (kv.key == key) return kv.value;
      }
      return std::string("missing");
    };
    EXPECT_EQ(value("scans_rejected_angles"), "1");
    EXPECT_EQ(value("scans_rejected_intensity_size"), "1");
    EXPECT_EQ(value("scans_rejected_future"), "1");
    EXPECT_EQ(value("encoder_samples_rejected"), "1");
    EXPECT_EQ(value("scans_rejected_stamp"), "0");
    EXPECT_EQ(value("restarts_scan_jump"), "0");
    ASSERT_NE(value("beams_no_return"), "missing");
    rays_assembled = std::stoull(value("beams_no_return"));
    EXPECT_EQ(worst_level, diagnostic_msgs::DiagnosticStatus::WARN);
    std::printf("diagnostics: level %d, %s\n", last_status.level, last_status.message.c_str());
  }

  std::lock_guard<std::mutex> lock(mutex);
  // Reversals at 0.5, 1.5 and 2.5 s close three sweeps; the last one stays open.
  ASSERT_EQ(clouds.size(), 3u);
  const char* names[] = {"x",        "y",        "z",        "intensity",
                         "t_offset", "origin_x", "origin_y", "origin_z"};
  for (std::size_t k = 0; k < clouds.size(); ++k) {
    const sensor_msgs::PointCloud2& c = *clouds[k];
    EXPECT_EQ(c.header.frame_id, "map");
    ASSERT_EQ(c.fields.size(), 8u);
    for (std::size_t i = 0; i < 8; ++i) {
      EXPECT_EQ(c.fields[i].name, names[i]);
      EXPECT_EQ(c.fields[i].offset, 4 * i);
      EXPECT_EQ(c.fields[i].datatype, sensor_msgs::PointField::FLOAT32);
    }
    ASSERT_EQ(c.point_step, 32u);
    ASSERT_EQ(c.data.size(), static_cast<std::size_t>(c.width) * 32u);
    const double expected_start = 0.5 + (static_cast<double>(k) - 1.0);
    if (k > 0) {
      EXPECT_NEAR((c.header.stamp - start).toSec(), expected_start, 0.01);
    }
    // Wall points of the complete strokes: flat within the range noise (no distortion).
    Points3d wall;
    double max_origin_error = 0.0;
    for (uint32_t i = 0; i < c.width; ++i) {
      float v[8];
      std::memcpy(v, &c.data[32 * i], sizeof(v));
      if (v[3] == sim.scene.wall_intensity) wall.emplace_back(v[0], v[1], v[2]);
      const double t = (c.header.stamp - start).toSec() + v[4];
      const Eigen::Vector3d origin(v[5], v[6], v[7]);
      max_origin_error =
          std::max(max_origin_error, (origin - sim.laserPose(t).translation()).norm());
    }
    const PlaneFit fit = fitPlane(wall);
    std::printf("nodelet sweep %zu: %u points, wall RMS %.4f m, max sensor-origin error %.2e m\n",
                k, c.width, fit.rms_distance, max_origin_error);
    EXPECT_LT(max_origin_error, 1e-4);
    if (k > 0) {
      EXPECT_GT(wall.size(), 5000u);
      EXPECT_LT(fit.rms_distance, 0.0095);
    }
  }

  // The rays: none for the first sweep (nobody subscribed yet), those of the second from the
  // subscription on, all of the third; each cloud stamped as its sweep, each ray from the true
  // laser position to range_max.
  ASSERT_EQ(ray_clouds.size(), 2u);
  std::size_t rays_published = 0;
  for (std::size_t k = 0; k < ray_clouds.size(); ++k) {
    const sensor_msgs::PointCloud2& c = *ray_clouds[k];
    EXPECT_EQ(c.header.stamp, clouds[k + 1]->header.stamp);
    EXPECT_EQ(c.header.frame_id, "map");
    ASSERT_EQ(c.point_step, 32u);
    ASSERT_EQ(c.data.size(), static_cast<std::size_t>(c.width) * 32u);
    double worst_range_error = 0.0, worst_origin_error = 0.0;  // [m]
    for (uint32_t i = 0; i < c.width; ++i) {
      float v[8];
      std::memcpy(v, &c.data[32 * i], sizeof(v));
      const Eigen::Vector3d end(v[0], v[1], v[2]), origin(v[5], v[6], v[7]);
      const double t = (c.header.stamp - start).toSec() + v[4];
      worst_range_error = std::max(worst_range_error, std::abs((end - origin).norm() - 30.0));
      worst_origin_error =
          std::max(worst_origin_error, (origin - sim.laserPose(t).translation()).norm());
    }
    std::printf("nodelet rays of sweep %zu: %u, worst range error %.2e m, origin error %.2e m\n",
                k + 1, c.width, worst_range_error, worst_origin_error);
    EXPECT_GT(c.width, 1000u);
    EXPECT_LT(worst_range_error, 1e-3);
    EXPECT_LT(worst_origin_error, 1e-4);
    rays_published += c.width;
  }
  // Assembled only from the subscription on: no more than the +Inf beams after the first sweep
  // (all +Inf beams from the start without laziness), at least those published.
  std::printf("rays assembled %lu, published %zu, +Inf beams after the first sweep %zu\n",
              static_cast<unsigned long>(rays_assembled), rays_published,
              infinite_beams_after_first_sweep);
  EXPECT_GE(rays_assembled, rays_published);
  EXPECT_LE(rays_assembled, infinite_beams_after_first_sweep);
}

}  // namespace
}  // namespace asv_laser_assembler

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_assembler_nodelet");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
