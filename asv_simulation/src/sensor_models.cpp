#include "asv_simulation/sensor_models.h"

#include <algorithm>
#include <cmath>

#include "asv_simulation/frames.h"

namespace asv_simulation {

SensorModel::SensorModel(const SensorClock& clock, std::uint64_t seed, std::uint64_t stream)
    : rng_(seed, stream), clock_(clock) {}

void SensorModel::poll(const TruthSnapshot& truth, SampleSink* sink) {
  const double period = 1.0 / clock_.rate_hz;
  // Half a microsecond of slack absorbs the rounding of k * dt against k * period.
  if (truth.time_s + 5e-7 < next_index_ * period) return;
  next_index_ = static_cast<long>(std::floor(truth.time_s / period + 5e-7 / period)) + 1;
  SampleTime time;
  time.true_time_s = truth.time_s;
  const double jitter = clock_.stamp_jitter_std_s * std::max(-3.0, std::min(3.0, rng_.normal()));
  time.stamp_s = truth.time_s + clock_.clock_offset_s + jitter;
  sample(truth, time, sink);
}

// ---------------------------------------------------------------------------------------------
ImuModel::ImuModel(const ImuParameters& p, std::uint64_t seed)
    : SensorModel(p.clock, seed, kStreamImu), parameters_(p) {
  gyro_bias_ = p.gyro_turn_on_bias_std * normal3();
  accel_bias_ = p.accel_turn_on_bias_std * normal3();
}

Eigen::Vector3d ImuModel::normal3() {
  const double x = rng_.normal(), y = rng_.normal(), z = rng_.normal();
  return Eigen::Vector3d(x, y, z);
}

void ImuModel::idealMeasurement(const TruthSnapshot& truth, const StaticTransform& mount,
                                Eigen::Vector3d* angular_velocity_imu,
                                Eigen::Vector3d* specific_force_imu) {
  const Eigen::Vector3d& omega = truth.state.angular_velocity_base_radps;
  const Eigen::Vector3d& alpha = truth.rate.angular_acceleration_base_radps2;
  const Eigen::Vector3d& r = mount.translation_m;
  // Inertial acceleration of the CoG in base_link: d/dt(v) in the rotating frame plus w x v.
  const Eigen::Vector3d cog_acceleration =
      truth.rate.linear_acceleration_base_mps2 + omega.cross(truth.state.linear_velocity_base_mps);
  const Eigen::Vector3d imu_acceleration =
      cog_acceleration + alpha.cross(r) + omega.cross(omega.cross(r));
  // Specific force = acceleration minus gravity; gravity points down the map z axis.
  const Eigen::Vector3d gravity_base =
      truth.state.orientation_map_base.conjugate() * Eigen::Vector3d(0.0, 0.0, -truth.gravity_mps2);
  const Eigen::Matrix3d base_to_imu = mount.rotation.conjugate().toRotationMatrix();
  *angular_velocity_imu = base_to_imu * omega;
  *specific_force_imu = base_to_imu * (imu_acceleration - gravity_base);
}

void ImuModel::sample(const TruthSnapshot& truth, const SampleTime& time, SampleSink* sink) {
  const double rate = 1.0 / periodS();
  ImuSample s;
  s.time = time;
  idealMeasurement(truth, parameters_.mount, &s.angular_velocity_radps, &s.specific_force_mps2);
  // A sample is the average over one period: white noise of density N has std N sqrt(rate).
  const double gyro_std = parameters_.gyro_noise_density * std::sqrt(rate);
  const double accel_std = parameters_.accel_noise_density * std::sqrt(rate);
  s.angular_velocity_radps += gyro_bias_ + gyro_std * normal3();
  s.specific_force_mps2 += accel_bias_ + accel_std * normal3();
  s.gyro_variance_radps2 = gyro_std * gyro_std;
  s.accel_variance_mps2 = accel_std * accel_std;
  sink->onImu(s);
  const double sqrt_period = std::sqrt(periodS());
  gyro_bias_ += parameters_.gyro_bias_random_walk * sqrt_period * normal3();
  accel_bias_ += parameters_.accel_bias_random_walk * sqrt_period * normal3();
}

// ---------------------------------------------------------------------------------------------
CompassModel::CompassModel(const CompassParameters& p, std::uint64_t seed)
    : SensorModel(p.clock, seed, kStreamCompass), parameters_(p) {}

void CompassModel::sample(const TruthSnapshot& truth, const SampleTime& time, SampleSink* sink) {
  CompassSample s;
  s.time = time;
  const double yaw = frames::eulerZyxFromQuaternion(truth.state.orientation_map_base).z();
  s.heading_rad = frames::wrapToPi(frames::compassHeadingFromEnuYaw(yaw) + parameters_.bias_rad +
                                   rng_.normal(parameters_.noise_std_rad));
  s.variance_rad2 = parameters_.noise_std_rad * parameters_.noise_std_rad;
  s.true_north = parameters_.true_north;
  sink->onCompass(s);
}

// ---------------------------------------------------------------------------------------------
TheodoliteModel::TheodoliteModel(const TheodoliteParameters& p, std::uint64_t seed)
    : SensorModel(p.clock, seed, kStreamTheodolite), parameters_(p) {}

void TheodoliteModel::sample(const TruthSnapshot& truth, const SampleTime& time, SampleSink* sink) {
  PrismSample s;
  s.time = time;
  const double x = rng_.normal(), y = rng_.normal(), z = rng_.normal();
  s.position_map_m = truth.state.position_map_m +
                     truth.state.orientation_map_base * parameters_.mount.translation_m +
                     parameters_.noise_std_m * Eigen::Vector3d(x, y, z);
  sink->onPrism(s);
}

// ---------------------------------------------------------------------------------------------
ThrusterCommandLogger::ThrusterCommandLogger(const SensorClock& clock, std::uint64_t seed)
    : SensorModel(clock, seed, kStreamThrusterCommand) {}

void ThrusterCommandLogger::sample(const TruthSnapshot& truth, const SampleTime& time,
                                   SampleSink* sink) {
  ThrusterCommandSample s;
  s.time = time;
  s.names = truth.thruster_names;
  s.thrust_n = truth.thrust_command_n;
  sink->onThrusterCommand(s);
}

GroundTruthRecorder::GroundTruthRecorder(const SensorClock& clock, std::uint64_t seed)
    : SensorModel(clock, seed, kStreamGroundTruth) {}

void GroundTruthRecorder::sample(const TruthSnapshot& truth, const SampleTime& time,
                                 SampleSink* sink) {
  GroundTruthSample s;
  s.time = time;
  s.position_map_m = truth.state.position_map_m;
  s.orientation_map_base = truth.state.orientation_map_base;
  s.linear_velocity_base_mps = truth.state.linear_velocity_base_mps;
  s.angular_velocity_base_radps = truth.state.angular_velocity_base_radps;
  sink->onGroundTruth(s);
}

}  // namespace asv_simulation
