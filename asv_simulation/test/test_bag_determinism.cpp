// Same seed -> byte-identical bag; different seed -> different bag; failures leave no file.
#include <gtest/gtest.h>
#include <ros/time.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/NavSatFix.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "bag_writer.h"
#include "test_helpers.h"

using namespace asv_simulation;

namespace {

std::string bytesOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string temporaryBag(const std::string& tag) {
  return "/tmp/asv_simulation_test_" + tag + "_" + std::to_string(::getpid()) + ".bag";
}

}  // namespace

TEST(BagDeterminism, SameSeedSameBytesDifferentSeedDifferentBag) {
  ros::Time::init();
  Scenario scenario = test_support::loadShipped("windy_waves.yaml");
  const std::string a = temporaryBag("a"), b = temporaryBag("b"), c = temporaryBag("c");
  const MissionSummary sa = writeMissionBag(scenario, 5.0, a);
  writeMissionBag(scenario, 5.0, b);
  scenario.seed += 1;
  writeMissionBag(scenario, 5.0, c);
  const std::string bytes_a = bytesOf(a), bytes_b = bytesOf(b), bytes_c = bytesOf(c);
  EXPECT_GT(bytes_a.size(), 100000u);
  EXPECT_EQ(bytes_a, bytes_b);
  EXPECT_NE(bytes_a, bytes_c);
  // 5 s: 500 IMU + 500 truth + 50 compass + 50 prism + 50 commands + ~25 fixes + 1 tf_static
  // + 200 scans + 500 encoder angles.
  EXPECT_GE(sa.messages, 1850);
  EXPECT_LE(sa.messages, 1876);

  rosbag::Bag bag(a, rosbag::bagmode::Read);
  rosbag::View gps(bag, rosbag::TopicQuery("/gps/fix"));
  ASSERT_GT(gps.size(), 0u);
  const sensor_msgs::NavSatFix::ConstPtr first = gps.begin()->instantiate<sensor_msgs::NavSatFix>();
  ASSERT_TRUE(first != nullptr);
  // Bag stamps start at the scenario epoch; GPS near the datum, within tens of metres.
  EXPECT_NEAR(first->header.stamp.toSec(), 1381399200.0 + scenario.gps.clock.clock_offset_s, 0.01);
  EXPECT_NEAR(first->latitude, 47.32023, 2e-4);
  EXPECT_NEAR(first->longitude, 8.553017, 3e-4);
  bag.close();
  for (const std::string& path : {a, b, c}) std::remove(path.c_str());
}

TEST(BagDeterminism, UnwritableOutputFailsCleanly) {
  ros::Time::init();
  const Scenario scenario = test_support::loadShipped("calm_day.yaml");
  EXPECT_THROW(writeMissionBag(scenario, 1.0, "/nonexistent_directory/out.bag"),
               std::runtime_error);
  EXPECT_THROW(writeMissionBag(scenario, -1.0, temporaryBag("negative")), std::runtime_error);
  std::ifstream absent(temporaryBag("negative"));
  EXPECT_FALSE(absent.good());
}

// thruster_command.enabled false (a vessel without a thrust log) drops /thrusters/command and
// nothing else: every sensor has its own random stream, so the other topics keep their bytes.
TEST(BagDeterminism, WithoutThrusterLogOnlyTheCommandTopicGoes) {
  ros::Time::init();
  Scenario scenario = test_support::loadShipped("windy_waves.yaml");
  scenario.laser.enabled = false;  // the laser does not depend on the commands; keep it fast
  const std::string with = temporaryBag("with"), without = temporaryBag("without");
  writeMissionBag(scenario, 3.0, with);
  scenario.thruster_command_enabled = false;
  writeMissionBag(scenario, 3.0, without);
  rosbag::Bag a(with, rosbag::bagmode::Read), b(without, rosbag::bagmode::Read);
  EXPECT_GT(rosbag::View(a, rosbag::TopicQuery("/thrusters/command")).size(), 0u);
  EXPECT_EQ(rosbag::View(b, rosbag::TopicQuery("/thrusters/command")).size(), 0u);
  for (const char* topic : {"/imu/data", "/gps/fix", "/compass/heading", "/ground_truth/odometry",
                            "/ground_truth/prism", "/tf_static"}) {
    SCOPED_TRACE(topic);
    rosbag::View va(a, rosbag::TopicQuery(topic)), vb(b, rosbag::TopicQuery(topic));
    ASSERT_GT(va.size(), 0u);
    ASSERT_EQ(va.size(), vb.size());
    auto ia = va.begin();
    auto ib = vb.begin();
    for (; ia != va.end(); ++ia, ++ib) {
      ASSERT_EQ(ia->getTime(), ib->getTime());
      ASSERT_EQ(ia->size(), ib->size());
      std::vector<std::uint8_t> bytes_a(ia->size()), bytes_b(ib->size());
      ros::serialization::OStream sa(bytes_a.data(), bytes_a.size());
      ros::serialization::OStream sb(bytes_b.data(), bytes_b.size());
      ia->write(sa);
      ib->write(sb);
      ASSERT_EQ(bytes_a, bytes_b);
    }
  }
  a.close();
  b.close();
  for (const std::string& path : {with, without}) std::remove(path.c_str());
}
