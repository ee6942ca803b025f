// End to end: a short simulated windy mission through process_bag, with the accuracy of every stage
// asserted against the simulated truth, byte-identical reruns, and the refusal of unusable input.
#include <gtest/gtest.h>
#include <ros/package.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "asv_evaluation/statistics.h"
#include "asv_map_anchoring/anchor_file.h"

namespace {

const std::string kWork = ::testing::TempDir() + "asv_process_bag_test";

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int run(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string config() {
  return ros::package::getPath("launch_files") + "/config/headless.yaml";
}

// metric -> series -> values, from metrics.csv.
std::map<std::string, std::map<std::string, std::vector<double>>> readMetrics(
    const std::string& path) {
  std::map<std::string, std::map<std::string, std::vector<double>>> m;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string metric, series, t, value;
    std::getline(row, metric, ',');
    std::getline(row, series, ',');
    std::getline(row, t, ',');
    std::getline(row, value, ',');
    m[metric][series].push_back(std::stod(value));
  }
  return m;
}

/// `text` with the first `from` replaced by `to`; "" when there is none.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos) return "";
  return text.replace(at, from.size(), to);
}

double median(const std::vector<double>& v) {
  return asv_evaluation::summarize(v).median;
}
double rmsDeg(const std::vector<double>& v) {
  return asv_evaluation::summarize(v).rms * 180.0 / M_PI;
}

class ProcessBag : public ::testing::Test {
 protected:
  static void SetUpTestCase() {
    ASSERT_EQ(run("rm -rf " + kWork + " && mkdir -p " + kWork), 0);
    const std::string scenario =
        ros::package::getPath("asv_simulation") + "/config/scenarios/windy_waves.yaml";
    ASSERT_EQ(run("rosrun asv_simulation simulate_mission --scenario " + scenario +
                  " --duration 150 --seed 4 --output " + kWork + "/mission.bag > " + kWork +
                  "/sim.txt 2>&1"),
              0)
        << readFile(kWork + "/sim.txt");
    for (const char* out : {"/a", "/b"}) {
      ASSERT_EQ(
          run(std::string(PROCESS_BAG_EXECUTABLE) + " --quiet --config " + config() + " --input " +
              kWork + "/mission.bag --output " + kWork + out + " > " + kWork + out + ".txt 2>&1"),
          0)
          << readFile(kWork + out + ".txt");
    }
    // The same mission with the registrations fed back into MB3D and MBCF (map.feedback).
    std::string fed = readFile(config());
    const std::string off = "feedback: false";
    ASSERT_NE(fed.find(off), std::string::npos) << config() << " has no map.feedback: false";
    fed.replace(fed.find(off), off.size(), "feedback: true ");
    {
      std::ofstream out(kWork + "/fed.yaml");
      out << fed;
    }
    ASSERT_EQ(run(std::string(PROCESS_BAG_EXECUTABLE) + " --quiet --config " + kWork +
                  "/fed.yaml --input " + kWork + "/mission.bag --output " + kWork + "/fed > " +
                  kWork + "/fed.txt 2>&1"),
              0)
        << readFile(kWork + "/fed.txt");
  }
};

TEST_F(ProcessBag, EstimatorsBeatRawGpsAndTrackAttitude) {
  auto m = readMetrics(kWork + "/a/metrics.csv");
  const double gps_pos = median(m["e_pos"]["gps"]), gps_vel = median(m["e_vel"]["gps"]);
  std::printf("GPS: median e_pos %.3f m, e_vel %.3f m/s\n", gps_pos, gps_vel);
  for (const std::string f : {"ic", "mb3d", "mbcf"}) {
    const double pos = median(m["e_pos"][f]), vel = median(m["e_vel"][f]);
    const double roll = rmsDeg(m["e_roll"][f]), pitch = rmsDeg(m["e_pitch"][f]),
                 yaw = rmsDeg(m["e_yaw"][f]);
    std::printf(
        "%-4s: median e_pos %.3f m, e_vel %.3f m/s; RMS roll %.2f, pitch %.2f, yaw %.2f deg\n",
        f.c_str(), pos, vel, roll, pitch, yaw);
    ASSERT_GT(m["e_pos"][f].size(), 1000u) << f;
    EXPECT_LE(pos, 1.05 * gps_pos) << f << ": position no worse than the raw GPS";
    EXPECT_LE(vel, 0.5 * gps_vel) << f << ": velocity at least 50% below differentiated GPS";
    EXPECT_LE(roll, 0.75) << f;
    EXPECT_LE(pitch, 0.75) << f;
    EXPECT_LE(yaw, 2.0) << f;
  }
}

TEST_F(ProcessBag, LaserAndMapStagesProduceARegisteredMap) {
  const std::string summary = readFile(kWork + "/a/summary.md");
  std::printf("%s\n", summary.c_str());
  std::smatch match;
  ASSERT_TRUE(std::regex_search(summary, match,
                                std::regex("(\\d+) of (\\d+) scans assembled into (\\d+) sweeps")));
  EXPECT_EQ(match[1], match[2]) << "every scan is assembled";
  EXPECT_GE(std::stoi(match[3]), 30) << "150 s of nodding at ~2 s per half-sweep";
  ASSERT_TRUE(std::regex_search(summary, match, std::regex("(\\d+) points \\((\\d+) static")));
  EXPECT_GT(std::stoi(match[1]), 5000) << "the map grows along the shore";
  ASSERT_TRUE(std::regex_search(summary, match,
                                std::regex("registrations: (\\d+) accepted, (\\d+) rejected")));
  const int accepted = std::stoi(match[1]), rejected = std::stoi(match[2]);
  std::printf("registrations: %d accepted, %d rejected\n", accepted, rejected);
  // Along this stretch many sweeps see one wall or open water (degenerate geometry, rightly
  // rejected); the registrations that pass must still correct the GPS-driven prior. Which sweeps
  // pass the degeneracy and convergence checks shifts with sub-degree attitude changes of the
  // pose source (measured: 12 of 44 with the paper's MBCF, 8 with the learnt accelerometer bias,
  // whose roll/pitch errors are half as large): the bound asks for registrations all along.
  EXPECT_GE(accepted, 6) << "sweeps register against the map along the mission";
  ASSERT_TRUE(std::regex_search(summary, match, std::regex("median correction ([0-9.]+) m")));
  EXPECT_LT(std::stod(match[1]), 1.0) << "corrections stay within the bound of a good prior";
  EXPECT_NE(readFile(kWork + "/a/map.pcd").find("DATA binary"), std::string::npos);
}

TEST_F(ProcessBag, SameInputGivesSameOutputBytes) {
  // summary.md names its output folder, so it is left out.
  for (const char* file : {"output.bag", "map.pcd", "metrics.csv", "trajectories/mbcf.tum",
                           "trajectories/ic.tum", "trajectories/gps.tum"}) {
    const std::string a = readFile(kWork + "/a/" + file), b = readFile(kWork + "/b/" + file);
    EXPECT_FALSE(a.empty()) << file;
    EXPECT_TRUE(a == b) << file << " differs between two runs";
  }
}

// map.feedback: the accepted registrations reach MB3D and MBCF as map fixes (a new map, anchored
// to MBCF's estimate when it started), their online offsets are written, and each fed filter's
// "_own" copy is byte for byte the filter of the run without feedback: with the map off the
// results are the filters' own. On a map started by the session itself the fixes carry no
// absolute information (its offset is the session's own error): the fed filters must stay
// within 25 % of their own position error.
TEST_F(ProcessBag, MapFeedbackFusesRegistrationsAndKeepsTheFiltersOwnRun) {
  const std::string summary = readFile(kWork + "/fed/summary.md");
  std::smatch match;
  ASSERT_TRUE(std::regex_search(summary, match, std::regex("mbcf (\\d+) fused, (\\d+) gated")))
      << summary;
  std::printf("MBCF map fixes: %s fused, %s gated\n", match[1].str().c_str(),
              match[2].str().c_str());
  EXPECT_GE(std::stoi(match[1]), 3);
  for (const std::string f : {"mb3d", "mbcf"}) {
    // The first line names the series; the samples must agree to the byte.
    auto samples = [](const std::string& tum) { return tum.substr(tum.find('\n')); };
    const std::string own = readFile(kWork + "/fed/trajectories/" + f + "_own.tum");
    ASSERT_FALSE(own.empty()) << f;
    EXPECT_TRUE(samples(own) == samples(readFile(kWork + "/a/trajectories/" + f + ".tum")))
        << f << "_own differs from " << f << " without feedback";
    EXPECT_FALSE(readFile(kWork + "/fed/trajectories/" + f + ".tum") == own)
        << f << ": the fixes changed nothing";
  }
  EXPECT_TRUE(readFile(kWork + "/fed/trajectories/ic.tum") ==
              readFile(kWork + "/a/trajectories/ic.tum"))
      << "IC has no map-offset state: the fixes must not reach it";
  auto m = readMetrics(kWork + "/fed/metrics.csv");
  for (const std::string f : {"mb3d", "mbcf"}) {
    const double fed = median(m["e_pos"][f]), own = median(m["e_pos"][f + "_own"]);
    std::printf("%s: median e_pos %.3f m with map fixes, %.3f m without\n", f.c_str(), fed, own);
    EXPECT_LE(fed, 1.25 * own) << f;
  }
  std::ifstream offsets(kWork + "/fed/online_offsets_mbcf.csv");
  std::string line;
  ASSERT_TRUE(std::getline(offsets, line));
  EXPECT_EQ(line.rfind("t,offset_x,offset_y,offset_z,", 0), 0u) << line;
  int rows = 0, anchored_rows = 0;
  while (std::getline(offsets, line)) {
    std::vector<double> v;
    std::stringstream row(line);
    std::string cell;
    while (std::getline(row, cell, ',')) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 14u) << line;
    for (double x : v) ASSERT_TRUE(std::isfinite(x)) << line;
    ++rows;
    if (v[10] < 5.0) ++anchored_rows;  // map-offset std below the unanchored placeholder
  }
  EXPECT_GE(rows, 100) << "1 Hz over a 150 s mission";
  EXPECT_GE(anchored_rows, 50) << "the map is anchored once it starts";
}

// A continued map's anchor sidecar reaches the fed filters; one of another frame is refused,
// naming the file, before anything is processed (it would shift the boat silently).
TEST_F(ProcessBag, MapFeedbackTakesTheAnchorSidecarAndRefusesOneOfAnotherFrame) {
  const std::string dir = kWork + "/continued";
  ASSERT_EQ(run("mkdir -p " + dir + " && cp " + kWork + "/a/map.pcd " + dir + "/map.pcd"), 0);
  asv_map_anchoring::AnchorRecord anchor;
  anchor.map_file = "map.pcd";
  anchor.frame_id = "odom";
  anchor.datum = "ENU 47.32023 8.553017 406.0";
  anchor.anchor_m = Eigen::Vector3d(0.2, -0.1, 0.0);
  anchor.covariance_m2 = Eigen::Matrix3d::Identity() * 0.25;
  anchor.sessions = {"a"};
  const std::string sidecar = asv_map_anchoring::anchorSidecarPath(dir + "/map.pcd");
  asv_map_anchoring::writeAnchorFile(sidecar, anchor);
  const std::string command = std::string(PROCESS_BAG_EXECUTABLE) + " --quiet --config " + kWork +
                              "/fed.yaml --input " + kWork + "/mission.bag --previous-map " + dir +
                              "/map.pcd --output " + dir;
  EXPECT_NE(run(command + "/out_odom > " + dir + "/odom.txt 2>&1"), 0);
  const std::string refused = readFile(dir + "/odom.txt");
  EXPECT_NE(refused.find(sidecar), std::string::npos) << refused;
  EXPECT_NE(refused.find("anchor of frame 'odom'"), std::string::npos) << refused;

  anchor.frame_id = "map";
  asv_map_anchoring::writeAnchorFile(sidecar, anchor);
  ASSERT_EQ(run(command + "/out > " + dir + "/out.txt 2>&1"), 0) << readFile(dir + "/out.txt");
  const std::string summary = readFile(dir + "/out/summary.md");
  EXPECT_NE(summary.find("anchor from `" + sidecar + "`: (0.2, -0.1, 0) m, std (0.5, 0.5, 0.5) m"),
            std::string::npos)
      << summary;
}

// Another boat's bag without thruster commands is processed, not refused: MB3D and MBCF estimate
// the thrust as an unknown force (model.thrust_commands false), said in the summary, and still
// beat the raw GPS (issue 17: horizontal median no worse, velocity >= 80 % below the GPS's).
TEST_F(ProcessBag, ABagWithoutThrusterCommandsRunsEveryFilterAndSaysSo) {
  const std::string bag_path = kWork + "/no_thrust.bag";
  {
    rosbag::Bag in(kWork + "/mission.bag", rosbag::bagmode::Read);
    rosbag::Bag out(bag_path, rosbag::bagmode::Write);
    std::size_t dropped = 0;
    for (const rosbag::MessageInstance& m : rosbag::View(in)) {
      if (m.getTopic() == "/thrusters/command") {
        ++dropped;
        continue;
      }
      out.write(m.getTopic(), m.getTime(), m, m.getConnectionHeader());
    }
    ASSERT_GT(dropped, 100u);
  }
  // The output's parent folders do not exist yet either: process_bag creates them (mkdir -p).
  const std::string dir = kWork + "/not_yet/there/no_thrust";
  const std::string log = kWork + "/no_thrust.txt";
  ASSERT_EQ(run(std::string(PROCESS_BAG_EXECUTABLE) + " --quiet --config " + config() +
                " --input " + bag_path + " --output " + dir + " > " + log + " 2>&1"),
            0)
      << readFile(log);
  const std::string summary = readFile(dir + "/summary.md");
  EXPECT_NE(summary.find("MB3D and MBCF estimate the thrust as an unknown force"),
            std::string::npos)
      << summary;
  EXPECT_EQ(summary.find("**Diverged**"), std::string::npos) << summary;
  EXPECT_NE(summary.find("## Map"), std::string::npos) << "the laser and map ran on MBCF's poses";
  auto m = readMetrics(dir + "/metrics.csv");
  auto with = readMetrics(kWork + "/a/metrics.csv");
  const double gps_pos = median(m["e_pos"]["gps"]), gps_vel = median(m["e_vel"]["gps"]);
  for (const std::string f : {"ic", "mb3d", "mbcf"}) {
    ASSERT_GT(m["e_pos"][f].size(), 1000u) << f;
    const double pos = median(m["e_pos"][f]), vel = median(m["e_vel"][f]);
    std::printf(
        "%-4s without thrust: median e_pos %.3f m (with %.3f, GPS %.3f), e_vel %.3f m/s "
        "(with %.3f, GPS %.3f); RMS roll %.2f, pitch %.2f, yaw %.2f deg\n",
        f.c_str(), pos, median(with["e_pos"][f]), gps_pos, vel, median(with["e_vel"][f]), gps_vel,
        rmsDeg(m["e_roll"][f]), rmsDeg(m["e_pitch"][f]), rmsDeg(m["e_yaw"][f]));
    EXPECT_LE(pos, 1.05 * gps_pos) << f;
    EXPECT_LE(vel, 0.2 * gps_vel) << f;
    EXPECT_LE(rmsDeg(m["e_roll"][f]), 0.75) << f;
    EXPECT_LE(rmsDeg(m["e_pitch"][f]), 0.75) << f;
    EXPECT_LE(rmsDeg(m["e_yaw"][f]), 2.0) << f;
  }
  // IC never used the thrust: it is the same run.
  EXPECT_EQ(readFile(dir + "/trajectories/ic.csv"), readFile(kWork + "/a/trajectories/ic.csv"));
}

// Rows of a trajectory CSV (t,x,y,z,...) as numbers.
std::vector<std::vector<double>> readCsv(const std::string& path) {
  std::vector<std::vector<double>> rows;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

// The same mission under another vessel's topic names and without /tf_static, its mountings
// given in inputs.static_transforms instead: the same estimates and map (issue 18, item 1).
TEST_F(ProcessBag, RenamedTopicsAndConfiguredMountingsGiveTheSameRun) {
  const std::map<std::string, std::string> renamed = {
      {"/imu/data", "/xsens/imu"},          {"/gps/fix", "/ublox/fix"},
      {"/compass/heading", "/hdg"},         {"/thrusters/command", "/cmd/thrust"},
      {"/laser/scan", "/hokuyo/scan"},      {"/laser/encoder", "/hokuyo/nod"},
      {"/ground_truth/odometry", "/truth"}, {"/ground_truth/prism", "/total_station"}};
  const std::string bag_path = kWork + "/renamed.bag";
  std::vector<std::string> mounts;
  {
    rosbag::Bag in(kWork + "/mission.bag", rosbag::bagmode::Read);
    rosbag::Bag out(bag_path, rosbag::bagmode::Write);
    for (const rosbag::MessageInstance& m : rosbag::View(in)) {
      if (m.getTopic() == "/tf_static") {
        for (const auto& t : m.instantiate<tf2_msgs::TFMessage>()->transforms) {
          double roll, pitch, yaw;
          const auto& r = t.transform.rotation;
          tf2::Matrix3x3(tf2::Quaternion(r.x, r.y, r.z, r.w)).getRPY(roll, pitch, yaw);
          char text[512];
          std::snprintf(text, sizeof(text), "%s %s %.17g %.17g %.17g %.17g %.17g %.17g",
                        t.header.frame_id.c_str(), t.child_frame_id.c_str(),
                        t.transform.translation.x, t.transform.translation.y,
                        t.transform.translation.z, yaw, pitch, roll);
          mounts.push_back(text);
        }
        continue;
      }
      const auto to = renamed.find(m.getTopic());
      out.write(to == renamed.end() ? m.getTopic() : to->second, m.getTime(), m,
                m.getConnectionHeader());
    }
  }
  ASSERT_GE(mounts.size(), 4u);
  std::string yaml = readFile(config());
  for (const auto& r : {std::make_pair("imu", "/imu/data"), std::make_pair("gps", "/gps/fix"),
                        std::make_pair("compass", "/compass/heading"),
                        std::make_pair("thrusters", "/thrusters/command"),
                        std::make_pair("laser_scan", "/laser/scan"),
                        std::make_pair("laser_encoder", "/laser/encoder"),
                        std::make_pair("truth_odometry", "/ground_truth/odometry"),
                        std::make_pair("truth_prism", "/ground_truth/prism")}) {
    yaml = replaced(yaml, std::string("  ") + r.first + ": " + r.second + " ",
                    std::string("  ") + r.first + ": " + renamed.at(r.second) + " ");
    ASSERT_FALSE(yaml.empty()) << config() << " has no inputs." << r.first << ": " << r.second;
  }
  std::string list = "\n";
  for (const std::string& t : mounts) list += "    - \"" + t + "\"\n";
  yaml = replaced(yaml, "static_transforms: []", "static_transforms:");
  ASSERT_FALSE(yaml.empty());
  const std::size_t end_of_line = yaml.find('\n', yaml.find("static_transforms:"));
  yaml.insert(end_of_line, list.substr(0, list.size() - 1));
  std::ofstream(kWork + "/renamed.yaml") << yaml;
  const std::string dir = kWork + "/renamed";
  ASSERT_EQ(
      run(std::string(PROCESS_BAG_EXECUTABLE) + " --quiet --config " + kWork +
          "/renamed.yaml --input " + bag_path + " --output " + dir + " > " + dir + ".txt 2>&1"),
      0)
      << readFile(dir + ".txt") << "\n"
      << yaml;
  // The mountings pass through yaw-pitch-roll text: equal to ~1e-16 rad, not bit for bit.
  for (const std::string f : {"ic", "mb3d", "mbcf"}) {
    const auto a = readCsv(kWork + "/a/trajectories/" + f + ".csv");
    const auto b = readCsv(dir + "/trajectories/" + f + ".csv");
    ASSERT_EQ(a.size(), b.size()) << f;
    ASSERT_GT(a.size(), 1000u) << f;
    double worst = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k)
      for (int c = 1; c <= 3; ++c) worst = std::max(worst, std::abs(a[k][c] - b[k][c]));
    EXPECT_LT(worst, 1e-6) << f << ": largest position difference " << worst << " m";
  }
  const auto rm = readMetrics(dir + "/metrics.csv");
  const auto am = readMetrics(kWork + "/a/metrics.csv");
  EXPECT_EQ(rm.at("e_pos").at("gps").size(), am.at("e_pos").at("gps").size());
  std::smatch a_reg, b_reg;
  const std::string a_summary = readFile(kWork + "/a/summary.md");
  const std::string b_summary = readFile(dir + "/summary.md");
  const std::regex accepted("registrations: ([0-9]+) accepted, ([0-9]+) rejected");
  ASSERT_TRUE(std::regex_search(a_summary, a_reg, accepted)) << a_summary;
  ASSERT_TRUE(std::regex_search(b_summary, b_reg, accepted)) << b_summary;
  EXPECT_EQ(a_reg[1], b_reg[1]);
  EXPECT_EQ(a_reg[2], b_reg[2]);
}

// A recording of another vehicle nobody here produced (../shared/data/real/README.md): IMU and
// GPS under other names, no compass, no thrusters, no /tf_static, another continent. The shipped
// example configuration runs all three filters on it; without truth they are judged next to the
// fixes (horizontal distance within the fixes' 0.9 m noise, smoother than the fixes).
TEST(ProcessBagReal, HuskyRecordingRunsEveryFilterWithTheExampleConfig) {
  const char* env = std::getenv("ASV_SHARED_DIR");
  const std::string bag =
      std::string(env ? env : ASV_SHARED_DIR_DEFAULT) + "/data/real/husky_parking_lot_gps_imu.bag";
  if (!std::ifstream(bag).good())
    GTEST_SKIP() << "real data not found at " << bag << " (set ASV_SHARED_DIR)";
  const std::string dir = kWork + "_husky";
  const std::string example =
      ros::package::getPath("launch_files") + "/config/examples/husky_parking_lot.yaml";
  ASSERT_EQ(run("rm -rf " + dir + " && " + PROCESS_BAG_EXECUTABLE + " --quiet --strict --config " +
                example + " --input " + bag + " --output " + dir + " > " + dir + ".txt 2>&1"),
            0)
      << readFile(dir + ".txt");
  const std::string summary = readFile(dir + "/summary.md");
  std::printf("%s\n", summary.c_str());
  EXPECT_NE(summary.find("aligned with the GPS course over ground"), std::string::npos);
  EXPECT_NE(summary.find("MB3D and MBCF estimate the thrust"), std::string::npos);
  std::smatch gps;
  const std::string number = "([0-9.]+)";
  ASSERT_TRUE(std::regex_search(summary, gps,
                                std::regex("\\| gps \\|  \\|  \\| " + number + " \\| " + number)))
      << summary;
  const double gps_dpos = std::stod(gps[1]), gps_dvel = std::stod(gps[2]);
  for (const std::string f : {"ic", "mb3d", "mbcf"}) {
    std::smatch row;
    ASSERT_TRUE(std::regex_search(summary, row,
                                  std::regex("\\| " + f + " \\| " + number + " \\| " + number +
                                             " \\| " + number + " \\| " + number + " \\|")))
        << f;
    EXPECT_LT(std::stod(row[1]), 0.9) << f << ": horizontal median distance to the fixes";
    EXPECT_LT(std::stod(row[3]), gps_dpos) << f << ": d_pos";
    EXPECT_LT(std::stod(row[4]), 0.5 * gps_dvel) << f << ": d_vel";
  }
}

TEST_F(ProcessBag, ADivergedFilterIsMarkedNotReportedAndFailsStrict) {
  // IC with a speed bound the boat exceeds (0.2 m/s instead of 30): every time it tracks it is
  // taken as diverged and reset, the way a filter whose state ran off would be.
  const std::string ic_yaml = kWork + "/ic_diverging.yaml";
  const std::string ic =
      replaced(readFile(ros::package::getPath("asv_estimation") + "/config/ic.yaml"),
               "max_speed_mps: 30.0", "max_speed_mps: 0.2 ");
  ASSERT_FALSE(ic.empty()) << "the shipped ic.yaml has no max_speed_mps: 30.0";
  std::ofstream(ic_yaml) << ic;
  const std::string headless = replaced(readFile(config()), "ic: \"\"", "ic: " + ic_yaml);
  ASSERT_FALSE(headless.empty()) << config() << " has no ic: \"\"";
  std::ofstream(kWork + "/diverging.yaml") << headless;
  const std::string dir = kWork + "/diverging";
  const std::string command = std::string(PROCESS_BAG_EXECUTABLE) + " --quiet --config " + kWork +
                              "/diverging.yaml --input " + kWork + "/mission.bag --output " + dir;
  ASSERT_EQ(run(command + " > " + dir + ".txt 2>&1"), 0) << readFile(dir + ".txt");
  const std::string summary = readFile(dir + "/summary.md");
  EXPECT_NE(summary.find("**Diverged**"), std::string::npos) << summary;
  EXPECT_NE(summary.find("- ic diverged "), std::string::npos) << summary;
  EXPECT_NE(summary.find("above frontend.max_speed_mps (0.2)"), std::string::npos) << summary;
  EXPECT_NE(summary.find("| ic | diverged | diverged |"), std::string::npos)
      << "no median of a diverged filter:\n"
      << summary;
  EXPECT_EQ(summary.find("- mbcf diverged"), std::string::npos) << summary;
  EXPECT_EQ(summary.find("| mbcf | diverged"), std::string::npos) << summary;
  // --strict: the same results, and the exit status says a filter diverged.
  EXPECT_EQ(run(command + "_strict --strict > " + dir + "_strict.txt 2>&1"), 3);
  EXPECT_NE(readFile(dir + "_strict.txt").find("--strict: diverged: ic"), std::string::npos)
      << readFile(dir + "_strict.txt");
  const std::string strict_summary = readFile(dir + "_strict/summary.md");  // title: its folder
  EXPECT_EQ(strict_summary.substr(strict_summary.find('\n')), summary.substr(summary.find('\n')));
  // The shipped configuration: no divergence on the mission.
  EXPECT_EQ(readFile(kWork + "/a/summary.md").find("**Diverged**"), std::string::npos);
}

TEST_F(ProcessBag, RefusesFixesFarFromTheDatumNamingTheKey) {
  // The estimators' datum left 50 km north of where the boat works: every fix refused, and the
  // run fails naming the keys to set (before, the model filters diverged without a word).
  std::string headless = readFile(config());
  for (const std::string kind : {"ic", "mb3d", "mbcf"}) {
    const std::string yaml = kWork + "/far_" + kind + ".yaml";
    const std::string text =
        replaced(readFile(ros::package::getPath("asv_estimation") + "/config/" + kind + ".yaml"),
                 "datum_latitude_deg: 47.32023", "datum_latitude_deg: 47.77023");
    ASSERT_FALSE(text.empty()) << kind << ".yaml has no datum_latitude_deg: 47.32023";
    std::ofstream(yaml) << text;
    headless = replaced(headless, kind + ": \"\"", kind + ": " + yaml);
    ASSERT_FALSE(headless.empty());
  }
  std::ofstream(kWork + "/far.yaml") << headless;
  const std::string dir = kWork + "/far";
  EXPECT_EQ(run(std::string(PROCESS_BAG_EXECUTABLE) + " --quiet --config " + kWork +
                "/far.yaml --input " + kWork + "/mission.bag --output " + dir + " > " + dir +
                ".txt 2>&1"),
            1);
  const std::string out = readFile(dir + ".txt");
  EXPECT_NE(out.find("every GPS fix was refused"), std::string::npos) << out;
  EXPECT_NE(out.find("m from the datum (world_frame.max_datum_distance_m 5000)"), std::string::npos)
      << out;
  EXPECT_NE(out.find("datum_latitude_deg"), std::string::npos) << out;
}

TEST_F(ProcessBag, ABagCutShortGetsTheReindexHint) {
  // The first 20 MB of the mission: what a recorder killed part way leaves (no index).
  const std::string cut = kWork + "/cut_short.bag";
  {
    std::ifstream in(kWork + "/mission.bag", std::ios::binary);
    std::vector<char> head(20u << 20);
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    ASSERT_EQ(in.gcount(), static_cast<std::streamsize>(head.size()));
    std::ofstream(cut, std::ios::binary).write(head.data(), in.gcount());
  }
  const std::string dir = kWork + "/cut_short";
  EXPECT_EQ(run(std::string(PROCESS_BAG_EXECUTABLE) + " --quiet --config " + config() +
                " --input " + cut + " --output " + dir + " > " + dir + ".txt 2>&1"),
            1);
  const std::string out = readFile(dir + ".txt");
  EXPECT_NE(out.find("cannot read bag " + cut), std::string::npos) << out;
  EXPECT_NE(out.find("`rosbag reindex " + cut + "`"), std::string::npos) << out;
  // The hint holds: reindexed, the first 43 s of the mission are processed.
  ASSERT_EQ(run("rosbag reindex " + cut + " > " + dir + "_reindex.txt 2>&1"), 0)
      << readFile(dir + "_reindex.txt");
  EXPECT_TRUE(std::ifstream(kWork + "/cut_short.orig.bag").good());
  EXPECT_EQ(run(std::string(PROCESS_BAG_EXECUTABLE) + " --quiet --config " + config() +
                " --input " + cut + " --output " + dir + " > " + dir + ".txt 2>&1"),
            0)
      << readFile(dir + ".txt");
  EXPECT_TRUE(std::ifstream(dir + "/summary.md").good());
}

// Files left in a folder that a run must not leave: partial bags and atomic-writer temporaries.
std::vector<std::string> leftovers(const std::string& dir) {
  const std::string list = dir + ".leftovers";
  run("find " + dir + " -name '*.partial' -o -name '*.tmp.*' > " + list + " 2>/dev/null");
  std::vector<std::string> files;
  std::ifstream in(list);
  for (std::string line; std::getline(in, line);) files.push_back(line);
  return files;
}

// A disk that fills during the run, as a file-size limit (RLIMIT_FSIZE with SIGXFSZ ignored: the
// writes fail with EFBIG as they would with ENOSPC, without mounting a small file system): a
// non-zero exit naming the file and the reason, no partial file left, the folder's manifest says
// the run is incomplete and why, and a map continued in place is the previous one, intact.
TEST_F(ProcessBag, AFullDiskFailsWithTheReasonLosingNothing) {
  auto limited = [&](const std::string& args, const std::string& log) {
    return run("sh -c \"ulimit -f 2048; trap '' XFSZ; exec " + std::string(PROCESS_BAG_EXECUTABLE) +
               " --quiet " + args + "\" > " + log + " 2>&1");
  };
  // While output.bag is written (2 MB: the bag of this mission is ~40 MB).
  const std::string dir = kWork + "/full_bag";
  EXPECT_EQ(limited("--config " + config() + " --input " + kWork + "/mission.bag --output " + dir,
                    dir + ".txt"),
            1);
  const std::string out = readFile(dir + ".txt");
  EXPECT_NE(out.find("cannot write the output bag"), std::string::npos) << out;
  EXPECT_NE(out.find("File too large"), std::string::npos) << out;
  EXPECT_TRUE(leftovers(dir).empty()) << leftovers(dir).front();
  const std::string manifest = readFile(dir + "/manifest.yaml");
  EXPECT_NE(manifest.find("complete: false"), std::string::npos) << manifest;
  EXPECT_NE(manifest.find("cannot write the output bag"), std::string::npos) << manifest;

  // While the map is written, continued in its own folder (no output bag).
  const std::string in_place = kWork + "/full_map";
  ASSERT_EQ(run("rm -rf " + in_place + " && mkdir -p " + in_place + " && cp " + kWork +
                "/a/map.pcd " + in_place + "/map.pcd"),
            0);
  const std::string no_bag = replaced(readFile(config()), "write_bag: true", "write_bag: false");
  ASSERT_FALSE(no_bag.empty());
  std::ofstream(kWork + "/no_bag.yaml") << no_bag;
  const std::string map_before = readFile(in_place + "/map.pcd");
  ASSERT_GT(map_before.size(), 2048u * 1024u) << "the map must be larger than the limit";
  EXPECT_EQ(limited("--config " + kWork + "/no_bag.yaml --input " + kWork + "/mission.bag " +
                        "--previous-map " + in_place + "/map.pcd --output " + in_place,
                    in_place + ".txt"),
            1);
  const std::string map_out = readFile(in_place + ".txt");
  EXPECT_NE(map_out.find("File too large"), std::string::npos) << map_out;
  EXPECT_TRUE(leftovers(in_place).empty()) << leftovers(in_place).front();
  EXPECT_EQ(readFile(in_place + "/map.pcd"), map_before) << "the previous map was touched";
  EXPECT_NE(readFile(in_place + "/manifest.yaml").find("complete: false"), std::string::npos);
  // ... and it still loads: the same run without the limit continues it.
  EXPECT_EQ(run(std::string(PROCESS_BAG_EXECUTABLE) + " --quiet --config " + kWork +
                "/no_bag.yaml --input " + kWork + "/mission.bag --previous-map " + in_place +
                "/map.pcd --output " + in_place + " > " + in_place + "_again.txt 2>&1"),
            0)
      << readFile(in_place + "_again.txt");
  EXPECT_NE(readFile(in_place + "/manifest.yaml").find("complete: true"), std::string::npos);
}

// SIGKILL at several points of a run: the folder is absent, empty, or its manifest says the run
// is incomplete, unless the run had finished (then complete, with its files listed).
TEST_F(ProcessBag, AKilledRunLeavesAFolderThatSaysSo) {
  for (const char* after_s : {"0.3", "1", "2", "3.5"}) {
    const std::string dir = kWork + "/killed_" + after_s;
    const int status = run("timeout -s KILL " + std::string(after_s) + " " +
                           PROCESS_BAG_EXECUTABLE + " --quiet --config " + config() + " --input " +
                           kWork + "/mission.bag --output " + dir + " > " + dir + ".txt 2>&1");
    const std::string manifest = readFile(dir + "/manifest.yaml");
    if (status == 0) {
      EXPECT_NE(manifest.find("complete: true"), std::string::npos) << after_s << manifest;
      EXPECT_NE(manifest.find("\"summary.md\""), std::string::npos) << manifest;
      continue;
    }
    EXPECT_EQ(status, 137) << "killed after " << after_s << " s: " << readFile(dir + ".txt");
    std::printf("killed after %s s: %s\n", after_s,
                manifest.empty() ? "no manifest" : "manifest says incomplete");
    if (manifest.empty()) {
      EXPECT_NE(run("ls -A " + dir + " 2>/dev/null | grep -q ."), 0)
          << dir << " holds files but no manifest";
    } else {
      EXPECT_NE(manifest.find("complete: false"), std::string::npos) << after_s << manifest;
    }
  }
}

TEST(ProcessBagInput, RefusesABagWithoutGpsNamingTheTopic) {
  const std::string dir = kWork + "_refuse";
  ASSERT_EQ(run("rm -rf " + dir + " && mkdir -p " + dir), 0);
  {
    rosbag::Bag bag(dir + "/imu_only.bag", rosbag::bagmode::Write);
    sensor_msgs::Imu imu;
    imu.header.stamp = ros::Time(100.0);
    imu.header.frame_id = "imu_link";
    bag.write("/imu/data", imu.header.stamp, imu);
  }
  EXPECT_NE(
      run(std::string(PROCESS_BAG_EXECUTABLE) + " --quiet --config " + config() + " --input " +
          dir + "/imu_only.bag --output " + dir + "/out > " + dir + "/log.txt 2>&1"),
      0);
  EXPECT_NE(readFile(dir + "/log.txt").find("/gps/fix"), std::string::npos)
      << readFile(dir + "/log.txt");
  EXPECT_NE(
      run(std::string(PROCESS_BAG_EXECUTABLE) + " --quiet --config " + config() + " --input " +
          dir + "/missing.bag --output " + dir + "/out2 > " + dir + "/log2.txt 2>&1"),
      0);
  EXPECT_NE(readFile(dir + "/log2.txt").find("missing.bag"), std::string::npos);
}

}  // namespace
