// Physics of the vessel model against analytic values of a floating box.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "asv_simulation/vessel_dynamics.h"
#include "asv_simulation/wave_field.h"
#include "test_helpers.h"

using namespace asv_simulation;
using asv_simulation::test_support::loadShipped;
using asv_simulation::test_support::pitchOf;
using asv_simulation::test_support::rollOf;

namespace {

VesselParameters boat() {
  return loadShipped("windy_waves.yaml").vessel;
}

// Times of upward zero crossings of a sampled signal (linear interpolation).
std::vector<double> upCrossings(const std::vector<double>& t, const std::vector<double>& x) {
  std::vector<double> crossings;
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (x[i - 1] < 0.0 && x[i] >= 0.0) {
      crossings.push_back(t[i - 1] + (t[i] - t[i - 1]) * (-x[i - 1]) / (x[i] - x[i - 1]));
    }
  }
  return crossings;
}

}  // namespace

TEST(Physics, StaticEquilibriumDraftIsMassOverRhoLB) {
  const VesselParameters p = boat();
  const VesselDynamics dynamics(p);
  VesselState state = dynamics.restingState(Eigen::Vector2d(0, 0), 0.3);
  state.position_map_m.z() += 0.05;  // dropped from 5 cm above equilibrium
  const StepInputs calm;
  for (int i = 0; i < 6000; ++i) dynamics.step(calm, 0.005, &state);
  const double draft = p.cog_from_keel_center_m.z() - state.position_map_m.z();
  const double expected = p.mass_kg / (p.water_density_kgpm3 * p.hull_length_m * p.hull_beam_m);
  EXPECT_NEAR(expected, 0.034444, 1e-5);  // 155 / (1000 * 2.5 * 1.8)
  EXPECT_NEAR(draft, expected, 1e-5);
  EXPECT_NEAR(dynamics.submergedVolume(state), p.mass_kg / p.water_density_kgpm3, 1e-6);
  EXPECT_NEAR(rollOf(state), 0.0, 1e-6);
  EXPECT_NEAR(pitchOf(state), 0.0, 1e-6);
}

TEST(Physics, RollFreeDecayMatchesBoxHullNaturalPeriod) {
  const VesselParameters p = boat();
  const VesselDynamics dynamics(p);
  VesselState state = dynamics.restingState(Eigen::Vector2d(0, 0), 0.0);
  // 1.5 deg keeps the bottom corners wet (B/2 sin 1.5 deg = 2.4 cm < 3.4 cm draft): linear regime.
  state.orientation_map_base = frames::quaternionFromEulerZyx(1.5 * frames::kPi / 180.0, 0.0, 0.0);
  std::vector<double> t, roll;
  const StepInputs calm;
  for (int i = 0; i < 2000; ++i) {
    t.push_back(i * 0.001);
    roll.push_back(rollOf(state));
    dynamics.step(calm, 0.001, &state);
  }
  const std::vector<double> crossings = upCrossings(t, roll);
  ASSERT_GE(crossings.size(), 3u);
  const double measured_period = (crossings.back() - crossings.front()) / (crossings.size() - 1);

  const double draft = p.equilibriumDraft();
  const double volume = p.mass_kg / p.water_density_kgpm3;
  const double gm_t = draft / 2.0 + p.hull_beam_m * p.hull_beam_m / (12.0 * draft) -
                      p.cog_from_keel_center_m.z();  // KB + BM - KG
  const double natural_period = 2.0 * frames::kPi *
                                std::sqrt((p.inertia_kgm2.x() + p.added_mass(3)) /
                                          (p.water_density_kgpm3 * p.gravity_mps2 * volume * gm_t));
  RecordProperty("measured_roll_period_s", std::to_string(measured_period));
  RecordProperty("analytic_roll_period_s", std::to_string(natural_period));
  std::printf("roll period: measured %.4f s, analytic %.4f s (GM_T %.3f m)\n", measured_period,
              natural_period, gm_t);
  EXPECT_NEAR(measured_period, natural_period, 0.10 * natural_period);
}

// ship_swell.yaml is a tender 400 t hull meant to roll with a 15-20 s period (issue 17); the
// period comes from GM_T = KB + BM - KG of its column grid, so it is checked by free decay.
TEST(Physics, ShipSwellRollsWithAFifteenToTwentySecondPeriod) {
  const VesselParameters p = loadShipped("ship_swell.yaml").vessel;
  const VesselDynamics dynamics(p);
  VesselState state = dynamics.restingState(Eigen::Vector2d(0, 0), 0.0);
  state.orientation_map_base = frames::quaternionFromEulerZyx(2.0 * frames::kPi / 180.0, 0.0, 0.0);
  std::vector<double> t, roll;
  const StepInputs calm;
  constexpr double kStepS = 0.01;
  for (int i = 0; i < 9000; ++i) {  // 90 s: five periods
    t.push_back(i * kStepS);
    roll.push_back(rollOf(state));
    dynamics.step(calm, kStepS, &state);
  }
  const std::vector<double> crossings = upCrossings(t, roll);
  ASSERT_GE(crossings.size(), 3u);
  const double measured_period = (crossings.back() - crossings.front()) / (crossings.size() - 1);
  // Filament columns: the waterplane's second moment of n columns across is B^3/12 (1 - 1/n^2).
  const double draft = p.equilibriumDraft();
  const double n = p.columns_across;
  const double gm_t = draft / 2.0 +
                      p.hull_beam_m * p.hull_beam_m / (12.0 * draft) * (1.0 - 1.0 / (n * n)) -
                      p.cog_from_keel_center_m.z();
  const double natural_period =
      2.0 * frames::kPi *
      std::sqrt((p.inertia_kgm2.x() + p.added_mass(3)) / (p.mass_kg * p.gravity_mps2 * gm_t));
  std::printf("ship_swell roll period: measured %.2f s, analytic %.2f s (GM_T %.3f m)\n",
              measured_period, natural_period, gm_t);
  RecordProperty("measured_roll_period_s", std::to_string(measured_period));
  EXPECT_GE(measured_period, 15.0);
  EXPECT_LE(measured_period, 20.0);
  EXPECT_NEAR(measured_period, natural_period, 0.05 * natural_period);
}

// Under a surface sloped by alpha across the beam, a level hull at rest feels the roll moment
// m g BM alpha from the bottom pressures alone; the side pressures (vessel.wave_slope_force)
// take m g (KG - KB) alpha off it, leaving m g GM alpha: a tender hull is then driven no harder
// than its restoring allows, as a ship in long waves is.
TEST(Physics, WaveSlopeForceTurnsTheSlopeMomentFromBmIntoGm) {
  VesselParameters p = loadShipped("ship_swell.yaml").vessel;
  constexpr double kSlope = 1e-4;  // [-] small: the linear regime
  const double draft = p.equilibriumDraft();
  const double n = p.columns_across;
  const double bm = p.hull_beam_m * p.hull_beam_m / (12.0 * draft) * (1.0 - 1.0 / (n * n));
  const double gm = draft / 2.0 + bm - p.cog_from_keel_center_m.z();
  for (bool side_pressure : {false, true}) {
    SCOPED_TRACE(side_pressure);
    p.wave_slope_force = side_pressure;
    const VesselDynamics dynamics(p);
    const VesselState state = dynamics.restingState(Eigen::Vector2d(0, 0), 0.0);
    // Water rising towards +y (port): each sample extrapolates to eta = alpha y at the columns.
    std::vector<WaterSurfaceSample> water(dynamics.bottomColumns().size());
    for (WaterSurfaceSample& w : water) w.slope = Eigen::Vector2d(0.0, kSlope);
    StepInputs inputs;
    inputs.water = &water;
    const StateDerivative d = dynamics.derivative(state, inputs, 0.0);
    const double roll_moment_nm =
        d.angular_acceleration_base_radps2.x() * (p.inertia_kgm2.x() + p.added_mass(3));
    const double expected_nm = p.mass_kg * p.gravity_mps2 * (side_pressure ? gm : bm) * kSlope;
    EXPECT_NEAR(roll_moment_nm, expected_nm, 1e-3 * std::abs(expected_nm));
    // The side force pushes the hull down the slope with rho g V alpha.
    const double sway_force_n = d.linear_acceleration_base_mps2.y() * (p.mass_kg + p.added_mass(1));
    EXPECT_NEAR(sway_force_n, side_pressure ? -p.mass_kg * p.gravity_mps2 * kSlope : 0.0,
                1e-3 * p.mass_kg * p.gravity_mps2 * kSlope);
  }
}

TEST(Physics, SteadySurgeSpeedBalancesLinearPlusQuadraticDamping) {
  const VesselParameters p = boat();
  const VesselDynamics dynamics(p);
  VesselState state = dynamics.restingState(Eigen::Vector2d(0, 0), 1.0);
  StepInputs inputs;
  inputs.thrust_command_n = {25.0, 25.0};
  for (int i = 0; i < 12000; ++i) dynamics.step(inputs, 0.005, &state);
  // 50 N = Xu u + (Xuu + air drag) u^2: moving through still air costs windage drag too.
  const double xu = p.linear_damping(0);
  const double xuu = p.quadratic_damping(0) + 0.5 * p.air_density_kgpm3 *
                                                  p.drag_coefficient_longitudinal *
                                                  p.frontal_area_m2;
  const double expected = (-xu + std::sqrt(xu * xu + 4.0 * xuu * 50.0)) / (2.0 * xuu);
  std::printf("steady surge: simulated %.5f m/s, damping balance %.5f m/s\n",
              state.linear_velocity_base_mps.x(), expected);
  EXPECT_NEAR(state.linear_velocity_base_mps.x(), expected, 1e-4 * expected);
  EXPECT_NEAR(state.linear_velocity_base_mps.y(), 0.0, 1e-6);
  EXPECT_NEAR(state.angular_velocity_base_radps.z(), 0.0, 1e-6);
  EXPECT_NEAR(state.thrust_n[0], 25.0, 1e-6);
}

TEST(Physics, MechanicalEnergyNeverIncreasesWithoutWavesWindCurrent) {
  const VesselParameters p = boat();
  const VesselDynamics dynamics(p);
  VesselState state = dynamics.restingState(Eigen::Vector2d(0, 0), 0.0);
  state.position_map_m.z() += 0.04;
  state.orientation_map_base = frames::quaternionFromEulerZyx(0.08, -0.04, 0.2);
  state.linear_velocity_base_mps = Eigen::Vector3d(0.8, 0.3, -0.1);
  state.angular_velocity_base_radps = Eigen::Vector3d(0.3, -0.2, 0.4);
  const StepInputs calm;
  double energy = dynamics.mechanicalEnergy(state);
  const double initial = energy;
  double worst_rise = 0.0;
  for (int i = 0; i < 4000; ++i) {
    dynamics.step(calm, 0.005, &state);
    const double next = dynamics.mechanicalEnergy(state);
    worst_rise = std::max(worst_rise, next - energy);
    energy = next;
  }
  std::printf("energy: %.4f J -> %.4f J, worst one-step rise %.3g J\n", initial, energy,
              worst_rise);
  EXPECT_LT(worst_rise, 1e-4);  // integration tolerance [J]
  EXPECT_LT(energy, initial - 1.0);

  // Without damping the same motion conserves energy: the Coriolis and added-mass terms do no work.
  VesselParameters undamped = p;
  undamped.linear_damping.setZero();
  undamped.quadratic_damping.setZero();
  undamped.drag_coefficient_longitudinal = undamped.drag_coefficient_lateral = 0.0;
  const VesselDynamics conservative(undamped);
  state = conservative.restingState(Eigen::Vector2d(0, 0), 0.0);
  state.position_map_m.z() += 0.01;
  state.orientation_map_base = frames::quaternionFromEulerZyx(0.01, -0.005, 0.2);
  state.linear_velocity_base_mps = Eigen::Vector3d(0.8, 0.3, -0.1);
  state.angular_velocity_base_radps = Eigen::Vector3d(0.03, -0.02, 0.4);
  const double e0 = conservative.mechanicalEnergy(state);
  double worst_drift = 0.0;
  for (int i = 0; i < 2000; ++i) {
    conservative.step(calm, 0.002, &state);
    worst_drift = std::max(worst_drift, std::abs(conservative.mechanicalEnergy(state) - e0));
  }
  std::printf("undamped energy drift: %.3g J of %.3f J\n", worst_drift, e0);
  EXPECT_LT(worst_drift, 1e-6 * std::abs(e0));
}

TEST(Physics, ThrusterLagAndSaturation) {
  const VesselParameters p = boat();
  const VesselDynamics dynamics(p);
  const double tau = p.thrusters[0].time_constant_s;
  // After one time constant a first-order lag has covered 1 - 1/e of the step.
  EXPECT_NEAR(dynamics.laggedThrust(0, 0.0, 40.0, tau), 40.0 * (1.0 - std::exp(-1.0)), 1e-9);
  EXPECT_NEAR(dynamics.laggedThrust(0, 0.0, 1000.0, 100.0), p.thrusters[0].max_thrust_n, 1e-9);
  EXPECT_NEAR(dynamics.laggedThrust(0, 0.0, -1000.0, 100.0), p.thrusters[0].min_thrust_n, 1e-9);
  EXPECT_EQ(dynamics.saturate(0, std::nan("")), 0.0);  // a NaN command stops the thruster
}

TEST(Physics, WaveFieldReproducesSignificantHeightAndGridMatchesPointSums) {
  const Scenario s = loadShipped("windy_waves.yaml");
  Rng rng(7, kStreamWaves);
  const WaveField waves(s.waves, &rng);
  EXPECT_NEAR(waves.significantHeight(), s.waves.significant_height_m, 1e-12);
  // Time statistics at one point: 4 * std of elevation = Hs (within sampling error).
  double sum = 0.0, sum2 = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double eta = waves.elevation(3.0, -2.0, i * 0.05);
    sum += eta;
    sum2 += eta * eta;
  }
  const double std_dev = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  EXPECT_NEAR(4.0 * std_dev, s.waves.significant_height_m, 0.1 * s.waves.significant_height_m);
  std::vector<WaterSurfaceSample> grid;
  const double t = 12.3, h = 1e-6;
  waves.sampleGrid(t, Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d(0.3, 0.1),
                   Eigen::Vector2d(-0.1, 0.3), 8, 6, &grid);
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 6; ++j) {
      const WaterSurfaceSample& g = grid[i * 6 + j];
      const double x = 1.0 + 0.3 * i - 0.1 * j, y = 2.0 + 0.1 * i + 0.3 * j;
      EXPECT_NEAR(g.elevation_m, waves.elevation(x, y, t), 1e-10);
      EXPECT_NEAR(g.elevation_rate_mps,
                  (waves.elevation(x, y, t + h) - waves.elevation(x, y, t - h)) / (2 * h), 1e-6);
      EXPECT_NEAR(g.slope.x(),
                  (waves.elevation(x + h, y, t) - waves.elevation(x - h, y, t)) / (2 * h), 1e-6);
      EXPECT_NEAR(g.slope.y(),
                  (waves.elevation(x, y + h, t) - waves.elevation(x, y - h, t)) / (2 * h), 1e-6);
    }
  }
}

TEST(Physics, RejectsNonPhysicalParameters) {
  VesselParameters p = boat();
  p.mass_kg = -1.0;
  EXPECT_THROW(VesselDynamics{p}, std::invalid_argument);
  p = boat();
  p.mass_kg = 5000.0;  // deeper than the hull: it sinks
  EXPECT_THROW(VesselDynamics{p}, std::invalid_argument);
}

TEST(Physics, ACurrentCarriesTheFloatingBoatAtItsOwnVelocity) {
  // Damping acts on the velocity through the water only: in steady state the boat moves with it.
  // The air is still, so windage would hold the boat back a little: switch it off.
  VesselParameters no_windage = boat();
  no_windage.drag_coefficient_longitudinal = no_windage.drag_coefficient_lateral = 0.0;
  const VesselDynamics hull(no_windage);
  VesselState state = hull.restingState(Eigen::Vector2d(0, 0), 0.7);
  StepInputs inputs;
  inputs.current_map_mps = Eigen::Vector3d(0.3, -0.1, 0.0);
  for (int i = 0; i < 12000; ++i) hull.step(inputs, 0.005, &state);
  const Eigen::Vector3d velocity_map = state.orientation_map_base * state.linear_velocity_base_mps;
  EXPECT_NEAR(velocity_map.x(), 0.3, 1e-3);
  EXPECT_NEAR(velocity_map.y(), -0.1, 1e-3);
  EXPECT_NEAR(velocity_map.z(), 0.0, 1e-6);
}
