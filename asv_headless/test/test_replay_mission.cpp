// The live graph on a replayed bag (replay_mission.test): boat.launch with simulated time, a
// simulated mission played with rosbag play --clock. Asserts what a user would look at: MBCF's
// pose against the simulated truth, sweeps assembled, registrations accepted by the map node, and
// a map saved through its service that loads again.
#include <asv_map_maintenance/MapFile.h>
#include <asv_msgs/EstimatorStatus.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

double g_duration_s = 0.0;    // [s] of the played mission (the test's first argument)
bool g_map_feedback = false;  // boat.launch map_feedback (second argument)

struct Recorder {
  std::map<double, Eigen::Vector3d> truth, estimate;  // stamp [s] -> position [m], map frame
  std::size_t sweeps = 0, registrations = 0;
  std::uint64_t map_fixes_fused = 0;  // MBCF's map_fix accepted count, from its status
  static Eigen::Vector3d position(const nav_msgs::Odometry& m) {
    return Eigen::Vector3d(m.pose.pose.position.x, m.pose.pose.position.y, m.pose.pose.position.z);
  }
  void onTruth(const nav_msgs::Odometry::ConstPtr& m) {
    truth[m->header.stamp.toSec()] = position(*m);
  }
  void onEstimate(const nav_msgs::Odometry::ConstPtr& m) {
    estimate[m->header.stamp.toSec()] = position(*m);
  }
  void onSweep(const sensor_msgs::PointCloud2::ConstPtr&) { ++sweeps; }
  void onRegistration(const nav_msgs::Odometry::ConstPtr&) { ++registrations; }
  void onStatus(const asv_msgs::EstimatorStatus::ConstPtr& m) {
    for (const auto& s : m->sensors)
      if (s.sensor == "map_fix") map_fixes_fused = s.accepted;
  }
  /// Horizontal distance of each estimate to the truth sample nearest in time (within 20 ms).
  std::vector<double> horizontalErrors() const {
    std::vector<double> errors;
    for (const auto& e : estimate) {
      const auto after = truth.lower_bound(e.first);
      for (auto it : {after, after == truth.begin() ? truth.end() : std::prev(after)}) {
        if (it == truth.end() || std::abs(it->first - e.first) > 0.02) continue;
        errors.push_back((e.second - it->second).head<2>().norm());
        break;
      }
    }
    return errors;
  }
};

TEST(ReplayMission, BoatLaunchFollowsTheTruthAssemblesRegistersAndSavesAMap) {
  ros::NodeHandle nh;
  Recorder r;
  ros::Subscriber subs[] = {nh.subscribe("/ground_truth/odometry", 200, &Recorder::onTruth, &r),
                            nh.subscribe("/mbcf/odometry", 200, &Recorder::onEstimate, &r),
                            nh.subscribe("/laser/sweep", 5, &Recorder::onSweep, &r),
                            nh.subscribe("/icp_odom", 20, &Recorder::onRegistration, &r),
                            nh.subscribe("/mbcf/status", 5, &Recorder::onStatus, &r)};
  // Until the played mission's end (sim time from the bag's /clock), at most 150 s of wall time.
  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(150.0);
  double first_truth_s = -1.0;
  while (ros::ok() && ros::WallTime::now() < give_up) {
    ros::spinOnce();
    ros::WallDuration(0.05).sleep();
    if (first_truth_s < 0.0 && !r.truth.empty()) first_truth_s = r.truth.begin()->first;
    if (first_truth_s > 0.0 && ros::Time::now().toSec() > first_truth_s + g_duration_s - 1.0) break;
  }
  ASSERT_FALSE(r.truth.empty()) << "no /ground_truth/odometry: the bag did not play";
  const std::vector<double> errors = r.horizontalErrors();
  ASSERT_GT(errors.size(), 500u) << r.estimate.size() << " MBCF odometry messages";
  std::vector<double> sorted = errors;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  std::printf(
      "[replay] %zu MBCF poses, horizontal error median %.2f m; %zu sweeps, %zu "
      "registrations accepted\n",
      errors.size(), median, r.sweeps, r.registrations);
  // The windy scenario's GPS is off by ~1.9 m (the paper's figure): a pose source that follows
  // it is within a few metres, a broken graph (no fixes, wrong frames) is not.
  EXPECT_LT(median, 4.0);
  // process_bag makes 17 sweeps of this bag (the shore comes within the laser's 30 m at ~59 s,
  // then a sweep every ~2 s) and accepts 14 registrations: the live graph, played at twice real
  // time, must make at least half of them (the first sweep starts the map).
  EXPECT_GE(r.sweeps, 8u);
  EXPECT_GE(r.registrations, 4u);
  // The loop closed: MBCF fuses the registrations (the map node corrects its prior by MBCF's
  // map offset instead of its own last registration); open, it fuses none.
  if (g_map_feedback)
    EXPECT_GE(r.map_fixes_fused, 3u);
  else
    EXPECT_EQ(r.map_fixes_fused, 0u);

  // One file per run: the open and the closed-loop variants must not share it.
  const std::string path = ::testing::TempDir() + "asv_replay_map_" +
                           (g_map_feedback ? "closed_" : "open_") + std::to_string(::getpid()) +
                           ".pcd";
  std::remove(path.c_str());
  asv_map_maintenance::MapFile save;
  save.request.path = path;
  ASSERT_TRUE(ros::service::waitForService("/map_maintenance/save_map", ros::Duration(10.0)));
  ASSERT_TRUE(ros::service::call("/map_maintenance/save_map", save));
  EXPECT_TRUE(save.response.success) << save.response.message;
  EXPECT_TRUE(std::ifstream(path).good()) << path;
  asv_map_maintenance::MapFile load;
  load.request.path = path;
  ASSERT_TRUE(ros::service::call("/map_maintenance/load_map", load));
  EXPECT_TRUE(load.response.success) << load.response.message;
  std::remove(path.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_replay_mission");
  if (argc > 1) g_duration_s = std::atof(argv[1]);
  if (argc > 2) g_map_feedback = std::string(argv[2]) == "true";
  return RUN_ALL_TESTS();
}
