// Regression of the paper's "what it must show" figures (Hitz et al. 2014, Eq. 5-9) on the
// simulated windy scenario with non-Gaussian GPS: the three filters are driven through
// EstimatorAdapter from a simulate_mission bag (mountings from its /tf_static) and evaluated with
// asv_evaluation against /ground_truth/odometry, raw GPS as baseline. Shipped default configs only.
#include <asv_evaluation/metrics.h>
#include <asv_evaluation/report.h>
#include <asv_msgs/CompassHeading.h>
#include <asv_msgs/ThrusterCommand.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "bag_replay.h"

namespace asv_estimation {
namespace {

namespace ae = asv_evaluation;

constexpr double kRadToDeg = 180.0 / M_PI;
constexpr double kDurationS = 200.0;   // [s] simulated time per seed
constexpr double kCommonGridS = 0.05;  // [s] resampling grid of the informative Eq. 9 figure

std::string simulateMissionCommand() {
  if (const char* env = std::getenv("ASV_SIMULATE_MISSION")) return env;
  if (std::ifstream(ASV_SIMULATE_MISSION_DEVEL).good()) return ASV_SIMULATE_MISSION_DEVEL;
  return "rosrun asv_simulation simulate_mission";
}

/// The windy scenario as shipped, with only `laser.enabled` set false: the estimators use no laser
/// and the scans would make the bag four times larger and the test three times slower.
std::string windyScenarioWithoutLaser() {
  std::ifstream in(ASV_WINDY_SCENARIO);
  std::ostringstream out;
  std::string line;
  bool in_laser = false, replaced = false;
  while (std::getline(in, line)) {
    if (line.rfind("laser:", 0) == 0) in_laser = true;
    const std::size_t key = line.find("enabled: true");
    if (in_laser && !replaced && key != std::string::npos) {
      line.replace(key, 13, "enabled: false");
      replaced = true;
    }
    out << line << "\n";
  }
  if (!replaced) return ASV_WINDY_SCENARIO;  // no laser section: the shipped file as is
  const std::string path = ::testing::TempDir() + "asv_estimation_windy_no_laser.yaml";
  const std::string tmp = path + ".tmp";
  std::ofstream(tmp) << out.str();
  std::rename(tmp.c_str(), path.c_str());
  return path;
}

struct SeedResult {
  ae::EvaluationReport report;
  std::map<std::string, std::uint64_t> gps_gate_rejections;
  std::map<std::string, double> d_att_grid_median;  // [rad] Eq. 9 on a common 0.05 s grid
};

/// Simulates one seed, replays it through the three adapters and evaluates it.
bool runSeed(int seed, const std::string& scenario, SeedResult* result, std::string* error) {
  const std::string bag_path =
      ::testing::TempDir() + "asv_estimation_regression_seed" + std::to_string(seed) + ".bag";
  const std::string command = simulateMissionCommand() + " --scenario '" + scenario +
                              "' --output '" + bag_path + "' --seed " + std::to_string(seed) +
                              " --duration " + std::to_string(kDurationS) + " > /dev/null";
  if (std::system(command.c_str()) != 0) {
    *error = "simulate_mission failed: " + command;
    return false;
  }
  rosbag::Bag bag(bag_path);
  StaticMounts mounts;
  {
    rosbag::View tf_view(bag, rosbag::TopicQuery(std::vector<std::string>{"/tf_static"}));
    for (const rosbag::MessageInstance& m : tf_view)
      if (auto t = m.instantiate<tf2_msgs::TFMessage>()) mounts.add(*t);
  }
  std::vector<test::FedFilter> filters;
  for (const char* kind : {"ic", "mb3d", "mbcf"})
    filters.emplace_back(kind, std::string(ASV_ESTIMATION_CONFIG_DIR) + "/" + kind + ".yaml",
                         mounts);
  ae::Trajectory truth("ground_truth"), gps("gps");
  rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{
                             "/imu/data", "/gps/fix", "/compass/heading", "/thrusters/command",
                             "/ground_truth/odometry"}));
  for (const rosbag::MessageInstance& m : view) {
    const std::string& topic = m.getTopic();
    if (topic == "/imu/data") {
      if (auto msg = m.instantiate<sensor_msgs::Imu>())
        for (auto& f : filters) f.adapter->onImu(*msg), f.drain();
    } else if (topic == "/gps/fix") {
      if (auto msg = m.instantiate<sensor_msgs::NavSatFix>()) {
        Eigen::Vector3d enu;
        if (msg->status.status >= sensor_msgs::NavSatStatus::STATUS_FIX &&
            filters.front().adapter->worldPosition(*msg, &enu)) {
          ae::TrajectorySample s;
          s.t = msg->header.stamp.toSec();
          s.position = enu;
          gps.append(s);
        }
        for (auto& f : filters) f.adapter->onGps(*msg), f.drain();
      }
    } else if (topic == "/compass/heading") {
      if (auto msg = m.instantiate<asv_msgs::CompassHeading>())
        for (auto& f : filters) f.adapter->onCompass(*msg), f.drain();
    } else if (topic == "/thrusters/command") {
      if (auto msg = m.instantiate<asv_msgs::ThrusterCommand>())
        for (auto& f : filters) f.adapter->onThrust(*msg);
    } else if (topic == "/ground_truth/odometry") {
      if (auto msg = m.instantiate<nav_msgs::Odometry>())
        truth.append(ae::trajectorySampleFromOdometry(*msg));
    }
  }
  bag.close();
  std::remove(bag_path.c_str());
  std::map<std::string, ae::Trajectory> estimates;
  for (auto& f : filters) {
    f.adapter->flush();
    f.drain();
    if (!f.adapter->mounted()) {
      *error = f.name + ": mounting missing in /tf_static: " + f.adapter->lastMountError();
      return false;
    }
    result->gps_gate_rejections[f.name] = f.adapter->filter().counters(Sensor::kGps).rejected_gate;
    result->d_att_grid_median[f.name] =
        ae::summarize(ae::attitudeDiscontinuity(f.trajectory, kCommonGridS).value).median;
    estimates.emplace(f.name, f.trajectory);
  }
  if (truth.empty() || gps.empty()) {
    *error = "bag has no ground truth or no GPS";
    return false;
  }
  // The GPS baseline at base_link, where the truth and the estimates are (see process_bag).
  Eigen::Quaterniond q_base_antenna;
  Eigen::Vector3d lever_base;
  if (!mounts.lookup("base_link", "gps_antenna", &q_base_antenna, &lever_base, error)) return false;
  gps = ae::mountedPointToBaseLink(gps, lever_base, &truth, true, ae::AlignmentOptions());
  result->report = ae::evaluate(truth, gps, estimates, ae::EvaluationOptions());
  return true;
}

const ae::Summary& summary(const ae::EvaluationReport& r, const std::string& metric,
                           const std::string& series) {
  return r.summaries.at(metric).at(series);
}

/// A criterion of the issue: printed as "NOT MET" with its figures when it fails, and asserted.
void criterion(bool holds, int seed, const std::string& what, double value, double limit) {
  if (!holds)
    std::printf("NOT MET (seed %d): %s: %.7f vs limit %.7f\n", seed, what.c_str(), value, limit);
  EXPECT_TRUE(holds) << "seed " << seed << ": " << what << " = " << value << " (limit " << limit
                     << ")";
}

TEST(RegressionSim, WindyScenarioMeetsPaperFigures) {
  const std::string scenario = windyScenarioWithoutLaser();
  for (int seed : {1, 2, 3}) {
    SeedResult res;
    std::string error;
    ASSERT_TRUE(runSeed(seed, scenario, &res, &error)) << error;
    const ae::EvaluationReport& r = res.report;
    const double gps_vel = summary(r, "e_vel", "gps").median;
    const double gps_pos = summary(r, "e_pos", "gps").median;
    std::printf("[seed %d] gps: median e_pos %.3f m, median e_vel %.3f m/s\n", seed, gps_pos,
                gps_vel);
    for (const std::string f : {"ic", "mb3d", "mbcf"}) {
      std::printf(
          "[seed %d] %-4s: median e_pos %.3f m, median e_vel %.3f m/s (%.1f%% below GPS), "
          "rms roll %.3f deg, rms pitch %.3f deg, rms yaw %.3f deg, median d_att %.7f rad "
          "(%.7f rad on a 0.05 s grid), GPS gate rejections %llu\n",
          seed, f.c_str(), summary(r, "e_pos", f).median, summary(r, "e_vel", f).median,
          100.0 * r.improvementOverGps("e_vel", f), kRadToDeg * summary(r, "e_roll", f).rms,
          kRadToDeg * summary(r, "e_pitch", f).rms, kRadToDeg * summary(r, "e_yaw", f).rms,
          summary(r, "d_att", f).median, res.d_att_grid_median[f],
          static_cast<unsigned long long>(res.gps_gate_rejections[f]));
    }
    // Eq. 6: velocity improvement over the GPS-differentiated velocity.
    for (const std::string f : {"mb3d", "mbcf"})
      criterion(r.improvementOverGps("e_vel", f) >= 0.70, seed, f + " e_vel improvement over GPS",
                r.improvementOverGps("e_vel", f), 0.70);
    criterion(r.improvementOverGps("e_vel", "ic") >= 0.50, seed, "ic e_vel improvement over GPS",
              r.improvementOverGps("e_vel", "ic"), 0.50);
    // Eq. 5: no filter worse than the raw GPS.
    for (const std::string f : {"ic", "mb3d", "mbcf"}) {
      criterion(summary(r, "e_pos", f).median <= gps_pos, seed, f + " median e_pos [m]",
                summary(r, "e_pos", f).median, gps_pos);
      criterion(kRadToDeg * summary(r, "e_yaw", f).rms <= 2.0, seed, f + " rms heading [deg]",
                kRadToDeg * summary(r, "e_yaw", f).rms, 2.0);
    }
    for (const char* axis : {"e_roll", "e_pitch"}) {
      criterion(kRadToDeg * summary(r, axis, "mbcf").rms <= 0.5, seed,
                std::string("mbcf rms ") + axis + " [deg]",
                kRadToDeg * summary(r, axis, "mbcf").rms, 0.5);
      criterion(kRadToDeg * summary(r, axis, "ic").rms <= 0.75, seed,
                std::string("ic rms ") + axis + " [deg]", kRadToDeg * summary(r, axis, "ic").rms,
                0.75);
    }
    // Eq. 9: the complementary filter's attitude is smoother than MB3D's.
    criterion(summary(r, "d_att", "mbcf").median < summary(r, "d_att", "mb3d").median, seed,
              "mbcf median d_att [rad] below mb3d's", summary(r, "d_att", "mbcf").median,
              summary(r, "d_att", "mb3d").median);
  }
}

}  // namespace
}  // namespace asv_estimation
