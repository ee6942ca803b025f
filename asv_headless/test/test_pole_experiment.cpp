// The paper's pole experiment (Sec. 3.2, Fig. 6) end to end, as a user runs it: the drifting
// scenario (thrusters off, ~+-5 deg rocking, the reflective pole 9-12 m ahead) simulated,
// the three estimators run headless by process_bag, and pole_experiment assembling the same scans
// with MBCF's attitude, with the 2D baseline (MBCF without roll and pitch) and with the truth.
// As in the paper the boat's position comes from the theodolite's prism track
// (/ground_truth/prism, 2 mm noise) for every source, so the figures compare attitudes only.
// Asserted per seed: >= 40 sweeps see the pole, MBCF's median inclination <= 1 deg and below the
// baseline's. The issue's "line RMS <= 1/3 of the baseline's" is printed: the returns spread
// across the 10 cm pole's radius put a ~3.1 cm floor under the RMS that even the truth does not
// go below (truth / baseline ~0.9), see the asv_laser_assembler README.
#include <gtest/gtest.h>
#include <ros/package.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

const std::string kWork = ::testing::TempDir() + "asv_pole_experiment_test";
constexpr double kDurationS = 100.0;  // [s] >= 40 sweeps of 2 s
constexpr int kMinSweeps = 40;

int run(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Box {
  int count = 0;
  double median = 0.0;
};

// "source/metric" -> count and median, from pole_summary.csv.
std::map<std::string, Box> readSummary(const std::string& path) {
  std::map<std::string, Box> boxes;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // source,metric,count,min,q1,median,q3,max,mean
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::vector<std::string> cells;
    std::string cell;
    while (std::getline(row, cell, ',')) cells.push_back(cell);
    if (cells.size() != 9) continue;
    boxes[cells[0] + "/" + cells[1]] = Box{std::stoi(cells[2]), std::stod(cells[5])};
  }
  return boxes;
}

// Headless configuration: the estimators only (the pole experiment assembles the scans itself).
std::string estimatorsOnlyConfig() {
  const std::string path = kWork + "/headless.yaml";
  std::string text = readFile(ros::package::getPath("launch_files") + "/config/headless.yaml");
  for (const std::string section : {"laser:", "map:"}) {
    const std::size_t at = text.find("\n" + section);
    const std::size_t key = text.find("enabled: true", at);
    if (at == std::string::npos || key == std::string::npos) return "";
    text.replace(key, 13, "enabled: false");
  }
  std::ofstream(path) << text;
  return path;
}

class PoleExperiment : public ::testing::TestWithParam<int> {};

TEST_P(PoleExperiment, MbcfAttitudeStandsThePoleUpWithinOneDegree) {
  const int seed = GetParam();
  const std::string dir = kWork + "/seed" + std::to_string(seed);
  ASSERT_EQ(run("mkdir -p " + dir), 0);
  const std::string config = estimatorsOnlyConfig();
  ASSERT_FALSE(config.empty()) << "launch_files/config/headless.yaml has no laser/map enabled keys";
  const std::string scenario =
      ros::package::getPath("asv_simulation") + "/config/scenarios/pole_drift.yaml";
  const std::string bag = dir + "/mission.bag";
  ASSERT_EQ(run("rosrun asv_simulation simulate_mission --scenario " + scenario + " --duration " +
                std::to_string(kDurationS) + " --seed " + std::to_string(seed) + " --output " +
                bag + " > " + dir + "/sim.txt 2>&1"),
            0)
      << readFile(dir + "/sim.txt");
  ASSERT_EQ(run(std::string(PROCESS_BAG_EXECUTABLE) + " --quiet --config " + config + " --input " +
                bag + " --output " + dir + " > " + dir + "/process.txt 2>&1"),
            0)
      << readFile(dir + "/process.txt");
  // Intensity threshold between the tape (20000) and the brightest other surface of the scene.
  const std::string est = dir + "/output.bag";
  const std::string assembler =
      ros::package::getPath("asv_laser_assembler") + "/config/assembler.yaml";
  const int status =
      run("rosrun asv_laser_assembler pole_experiment --bag " + bag + " --config " + assembler +
          " --min-intensity 7746 --prism-topic /ground_truth/prism" +
          " --source baseline_2d=odom:/mbcf/odometry@" + est + ":flat" +
          " --source mbcf=odom:/mbcf/odometry@" + est +
          " --source ground_truth=odom:/ground_truth/odometry --out-dir " + dir +
          " --baseline baseline_2d --max-rms-ratio 1.0 --max-median-inclination-deg 1.0" +
          " --min-sweeps " + std::to_string(kMinSweeps) + " > " + dir + "/pole.txt 2>&1");
  const std::string log = readFile(dir + "/pole.txt");
  std::printf("[seed %d]\n%s", seed, log.c_str());
  EXPECT_EQ(status, 0) << "the pole check failed (exit 3) or could not run";
  const std::map<std::string, Box> s = readSummary(dir + "/pole_summary.csv");
  for (const char* key :
       {"baseline_2d/inclination_deg", "mbcf/inclination_deg", "ground_truth/inclination_deg",
        "baseline_2d/rms_m", "mbcf/rms_m", "ground_truth/rms_m"}) {
    ASSERT_EQ(s.count(key), 1u) << key << " missing from pole_summary.csv";
  }
  const Box& mbcf = s.at("mbcf/inclination_deg");
  const Box& baseline = s.at("baseline_2d/inclination_deg");
  EXPECT_GE(mbcf.count, kMinSweeps);
  EXPECT_LE(mbcf.median, 1.0);
  EXPECT_LT(mbcf.median, baseline.median);
  const double rms_ratio = s.at("mbcf/rms_m").median / s.at("baseline_2d/rms_m").median;
  const double truth_ratio = s.at("ground_truth/rms_m").median / s.at("baseline_2d/rms_m").median;
  std::printf(
      "[seed %d] median inclination: baseline %.2f deg, MBCF %.2f deg, truth %.2f deg; median line "
      "RMS: MBCF / baseline %.2f (%s the issue's 1/3), truth / baseline %.2f (the pole's floor)\n",
      seed, baseline.median, mbcf.median, s.at("ground_truth/inclination_deg").median, rms_ratio,
      rms_ratio <= 1.0 / 3.0 ? "meets" : "NOT MET:", truth_ratio);
  EXPECT_LE(s.at("mbcf/rms_m").median, s.at("baseline_2d/rms_m").median);
}

INSTANTIATE_TEST_SUITE_P(Seeds, PoleExperiment, ::testing::Values(1, 2, 3));

}  // namespace
