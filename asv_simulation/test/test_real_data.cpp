// Real data: a Microstrain IMU on a Husky (robot_localization's test bag, see
// ../shared/data/real/README.md) brought into base_link through its documented mounting shows
// the gravity reaction +g up (REP-145), exactly what the simulated IMU reports at rest with the
// same mounting. A wrong sign or axis order in either would show here.
#include <gtest/gtest.h>
#include <ros/time.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "asv_simulation/frames.h"
#include "asv_simulation/sensor_models.h"

using namespace asv_simulation;

namespace {

std::string sharedDir() {
  const char* env = std::getenv("ASV_SHARED_DIR");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string(ASV_SHARED_DIR_DEFAULT);
}

}  // namespace

TEST(RealData, HuskyImuGravityReactionMatchesTheSimulatedImuConvention) {
  const std::string path = sharedDir() + "/data/real/husky_parking_lot_gps_imu.bag";
  if (!std::ifstream(path).good()) {
    GTEST_SKIP() << "real data not found at " << path << " (set ASV_SHARED_DIR); skipping";
  }
  ros::Time::init();
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery("/imu/data"));
  // Mounting from the README: static_transform_publisher 0 -0.3 0.52 yaw -pi/2 pitch 0 roll pi/2.
  StaticTransform mount;
  mount.translation_m = Eigen::Vector3d(0.0, -0.3, 0.52);
  mount.rotation = frames::quaternionFromEulerZyx(frames::kPi / 2.0, 0.0, -frames::kPi / 2.0);
  Eigen::Vector3d mean_base = Eigen::Vector3d::Zero();
  long count = 0;
  for (const rosbag::MessageInstance& m : view) {
    const sensor_msgs::Imu::ConstPtr imu = m.instantiate<sensor_msgs::Imu>();
    if (!imu) continue;
    const Eigen::Vector3d f(imu->linear_acceleration.x, imu->linear_acceleration.y,
                            imu->linear_acceleration.z);
    if (!f.allFinite()) continue;
    mean_base += mount.rotation * f;
    ++count;
  }
  bag.close();
  ASSERT_GT(count, 10000);
  mean_base /= count;

  TruthSnapshot at_rest;
  at_rest.gravity_mps2 = 9.81;
  Eigen::Vector3d gyro, simulated_imu;
  ImuModel::idealMeasurement(at_rest, mount, &gyro, &simulated_imu);
  const Eigen::Vector3d simulated_base = mount.rotation * simulated_imu;
  std::printf(
      "husky mean specific force in base_link: %.3f %.3f %.3f m/s^2; simulated: %.3f %.3f %.3f\n",
      mean_base.x(), mean_base.y(), mean_base.z(), simulated_base.x(), simulated_base.y(),
      simulated_base.z());
  // A parking lot is not perfectly level and the robot accelerates: 0.5 m/s^2 of slack.
  EXPECT_NEAR((mean_base - simulated_base).norm(), 0.0, 0.5);
  EXPECT_GT(mean_base.z(), 9.0);
}
