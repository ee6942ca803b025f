// The mission on the calm day: every waypoint is reached, the drift segment has its thrusters
// off, and the round trip ends where it started.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "asv_simulation/simulator.h"
#include "test_helpers.h"

using namespace asv_simulation;

TEST(Mission, CalmRoundTripReachesEveryWaypointAndDriftsWithThrustersOff) {
  const Scenario scenario = test_support::loadShipped("calm_day.yaml");
  Simulator simulator(scenario);
  RecordingSink sink;
  simulator.run(scenario.duration_s, &sink);
  ASSERT_FALSE(sink.ground_truth.empty());

  double planned_length = 0.0;
  Eigen::Vector2d previous = scenario.initial_position_map_m;
  for (const MissionSegment& segment : scenario.mission) {
    for (const Eigen::Vector2d& waypoint : segment.waypoints_map_m) {
      double closest = std::numeric_limits<double>::infinity();
      for (const GroundTruthSample& g : sink.ground_truth) {
        closest = std::min(closest, (g.position_map_m.head<2>() - waypoint).norm());
      }
      EXPECT_LT(closest, scenario.autopilot.acceptance_radius_m + 0.5) << segment.name;
      planned_length += (waypoint - previous).norm();
      previous = waypoint;
    }
  }
  EXPECT_EQ(simulator.activeSegment(), "finished");
  EXPECT_NEAR(simulator.trueDistance(), planned_length, 0.15 * planned_length);
  std::printf("mission: planned %.1f m, travelled %.1f m\n", planned_length,
              simulator.trueDistance());

  // The drift stop: every command logged while it is active is zero thrust.
  int drifting = 0, driving = 0;
  for (const ThrusterCommandSample& c : sink.thruster_commands) {
    ASSERT_EQ(c.names.size(), 2u);
    EXPECT_EQ(c.names[0], "port");
    EXPECT_EQ(c.names[1], "starboard");
    if (c.thrust_n[0] == 0.0 && c.thrust_n[1] == 0.0) {
      ++drifting;
    } else {
      ++driving;
      for (std::size_t i = 0; i < c.thrust_n.size(); ++i) {
        EXPECT_LE(c.thrust_n[i], scenario.vessel.thrusters[i].max_thrust_n);
        EXPECT_GE(c.thrust_n[i], scenario.vessel.thrusters[i].min_thrust_n);
      }
    }
  }
  // 45 s of drift at 10 Hz at least; the rest of the time the autopilot drives.
  EXPECT_GE(drifting, 450);
  EXPECT_GT(driving, 2000);
}

TEST(Mission, CruiseSpeedIsTheCommandedSpeedThroughTheWater) {
  const Scenario scenario = test_support::loadShipped("calm_day.yaml");
  Simulator simulator(scenario);
  SampleSink discard;
  simulator.run(60.0, &discard);  // on the first long leg by now
  double mean_speed = 0.0;
  for (int i = 0; i < 2000; ++i) {
    simulator.step(&discard);
    mean_speed += simulator.state().linear_velocity_base_mps.x() / 2000.0;
  }
  EXPECT_NEAR(mean_speed, scenario.mission[0].speed_mps, 0.1);
}

TEST(Mission, DivergingIntegrationStopsWithAMessageInsteadOfNaNs) {
  // Each value is in range, together they are absurd: a 1 kg hull without added mass heaves at
  // 210 rad/s, beyond RK4's stability with a 20 ms step.
  Scenario scenario = test_support::loadShipped("calm_day.yaml");
  scenario.vessel.mass_kg = 1.0;
  scenario.vessel.added_mass.setZero();
  scenario.integration_step_s = 0.02;
  Simulator simulator(scenario);
  SampleSink discard;
  try {
    simulator.run(10.0, &discard);
    FAIL() << "the simulation should have stopped";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("diverged"), std::string::npos) << e.what();
  }
}
