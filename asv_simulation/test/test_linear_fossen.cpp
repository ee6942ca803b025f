// The TEST-ONLY linear Fossen mode (paper Eq. 1-4) against its analytic solutions.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "asv_simulation/scenario.h"
#include "asv_simulation/simulator.h"
#include "asv_simulation/vessel_dynamics.h"
#include "test_helpers.h"

namespace asv_simulation {
namespace {

VesselParameters linearBoat() {
  VesselParameters p = test_support::loadShipped("calm_day.yaml").vessel;
  p.model = VesselModel::kLinearFossen;
  p.linear_fossen.inertia_kgm2 = Eigen::Vector3d(6.0, 2.5, 170.0);
  p.linear_fossen.damping << 90.0, 800.0, 700.0, 0.01, 0.01, 180.0;
  p.linear_fossen.restoring = Eigen::Vector3d(650.0, 80.0, 65.0);
  for (ThrusterParameters& t : p.thrusters) t.time_constant_s = 0.0;
  return p;
}

TEST(LinearFossen, FreeRollDecayHasTheUndampedPeriod) {
  const VesselParameters p = linearBoat();
  VesselDynamics dynamics(p);
  VesselState state = dynamics.restingState(Eigen::Vector2d::Zero(), 0.3);
  state.orientation_map_base = state.orientation_map_base * Eigen::Quaterniond(Eigen::AngleAxisd(
                                                                0.05, Eigen::Vector3d::UnitX()));
  StepInputs inputs;
  inputs.thrust_command_n.assign(p.thrusters.size(), 0.0);
  const double dt = 0.002;
  std::vector<double> upward_crossings;
  double previous_roll = test_support::rollOf(state);
  for (int i = 0; i < 10000; ++i) {
    dynamics.step(inputs, dt, &state);
    const double roll = test_support::rollOf(state);
    if (previous_roll < 0.0 && roll >= 0.0) {
      upward_crossings.push_back((i + previous_roll / (previous_roll - roll)) * dt);
    }
    previous_roll = roll;
  }
  ASSERT_GE(upward_crossings.size(), 5u);
  const double measured_period =
      (upward_crossings.back() - upward_crossings.front()) / (upward_crossings.size() - 1);
  const double expected_period =
      2.0 * M_PI * std::sqrt(p.linear_fossen.inertia_kgm2.x() / p.linear_fossen.restoring.y());
  std::printf("roll period: simulated %.4f s, 2 pi sqrt(I_phi/G_phi) = %.4f s\n", measured_period,
              expected_period);
  EXPECT_NEAR(measured_period, expected_period, 1e-3 * expected_period);
}

TEST(LinearFossen, SteadySurgeIsThrustOverDamping) {
  VesselParameters p = linearBoat();
  // Damped roll and pitch so that the 60 s run reaches the steady state.
  p.linear_fossen.damping(3) = 5.0;
  p.linear_fossen.damping(4) = 5.0;
  VesselDynamics dynamics(p);
  VesselState state = dynamics.restingState(Eigen::Vector2d::Zero(), 0.0);
  StepInputs inputs;
  inputs.thrust_command_n.assign(p.thrusters.size(), 25.0);
  for (int i = 0; i < 6000; ++i) dynamics.step(inputs, 0.01, &state);
  // Equal thrusters give no yaw moment; only the pitch moment of the low thrust line remains.
  const double expected_u = 50.0 / p.linear_fossen.damping(0);
  // r x F with the thrusters 0.4 m below the CoG: -20 N m about FLU y, +20 N m about FRD y.
  const double pitch_moment_frd = 0.4 * 50.0;
  std::printf("steady surge %.5f m/s (tau/D_x = %.5f), pitch %.5f rad\n",
              state.linear_velocity_base_mps.x(), expected_u, test_support::pitchOf(state));
  EXPECT_NEAR(state.linear_velocity_base_mps.x(), expected_u, 1e-4);
  EXPECT_NEAR(state.angular_velocity_base_radps.norm(), 0.0, 1e-6);
  // Static NED pitch (nose up) G_theta theta = M_y; the ENU/FLU pitch has the opposite sign.
  EXPECT_NEAR(test_support::pitchOf(state), -pitch_moment_frd / p.linear_fossen.restoring.z(),
              1e-4);
}

TEST(LinearFossen, HeaveRestsAtTheMapOriginAndIsRestored) {
  const VesselParameters p = linearBoat();
  VesselDynamics dynamics(p);
  VesselState state = dynamics.restingState(Eigen::Vector2d(3.0, 4.0), 1.0);
  EXPECT_DOUBLE_EQ(state.position_map_m.z(), 0.0);
  state.position_map_m.z() = 0.1;
  StepInputs inputs;
  inputs.thrust_command_n.assign(p.thrusters.size(), 0.0);
  const StateDerivative d = dynamics.derivative(state, inputs, 0.0);
  EXPECT_NEAR(d.linear_acceleration_base_mps2.z(), -p.linear_fossen.restoring.x() * 0.1 / p.mass_kg,
              1e-12);
}

TEST(LinearFossen, ScenarioSelectsTheModelAndRejectsUnknownNames) {
  const Scenario s = loadScenarioFile(std::string(ASV_TEST_DIR) + "/linear_fossen.yaml");
  EXPECT_EQ(s.vessel.model, VesselModel::kLinearFossen);
  EXPECT_DOUBLE_EQ(s.vessel.linear_fossen.damping(0), 100.0);
  EXPECT_EQ(test_support::loadShipped("calm_day.yaml").vessel.model, VesselModel::kNonlinear);
  std::ifstream in(test_support::scenarioPath("calm_day.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string key = "model: nonlinear";
  text.replace(text.find(key), key.size(), "model: quadratic");
  try {
    loadScenarioText(text, "edited.yaml");
    FAIL() << "an unknown vessel.model was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("vessel.model"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace asv_simulation
