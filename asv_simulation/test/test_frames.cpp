// Frame conventions against REP-103 facts, and the rocking of the shipped wavy scenarios.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "asv_simulation/frames.h"
#include "asv_simulation/shore_scene.h"
#include "asv_simulation/simulator.h"
#include "test_helpers.h"

using namespace asv_simulation;
using namespace asv_simulation::frames;

TEST(Frames, HeadingZeroIsNorthWhichIsPlusYInMap) {
  // A boat whose forward axis points along map +y (north) has ENU yaw pi/2, compass heading 0.
  const Eigen::Quaterniond facing_north = quaternionFromEulerZyx(0.0, 0.0, kPi / 2.0);
  EXPECT_NEAR((facing_north * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0,
              1e-12);
  EXPECT_NEAR(compassHeadingFromEnuYaw(eulerZyxFromQuaternion(facing_north).z()), 0.0, 1e-12);
  // East: ENU yaw 0 = heading +pi/2 (clockwise from north); west: heading -pi/2; south: -pi.
  EXPECT_NEAR(compassHeadingFromEnuYaw(0.0), kPi / 2.0, 1e-12);
  EXPECT_NEAR(compassHeadingFromEnuYaw(kPi), -kPi / 2.0, 1e-12);
  EXPECT_NEAR(compassHeadingFromEnuYaw(-kPi / 2.0), -kPi, 1e-12);  // [-pi, pi)
  for (double yaw = -3.1; yaw < 3.1; yaw += 0.1) {
    EXPECT_NEAR(wrapToPi(compassHeadingFromEnuYaw(yaw) - (kPi / 2.0 - yaw)), 0.0, 1e-12);
    EXPECT_NEAR(wrapToPi(enuYawFromCompassHeading(compassHeadingFromEnuYaw(yaw)) - yaw), 0.0,
                1e-12);
  }
}

TEST(Frames, PositiveYawRateTurnsLeftInFlu) {
  // base_link is FLU: +z up, so a positive yaw rate turns the bow towards +y (left, port).
  const Eigen::Quaterniond start = quaternionFromEulerZyx(0.0, 0.0, 0.0);
  const Eigen::Quaterniond after =
      start * Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d bow = after * Eigen::Vector3d::UnitX();
  EXPECT_GT(bow.y(), 0.0);
  // Seen on the compass, turning left decreases the heading.
  EXPECT_LT(compassHeadingFromEnuYaw(eulerZyxFromQuaternion(after).z()),
            compassHeadingFromEnuYaw(eulerZyxFromQuaternion(start).z()));
  // Positive roll lowers the starboard (-y) side; positive pitch lowers the bow (REP-103, FLU).
  EXPECT_LT((quaternionFromEulerZyx(0.1, 0.0, 0.0) * Eigen::Vector3d(0, -1, 0)).z(), 0.0);
  EXPECT_LT((quaternionFromEulerZyx(0.0, 0.1, 0.0) * Eigen::Vector3d(1, 0, 0)).z(), 0.0);
}

TEST(Frames, NedFrdConversionsAreTheKnownPermutations) {
  EXPECT_EQ(enuToNed(Eigen::Vector3d(1, 2, 3)), Eigen::Vector3d(2, 1, -3));
  EXPECT_EQ(nedToEnu(enuToNed(Eigen::Vector3d(1, 2, 3))), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(fluToFrd(Eigen::Vector3d(1, 2, 3)), Eigen::Vector3d(1, -2, -3));
  EXPECT_EQ(frdToFlu(fluToFrd(Eigen::Vector3d(1, 2, 3))), Eigen::Vector3d(1, 2, 3));
  // Euler round trip (ZYX).
  const Eigen::Vector3d rpy(0.1, -0.2, 2.5);
  EXPECT_NEAR(
      (eulerZyxFromQuaternion(quaternionFromEulerZyx(rpy.x(), rpy.y(), rpy.z())) - rpy).norm(), 0.0,
      1e-12);
  EXPECT_NEAR(wrapToPi(kPi), -kPi, 1e-12);
  EXPECT_NEAR(wrapToPi(-kPi), -kPi, 1e-12);
  EXPECT_NEAR(wrapToPi(7.0), 7.0 - 2.0 * kPi, 1e-12);
}

namespace {

struct RockingStats {
  double max_abs_roll_deg = 0.0, roll_std_deg = 0.0, max_abs_pitch_deg = 0.0;
};

RockingStats rock(const std::string& scenario_file, double seconds) {
  Scenario scenario = test_support::loadShipped(scenario_file);
  scenario.laser.enabled = false;  // the laser does not move the boat; keep the test fast
  Simulator simulator(scenario);
  SampleSink discard;
  simulator.run(20.0, &discard);  // let the start-up transient die out
  RockingStats r;
  double sum2 = 0.0;
  const long steps = std::lround(seconds / scenario.integration_step_s);
  for (long i = 0; i < steps; ++i) {
    simulator.step(&discard);
    const double roll = test_support::rollOf(simulator.state()) * 180.0 / kPi;
    const double pitch = test_support::pitchOf(simulator.state()) * 180.0 / kPi;
    r.max_abs_roll_deg = std::max(r.max_abs_roll_deg, std::abs(roll));
    r.max_abs_pitch_deg = std::max(r.max_abs_pitch_deg, std::abs(pitch));
    sum2 += roll * roll;
  }
  r.roll_std_deg = std::sqrt(sum2 / steps);
  return r;
}

}  // namespace

TEST(Frames, WindyScenarioRocksAboutFiveDegrees) {
  const RockingStats r = rock("windy_waves.yaml", 120.0);
  std::printf("windy: max |roll| %.2f deg, roll rms %.2f deg, max |pitch| %.2f deg\n",
              r.max_abs_roll_deg, r.roll_std_deg, r.max_abs_pitch_deg);
  EXPECT_GT(r.max_abs_roll_deg, 3.5);
  EXPECT_LT(r.max_abs_roll_deg, 8.0);
  EXPECT_GT(r.max_abs_pitch_deg, 2.0);
  EXPECT_LT(r.max_abs_pitch_deg, 8.0);
}

TEST(Frames, DriftScenarioRocksAboutFiveDegrees) {
  const RockingStats r = rock("drift.yaml", 120.0);
  std::printf("drift: max |roll| %.2f deg, roll rms %.2f deg, max |pitch| %.2f deg\n",
              r.max_abs_roll_deg, r.roll_std_deg, r.max_abs_pitch_deg);
  EXPECT_GT(r.max_abs_roll_deg, 3.5);
  EXPECT_LT(r.max_abs_roll_deg, 8.0);
}

TEST(Frames, PoleDriftScenarioRocksAboutFiveDegrees) {
  const RockingStats r = rock("pole_drift.yaml", 120.0);
  std::printf("pole_drift: max |roll| %.2f deg, roll rms %.2f deg, max |pitch| %.2f deg\n",
              r.max_abs_roll_deg, r.roll_std_deg, r.max_abs_pitch_deg);
  EXPECT_GT(r.max_abs_roll_deg, 3.5);
  EXPECT_LT(r.max_abs_roll_deg, 8.0);
}

// The point of pole_drift.yaml: with the thrusters off the boat stays in the laser's reach of the
// scene's reflective pole, bow towards it, for the whole pole experiment (>= 100 s from t = 0).
TEST(Frames, PoleDriftScenarioStaysInReachOfThePoleFacingIt) {
  Scenario scenario = test_support::loadShipped("pole_drift.yaml");
  scenario.laser.enabled = false;  // the laser does not move the boat; keep the test fast
  const ShoreScene scene(scenario.session);
  const ShoreScene::Cylinder* pole = nullptr;
  for (const auto& c : scene.cylinders())
    if (scene.material(c.material).name == "reflective_pole") pole = &c;
  ASSERT_NE(pole, nullptr) << "no 'reflective_pole' cylinder in the scene";
  Simulator simulator(scenario);
  SampleSink discard;
  constexpr double kExperimentDuration = 110.0;  // [s]
  double min_distance_m = 1e9, max_distance_m = 0.0, max_bearing_rad = 0.0;
  const long steps = std::lround(kExperimentDuration / scenario.integration_step_s);
  for (long i = 0; i < steps; ++i) {
    simulator.step(&discard);
    const VesselState& s = simulator.state();
    const Eigen::Vector2d to_pole_map = pole->axis_xy - s.position_map_m.head<2>();
    const double yaw = eulerZyxFromQuaternion(s.orientation_map_base).z();
    const double bearing = wrapToPi(std::atan2(to_pole_map.y(), to_pole_map.x()) - yaw);
    min_distance_m = std::min(min_distance_m, to_pole_map.norm());
    max_distance_m = std::max(max_distance_m, to_pole_map.norm());
    max_bearing_rad = std::max(max_bearing_rad, std::abs(bearing));
  }
  std::printf("pole_drift: CoG %.2f .. %.2f m from the pole, pole within %.1f deg of the bow\n",
              min_distance_m, max_distance_m, max_bearing_rad * 180.0 / kPi);
  EXPECT_GE(min_distance_m, 8.0);
  EXPECT_LE(max_distance_m, 15.0);
  EXPECT_LT(max_bearing_rad, 30.0 * kPi / 180.0);
}

TEST(Frames, CalmScenarioStaysNearlyLevel) {
  const RockingStats r = rock("calm_day.yaml", 60.0);
  std::printf("calm: max |roll| %.2f deg, max |pitch| %.2f deg\n", r.max_abs_roll_deg,
              r.max_abs_pitch_deg);
  EXPECT_LT(r.max_abs_roll_deg, 2.0);
}

// ship_swell.yaml's promise (issue 17): a large hull that heaves about +-2 m in the swell, rolls
// slowly by a few degrees, and sails its track at a few m/s (300 s: the first leg and a turn).
TEST(Frames, ShipSwellHeavesAboutTwoMetresRollsGentlyAndMakesWay) {
  const Scenario scenario = test_support::loadShipped("ship_swell.yaml");
  Simulator simulator(scenario);
  SampleSink discard;
  const double rest_height_m = simulator.state().position_map_m.z();
  double max_heave_m = 0.0, max_roll_deg = 0.0, roll2 = 0.0, speed_sum_mps = 0.0;
  long n = 0, cruising = 0;
  const long steps = std::lround(300.0 / scenario.integration_step_s);
  for (long i = 0; i < steps; ++i) {
    simulator.step(&discard);
    const VesselState& s = simulator.state();
    const double roll = test_support::rollOf(s) * 180.0 / kPi;
    max_heave_m = std::max(max_heave_m, std::abs(s.position_map_m.z() - rest_height_m));
    max_roll_deg = std::max(max_roll_deg, std::abs(roll));
    roll2 += roll * roll;
    ++n;
    if (simulator.time() > 60.0) {
      speed_sum_mps += s.linear_velocity_base_mps.head<2>().norm();
      ++cruising;
    }
  }
  const double roll_rms_deg = std::sqrt(roll2 / n);
  const double speed_mps = speed_sum_mps / cruising;
  std::printf("ship_swell: max heave %.2f m, roll rms %.2f deg (max %.2f), speed %.2f m/s\n",
              max_heave_m, roll_rms_deg, max_roll_deg, speed_mps);
  EXPECT_GT(max_heave_m, 1.5);
  EXPECT_LT(max_heave_m, 3.5);
  EXPECT_GT(roll_rms_deg, 0.5);
  EXPECT_LT(roll_rms_deg, 4.0);
  EXPECT_LT(max_roll_deg, 15.0);
  EXPECT_GT(speed_mps, 2.0);
  EXPECT_LT(speed_mps, 4.0);
  EXPECT_LT(simulator.state().position_map_m.head<2>().norm(), 2000.0);
}
