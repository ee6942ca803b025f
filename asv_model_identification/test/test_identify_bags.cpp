// End-to-end on bags written at test time by asv_simulation's simulate_mission in its TEST-ONLY
// linear Fossen mode: (a) parameters that differ from Table 1 are recovered; (b) with the true
// damping 1.5 x Table 1, the fitted model lowers MB3D's median velocity error (paper Eq. 6).
#include "bag_recording.h"

#include "asv_model_identification/identifier.h"
#include "asv_model_identification/model_yaml.h"

#include <asv_common/strict_config.h>
#include <asv_estimation/frames.h>
#include <asv_estimation/ros/estimator_adapter.h>
#include <asv_estimation/ros/static_mounts.h>
#include <asv_evaluation/metrics.h>
#include <asv_evaluation/ros/conversions.h>
#include <asv_evaluation/statistics.h>
#include <asv_evaluation/trajectory.h>
#include <asv_msgs/CompassHeading.h>
#include <asv_msgs/ThrusterCommand.h>
#include <asv_simulation/scenario.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <tf2_msgs/TFMessage.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

namespace asv_model_identification {
namespace {

namespace frames = asv_estimation::frames;

const std::string kScenario = ASV_LINEAR_SCENARIO;
constexpr double kDurationS = 200.0;

std::string& tempDirName() {
  static std::string dir;
  return dir;
}

std::string tempDir() {
  std::string& dir = tempDirName();
  if (dir.empty()) {
    char t[] = "/tmp/asv_ident_bags_XXXXXX";
    const char* made = mkdtemp(t);
    if (made == nullptr) throw std::runtime_error("cannot create a temporary directory in /tmp");
    dir = made;
  }
  return dir;
}

/// The bags are shared by the tests of this binary and removed after the last one.
class RemoveBagsAtExit : public ::testing::Environment {
 public:
  void TearDown() override {
    if (!tempDirName().empty()) {
      const std::string cmd = "rm -rf '" + tempDirName() + "'";
      if (std::system(cmd.c_str()) != 0)
        std::fprintf(stderr, "could not remove %s\n", tempDirName().c_str());
    }
  }
};
::testing::Environment* const kRemoveBags =
    ::testing::AddGlobalTestEnvironment(new RemoveBagsAtExit);

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void replaceLine(std::string* text, const std::string& key_start, const std::string& line) {
  const std::size_t at = text->find(key_start);
  ASSERT_NE(at, std::string::npos) << key_start;
  const std::size_t end = text->find('\n', at);
  text->replace(at, end - at, line);
}

/// Writes the scenario, simulates it and returns the bag path (cached per name).
std::string simulate(const std::string& name, const std::string& scenario_text) {
  const std::string yaml = tempDir() + "/" + name + ".yaml";
  const std::string bag = tempDir() + "/" + name + ".bag";
  if (access(bag.c_str(), R_OK) == 0) return bag;
  std::ofstream(yaml) << scenario_text;
  const std::string cmd = std::string(ASV_SIMULATE_MISSION) + " --scenario " + yaml + " --output " +
                          bag + " --duration " + std::to_string(kDurationS) + " > " + tempDir() +
                          "/" + name + ".log 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << cmd << "\n" << readText(tempDir() + "/" + name + ".log");
  return bag;
}

/// Estimator model with the scenario's thruster geometry and the given Table 1 parameters.
asv_estimation::BoatModelParams modelFor(const asv_simulation::Scenario& s,
                                         const ParameterVector& p) {
  asv_estimation::BoatModelParams m = withParameters(asv_estimation::BoatModelParams(), p);
  m.mass_kg = s.vessel.mass_kg;
  m.thrusters.clear();
  for (const asv_simulation::ThrusterParameters& t : s.vessel.thrusters) {
    asv_estimation::ThrusterGeometry g;
    g.name = t.name;
    g.position_frd = frames::frdFromFlu(t.position_base_m);
    g.direction_frd = frames::frdFromFlu(t.direction_base);
    m.thrusters.push_back(g);
  }
  return m;
}

ParameterVector truthOf(const asv_simulation::Scenario& s) {
  const asv_simulation::LinearFossenParameters& lf = s.vessel.linear_fossen;
  ParameterVector p;
  p << lf.damping, lf.inertia_kgm2, lf.restoring;
  return p;
}

IdentificationOptions testOptions() {
  IdentificationOptions o;  // the defaults of config/identification.yaml
  o.window_s = 2.0;
  o.window_stride_s = 2.0;
  return o;
}

TEST(IdentifyBags, LinearBoatParametersAreRecoveredWithinTenPercent) {
  const asv_simulation::Scenario scenario = asv_simulation::loadScenarioFile(kScenario);
  ASSERT_EQ(scenario.vessel.model, asv_simulation::VesselModel::kLinearFossen);
  const std::string bag = simulate("linear", readText(kScenario));
  const ParameterVector truth = truthOf(scenario);
  const asv_estimation::BoatModelParams prior =
      modelFor(scenario, parametersOf(asv_estimation::BoatModelParams()));
  BagReadReport report;
  const Recording data = readTruthRecording(bag, prior, &report);
  EXPECT_EQ(report.rejected_thrust, 0u);
  const IdentificationResult result = identifyModel(data, prior, testOptions());
  std::printf("%s", result.summary.c_str());
  for (int i = 0; i < kParameterCount; ++i) {
    std::printf("%-8s true %9.4g fitted %9.4g +- %-9.3g (%+6.2f %%) %s\n", parameterName(i),
                truth(i), result.fitted(i), result.standard_deviation(i),
                100.0 * (result.fitted(i) / truth(i) - 1.0),
                result.determined[i] ? "determined" : "undetermined");
  }
  // The zig-zag excites surge, sway and yaw (thrust, differential thrust, turning) and pitch (the
  // thrust line is 5 cm below the CoG) directly; heave and roll move only through the Coriolis
  // terms (m (p v - q u), (I_psi - I_theta) q r), which on noise-free truth is still enough.
  for (int i = 0; i < kParameterCount; ++i) {
    EXPECT_TRUE(result.determined[i]) << parameterName(i) << " should be excited by the mission";
    EXPECT_NEAR(result.fitted(i), truth(i), 0.10 * truth(i)) << parameterName(i);
  }
}

/// MB3D over the bag through asv_estimation::EstimatorAdapter, the code path of the nodelets and
/// of process_bag: the shipped mb3d.yaml with `model` as its model section, mountings from the
/// bag's /tf_static.
struct FilterRun {
  asv_evaluation::Trajectory estimate{"mb3d"};
  asv_evaluation::Trajectory truth{"truth"};
};

FilterRun runMb3d(const std::string& bag_path, const asv_estimation::BoatModelParams& model,
                  const std::string& config_name) {
  const std::string config = tempDir() + "/" + config_name + ".yaml";
  writeFileAtomically(
      config, replaceModelSection(readFile(std::string(ASV_ESTIMATION_CONFIG_DIR) + "/mb3d.yaml"),
                                  modelSectionYaml(model, "model under test")));
  rosbag::Bag bag;
  bag.open(bag_path, rosbag::bagmode::Read);
  asv_estimation::StaticMounts mounts;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery("/tf_static")))
    if (const auto tf = m.instantiate<tf2_msgs::TFMessage>()) mounts.add(*tf);
  asv_estimation::EstimatorAdapter adapter("mb3d", config, mounts.asLookup());
  FilterRun run;
  auto drain = [&]() {
    while (const nav_msgs::OdometryPtr odom = adapter.takeOdometry())
      run.estimate.append(asv_evaluation::trajectorySampleFromOdometry(*odom));
  };
  rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{
                             "/imu/data", "/gps/fix", "/compass/heading", "/thrusters/command",
                             "/ground_truth/odometry"}));
  for (const rosbag::MessageInstance& m : view) {
    if (const auto imu = m.instantiate<sensor_msgs::Imu>()) {
      EXPECT_TRUE(adapter.onImu(*imu)) << adapter.lastMountError();
    } else if (const auto gps = m.instantiate<sensor_msgs::NavSatFix>()) {
      EXPECT_TRUE(adapter.onGps(*gps)) << adapter.lastMountError();
    } else if (const auto compass = m.instantiate<asv_msgs::CompassHeading>()) {
      EXPECT_TRUE(adapter.onCompass(*compass)) << adapter.lastMountError();
    } else if (const auto cmd = m.instantiate<asv_msgs::ThrusterCommand>()) {
      adapter.onThrust(*cmd);
    } else if (const auto odom = m.instantiate<nav_msgs::Odometry>()) {
      run.truth.append(asv_evaluation::trajectorySampleFromOdometry(*odom));
    }
    drain();
  }
  adapter.flush();
  drain();
  return run;
}

double medianVelocityError(const FilterRun& run) {
  asv_evaluation::AlignmentOptions align;
  const asv_evaluation::MetricSeries e =
      asv_evaluation::velocityError(run.estimate, run.truth, align);
  EXPECT_GT(e.size(), 1000u);
  return asv_evaluation::summarize(e.value).median;
}

TEST(IdentifyBags, FittedModelLowersMb3dVelocityErrorWhenTheDampingIsOneAndAHalfTable1) {
  std::string text = readText(kScenario);
  const asv_estimation::BoatModelParams table1;
  const Eigen::Matrix<double, 6, 1> damping = 1.5 * table1.damping;
  char line[256];
  std::snprintf(line, sizeof(line), "    damping: [%g, %g, %g, %g, %g, %g]", damping(0), damping(1),
                damping(2), damping(3), damping(4), damping(5));
  replaceLine(&text, "    damping: [", line);
  replaceLine(&text, "    inertia: [", "    inertia: [5.0, 2.0, 190.0]");
  replaceLine(&text, "    restoring: [", "    restoring: [600.0, 70.0, 70.0]");
  const asv_simulation::Scenario scenario = asv_simulation::loadScenarioText(text, "damped.yaml");
  EXPECT_DOUBLE_EQ(scenario.vessel.linear_fossen.damping(0), 120.0);
  const std::string bag = simulate("damped", text);

  const asv_estimation::BoatModelParams prior = modelFor(scenario, parametersOf(table1));
  const Recording data = readTruthRecording(bag, prior, nullptr);
  const IdentificationResult result = identifyModel(data, prior, testOptions());
  std::printf("%s", result.summary.c_str());
  const ParameterVector truth = truthOf(scenario);
  for (int i = 0; i < kParameterCount; ++i) {
    std::printf("%-8s true %9.4g Table 1 %9.4g used %9.4g\n", parameterName(i), truth(i),
                parametersOf(table1)(i), parametersOf(result.model)(i));
  }
  const double before = medianVelocityError(runMb3d(bag, prior, "mb3d_table1"));
  const double after = medianVelocityError(runMb3d(bag, result.model, "mb3d_identified"));
  std::printf("MB3D median velocity error (Eq. 6): Table 1 %.4f m/s, identified %.4f m/s\n", before,
              after);
  EXPECT_LT(after, before);
}

TEST(IdentifyBags, CommandWritesALoadableModelAndAFullConfig) {
  const std::string bag = simulate("linear", readText(kScenario));
  const std::string base = tempDir() + "/mb3d_linear.yaml";
  // The scenario's thruster line is 5 cm below the CoG: start from mb3d.yaml with that geometry.
  std::string base_text = readFile(std::string(ASV_ESTIMATION_CONFIG_DIR) + "/mb3d.yaml");
  replaceLine(&base_text,
              "    positions_flu_m:", "    positions_flu_m: [-1.1, 0.5, -0.05, -1.1, -0.5, -0.05]");
  std::ofstream(base) << base_text;
  const std::string out = tempDir() + "/model.yaml";
  const std::string full = tempDir() + "/mb3d_identified.yaml";
  const std::string cmd = std::string(ASV_IDENTIFY_MODEL) + " --bag " + bag + " --output " + out +
                          " --base-config " + base + " --full-config-output " + full + " > " +
                          tempDir() + "/identify.log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << readText(tempDir() + "/identify.log");
  std::printf("%s", readText(tempDir() + "/identify.log").c_str());
  const asv_estimation::BoatModelParams model = parseModelSection(readFile(out));
  EXPECT_NEAR(model.damping(0), 100.0, 10.0);
  asv_common::StrictConfig config = asv_common::StrictConfig::fromFile(full);
  const asv_estimation::Mb3dParams loaded = asv_estimation::loadMb3dParams(config);
  asv_estimation::loadOutputParams(config);
  EXPECT_NO_THROW(config.finish());
  EXPECT_DOUBLE_EQ(loaded.model.damping(0), model.damping(0));

  // Missing topics and unreadable bags are named.
  const std::string empty_bag = tempDir() + "/empty.bag";
  { rosbag::Bag b(empty_bag, rosbag::bagmode::Write); }
  const std::string bad = std::string(ASV_IDENTIFY_MODEL) + " --bag " + empty_bag + " --output " +
                          out + " > " + tempDir() + "/bad.log 2>&1";
  EXPECT_NE(std::system(bad.c_str()), 0);
  EXPECT_NE(readText(tempDir() + "/bad.log").find("/ground_truth/odometry"), std::string::npos);
  std::ofstream(tempDir() + "/corrupt.bag") << "not a bag";
  const std::string corrupt = std::string(ASV_IDENTIFY_MODEL) + " --bag " + tempDir() +
                              "/corrupt.bag --output " + out + " > " + tempDir() +
                              "/corrupt.log 2>&1";
  EXPECT_NE(std::system(corrupt.c_str()), 0);
  EXPECT_NE(readText(tempDir() + "/corrupt.log").find("cannot open bag"), std::string::npos);
  const std::string absurd = std::string(ASV_IDENTIFY_MODEL) + " --bag " + bag + " --output " +
                             out + " --window -2 > " + tempDir() + "/absurd.log 2>&1";
  EXPECT_NE(std::system(absurd.c_str()), 0);
  EXPECT_NE(readText(tempDir() + "/absurd.log").find("--window"), std::string::npos);
  // The model file was not touched by the failed runs.
  EXPECT_NO_THROW(parseModelSection(readFile(out)));
}

}  // namespace
}  // namespace asv_model_identification
