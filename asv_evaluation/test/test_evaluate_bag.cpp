// End-to-end check of the `evaluate` command on a bag with known content: a boat on a circle, GPS
// fixes displaced by a known 2 m east offset, and one "filter" whose estimate is displaced by 0.5
// m.
#include <geometry_msgs/PointStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/NavSatFix.h>
#include <GeographicLib/LocalCartesian.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "asv_evaluation/file_io.h"

namespace {

nav_msgs::Odometry odometryOnCircle(double t, double east_offset) {
  const double radius = 20.0, rate = 0.05;
  nav_msgs::Odometry o;
  o.header.stamp = ros::Time(1381399200.0 + t);
  o.header.frame_id = "map";
  o.child_frame_id = "base_link";
  o.pose.pose.position.x = radius * std::cos(rate * t) + east_offset;
  o.pose.pose.position.y = radius * std::sin(rate * t);
  const double yaw = rate * t + M_PI / 2;
  o.pose.pose.orientation.z = std::sin(yaw / 2);
  o.pose.pose.orientation.w = std::cos(yaw / 2);
  o.twist.twist.linear.x = radius * rate;  // forward speed in base_link
  return o;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(EvaluateBag, ReportsKnownErrorsOfGpsAndFilter) {
  const std::string dir = ::testing::TempDir() + "asv_evaluate_test";
  ASSERT_EQ(std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str()), 0);
  const std::string bag_path = dir + "/input.bag";
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Write);
    const GeographicLib::LocalCartesian datum(47.32023, 8.553017, 406.0);
    for (int k = 0; k <= 6000; ++k) {  // 60 s
      const double t = 0.01 * k;
      const auto truth = odometryOnCircle(t, 0.0);
      bag.write("/ground_truth/odometry", truth.header.stamp, truth);
      const auto est = odometryOnCircle(t + 0.003, 0.5);  // other stamps, 0.5 m off
      bag.write("/mbcf/odometry", est.header.stamp, est);
      if (k % 20 == 7) {
        sensor_msgs::NavSatFix fix;
        fix.header = truth.header;
        fix.status.status = k % 200 == 7 ? -1 : 0;  // every tenth fix has no fix: left out
        datum.Reverse(truth.pose.pose.position.x + 2.0, truth.pose.pose.position.y, 0.0,
                      fix.latitude, fix.longitude, fix.altitude);
        bag.write("/gps/fix", fix.header.stamp, fix);
      }
    }
  }
  const std::string cmd = std::string(EVALUATE_EXECUTABLE) + " --filters mbcf,ic --output " + dir +
                          "/out " + bag_path + " > " + dir + "/stdout.txt 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << readFile(dir + "/stdout.txt");

  const std::string md = readFile(dir + "/out/evaluation.md");
  EXPECT_NE(md.find("| e_pos [m] | gps | 270 | 2 | 2 | 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| e_pos [m] | mbcf |"), std::string::npos) << md;
  EXPECT_NE(md.find("75%"), std::string::npos) << md;  // (2 - 0.5) / 2 improvement
  EXPECT_NE(readFile(dir + "/stdout.txt").find("no messages on /ic/odometry"), std::string::npos);
  const asv_evaluation::Trajectory gps = asv_evaluation::readTum(dir + "/out/trajectories/gps.tum");
  EXPECT_EQ(gps.samples().size(), 270u);
  const asv_evaluation::Trajectory mbcf =
      asv_evaluation::readTum(dir + "/out/trajectories/mbcf.tum");
  EXPECT_EQ(mbcf.samples().size(), 6001u);
  EXPECT_NE(readFile(dir + "/out/metrics.csv").find("d_att,mbcf,"), std::string::npos);
}

TEST(EvaluateBag, RefusesBagWithoutGroundTruthNamingTheTopic) {
  const std::string dir = ::testing::TempDir() + "asv_evaluate_empty";
  ASSERT_EQ(std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str()), 0);
  { rosbag::Bag bag(dir + "/empty.bag", rosbag::bagmode::Write); }
  const std::string cmd = std::string(EVALUATE_EXECUTABLE) + " --output " + dir + "/out " + dir +
                          "/empty.bag > " + dir + "/stdout.txt 2>&1";
  EXPECT_NE(std::system(cmd.c_str()), 0);
  EXPECT_NE(readFile(dir + "/stdout.txt").find("/ground_truth/odometry"), std::string::npos);
  EXPECT_NE(std::system((std::string(EVALUATE_EXECUTABLE) + " --bogus > /dev/null 2>&1").c_str()),
            0);
}
