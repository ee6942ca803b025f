// Real recordings (/work/shared/data/real, README there): the IMU conversion and the geodesy on
// data nobody on this project produced. Skipped with a message when the folder is absent.
#include "../src/ros/ros_conversions.h"
#include "asv_estimation/geodesy.h"

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <tf2/LinearMath/Quaternion.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <vector>

namespace asv_estimation {
namespace {

std::string huskyBag() {
  const char* env = std::getenv("ASV_SHARED_DIR");
  const std::string shared = env ? env : ASV_SHARED_DIR_DEFAULT;
  return shared + "/data/real/husky_parking_lot_gps_imu.bag";
}

bool haveBag(const std::string& path) {
  return std::ifstream(path).good();
}

TEST(RealData, HuskyImuRotatedByItsMountingReadsGravityUpInBaseLink) {
  const std::string path = huskyBag();
  if (!haveBag(path)) GTEST_SKIP() << "real data not found at " << path << " (set ASV_SHARED_DIR)";
  rosbag::Bag bag(path);
  rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{"/imu/data"}));
  // README: static TF base_link -> imu_link "0 -0.3 0.52 yaw -pi/2, pitch 0, roll pi/2".
  tf2::Quaternion tq;
  tq.setRPY(M_PI / 2.0, 0.0, -M_PI / 2.0);
  const Eigen::Quaterniond q_base_imu(tq.w(), tq.x(), tq.y(), tq.z());
  Eigen::Vector3d sum_frd = Eigen::Vector3d::Zero();
  int n = 0;
  for (const rosbag::MessageInstance& m : view) {
    const sensor_msgs::ImuConstPtr imu = m.instantiate<sensor_msgs::Imu>();
    if (!imu) continue;
    sum_frd += ros_conversions::imuFromMsg(*imu, q_base_imu).specific_force_frd;
    if (++n == 3000) break;  // 100 s at 30 Hz
  }
  ASSERT_EQ(n, 3000);
  const Eigen::Vector3d mean_frd = sum_frd / n;
  std::printf("[real] mean specific force over 100 s (FRD): %.3f %.3f %.3f m/s^2\n", mean_frd.x(),
              mean_frd.y(), mean_frd.z());
  // A ground robot: the mean specific force is gravity, (0, 0, -g) in FRD (up in FLU), and the
  // lot is nearly flat (< 3 deg => < 0.5 m/s^2 horizontal).
  EXPECT_NEAR(mean_frd.z(), -9.8, 0.3);
  EXPECT_LT(mean_frd.head<2>().norm(), 0.5);
}

TEST(RealData, HuskyGpsDisplacementMatchesWheelOdometry) {
  const std::string path = huskyBag();
  if (!haveBag(path)) GTEST_SKIP() << "real data not found at " << path << " (set ASV_SHARED_DIR)";
  rosbag::Bag bag(path);
  struct Fix {
    double t;
    Eigen::Vector3d enu;
  };
  std::vector<Fix> fixes;
  std::vector<std::pair<double, double>> speed;  // stamp [s], |forward speed| [m/s]
  std::unique_ptr<GeodeticConverter> local;
  rosbag::View view(
      bag, rosbag::TopicQuery(std::vector<std::string>{"/fix", "/husky_velocity_controller/odom"}));
  for (const rosbag::MessageInstance& m : view) {
    if (const sensor_msgs::NavSatFixConstPtr fix = m.instantiate<sensor_msgs::NavSatFix>()) {
      if (!local) {
        local.reset(
            new GeodeticConverter(GeodeticConverter::Frame::kLocalEnu,
                                  GeodeticDatum{fix->latitude, fix->longitude, fix->altitude}));
      }
      Fix f;
      f.t = fix->header.stamp.toSec();
      ASSERT_TRUE(local->toWorld(fix->latitude, fix->longitude, fix->altitude, &f.enu));
      fixes.push_back(f);
    } else if (const nav_msgs::OdometryConstPtr odom = m.instantiate<nav_msgs::Odometry>()) {
      speed.emplace_back(odom->header.stamp.toSec(), std::abs(odom->twist.twist.linear.x));
    }
  }
  ASSERT_GT(fixes.size(), 500u);
  // Over 10 s windows the GPS chord is at most the wheel path (equal on straight legs): with real
  // GPS noise (0.9 m) and wheel slip the median ratio of the two is near 1 (0.98 measured).
  std::vector<double> ratios;
  std::size_t j = 0;
  for (std::size_t i = 0; i < fixes.size(); i = j) {
    j = i;
    while (j < fixes.size() && fixes[j].t < fixes[i].t + 10.0) ++j;
    if (j >= fixes.size()) break;
    double wheel = 0.0;
    for (std::size_t k = 0; k + 1 < speed.size(); ++k) {
      if (speed[k].first >= fixes[i].t && speed[k + 1].first <= fixes[j].t) {
        wheel += speed[k].second * (speed[k + 1].first - speed[k].first);
      }
    }
    if (wheel > 5.0) ratios.push_back((fixes[j].enu - fixes[i].enu).head<2>().norm() / wheel);
  }
  ASSERT_GT(ratios.size(), 20u);
  std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
  const double median = ratios[ratios.size() / 2];
  std::printf("[real] median GPS chord / wheel distance over %zu windows of 10 s: %.3f\n",
              ratios.size(), median);
  EXPECT_GT(median, 0.85);
  EXPECT_LT(median, 1.1);
}

}  // namespace
}  // namespace asv_estimation
