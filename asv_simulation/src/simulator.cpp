#include "asv_simulation/simulator.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace asv_simulation {
namespace {

WaveField makeWaves(const Scenario& s) {
  Rng rng(s.seed, kStreamWaves);
  return WaveField(s.waves, &rng);
}

}  // namespace

Simulator::Simulator(const Scenario& scenario)
    : scenario_(scenario),
      dynamics_(scenario.vessel),
      waves_(makeWaves(scenario)),
      wind_(scenario.wind, scenario.seed),
      controller_(scenario.mission, scenario.autopilot, scenario.vessel.thrusters) {
  state_ = dynamics_.restingState(scenario.initial_position_map_m, scenario.initial_yaw_enu_rad);
  thrust_command_n_.assign(scenario.vessel.thrusters.size(), 0.0);
  control_period_steps_ =
      std::max(1L, std::lround(1.0 / (scenario.autopilot_rate_hz * scenario.integration_step_s)));
  const std::uint64_t seed = scenario.seed;
  sensors_.emplace_back(new GroundTruthRecorder(scenario.ground_truth_clock, seed));
  sensors_.emplace_back(new ImuModel(scenario.imu, seed));
  sensors_.emplace_back(new CompassModel(scenario.compass, seed));
  gps_ = new GpsModel(scenario.gps, seed);
  sensors_.emplace_back(gps_);
  sensors_.emplace_back(new TheodoliteModel(scenario.theodolite, seed));
  // Every sensor draws from its own random stream, so leaving the command log out changes no
  // other topic's bytes.
  if (scenario.thruster_command_enabled) {
    sensors_.emplace_back(new ThrusterCommandLogger(scenario.thruster_command_clock, seed));
  }
  if (scenario.laser.enabled) {
    laser_.reset(new LaserModel(scenario.laser, scenario.session, seed));
    sensors_.emplace_back(new EncoderModel(scenario.encoder, scenario.laser.motor, seed));
  }
}

void Simulator::step(SampleSink* sink) {
  const double dt = scenario_.integration_step_s;
  const double t = time();
  if (step_index_ == 0) {
    std::vector<StaticTransform> transforms = scenario_.mounts;
    if (laser_) transforms.push_back(scenario_.laser.optical);
    sink->onStaticTransforms(t, transforms);
  }
  if (step_index_ >= next_control_step_) {
    thrust_command_n_ = controller_.update(t, control_period_steps_ * dt, state_);
    next_control_step_ = step_index_ + control_period_steps_;
  }
  StepInputs inputs;
  if (waves_.enabled()) {
    const Eigen::Matrix3d rotation = state_.orientation_map_base.toRotationMatrix();
    const Eigen::Vector3d origin =
        state_.position_map_m + rotation * dynamics_.bottomColumns().front();
    const Eigen::Vector3d step_i = rotation * Eigen::Vector3d(dynamics_.columnSpacingAlong(), 0, 0);
    const Eigen::Vector3d step_j =
        rotation * Eigen::Vector3d(0, dynamics_.columnSpacingAcross(), 0);
    waves_.sampleGrid(t, origin.head<2>(), step_i.head<2>(), step_j.head<2>(),
                      scenario_.vessel.columns_along, scenario_.vessel.columns_across, &water_);
    inputs.water = &water_;
  }
  if (scenario_.current.enabled) inputs.current_map_mps << scenario_.current.velocity_map_mps, 0.0;
  inputs.wind_map_mps = wind_.velocityMap();
  inputs.thrust_command_n = thrust_command_n_;

  TruthSnapshot truth;
  truth.time_s = t;
  truth.state = state_;
  truth.rate = dynamics_.derivative(state_, inputs, 0.0);
  truth.thruster_names = scenario_.thrusterNames();
  truth.thrust_command_n = thrust_command_n_;
  truth.gravity_mps2 = scenario_.vessel.gravity_mps2;
  for (auto& sensor : sensors_) sensor->poll(truth, sink);
  if (laser_ && step_index_ > 0) laser_->advance(previous_truth_, truth, sink);
  if (laser_) previous_truth_ = truth;

  const Eigen::Vector2d before = state_.position_map_m.head<2>();
  dynamics_.step(inputs, dt, &state_, &truth.rate);
  // Absurd but in-range parameter combinations can make the integration blow up; stop with a
  // message instead of writing a bag of NaNs.
  if (!state_.position_map_m.allFinite() || !state_.linear_velocity_base_mps.allFinite() ||
      !state_.angular_velocity_base_radps.allFinite() ||
      !state_.orientation_map_base.coeffs().allFinite() ||
      state_.angular_velocity_base_radps.norm() > 50.0 ||
      state_.linear_velocity_base_mps.norm() > 50.0) {
    throw std::runtime_error("simulation of " + scenario_.source_name +
                             " diverged at t = " + std::to_string(t) +
                             " s (check the vessel parameters and integration_step)");
  }
  distance_m_ += (state_.position_map_m.head<2>() - before).norm();
  wind_.advance(dt);
  ++step_index_;
}

void Simulator::run(double duration_s, SampleSink* sink) {
  const long steps = std::lround(duration_s / scenario_.integration_step_s);
  for (long i = 0; i < steps; ++i) step(sink);
}

}  // namespace asv_simulation
