// Sensor models: each samples the true state at its own rate and stamps with its own clock.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "asv_simulation/environment.h"
#include "asv_simulation/random.h"
#include "asv_simulation/samples.h"
#include "asv_simulation/vessel_dynamics.h"

namespace asv_simulation {

/// The true state at one instant, with the accelerations from the same dynamics evaluation.
struct TruthSnapshot {
  double time_s = 0.0;
  VesselState state;
  StateDerivative rate;
  std::vector<std::string> thruster_names;
  std::vector<double> thrust_command_n;  // what the autopilot commands now [N]
  double gravity_mps2 = 9.81;
};

/// Rate and clock of one sensor: stamp = true time + offset + jitter (clipped to +-3 sigma so
/// stamps of successive samples never cross; the loader checks 6 sigma < period).
struct SensorClock {
  double rate_hz = 10.0;
  double clock_offset_s = 0.0;
  double stamp_jitter_std_s = 0.0;
};

class SensorModel {
 public:
  SensorModel(const SensorClock& clock, std::uint64_t seed, std::uint64_t stream);
  virtual ~SensorModel() = default;
  /// Samples when due (first sample at t = 0); call once per integration step.
  void poll(const TruthSnapshot& truth, SampleSink* sink);
  double periodS() const { return 1.0 / clock_.rate_hz; }

 protected:
  virtual void sample(const TruthSnapshot& truth, const SampleTime& time, SampleSink* sink) = 0;
  Rng rng_;

 private:
  SensorClock clock_;
  long next_index_ = 0;
};

struct ImuParameters {
  SensorClock clock;
  StaticTransform mount;                // imu_link in base_link
  double gyro_noise_density = 0.0;      // white noise [rad/s/sqrt(Hz)]
  double gyro_bias_random_walk = 0.0;   // [rad/s^2/sqrt(Hz)]
  double gyro_turn_on_bias_std = 0.0;   // [rad/s]
  double accel_noise_density = 0.0;     // [m/s^2/sqrt(Hz)]
  double accel_bias_random_walk = 0.0;  // [m/s^3/sqrt(Hz)]
  double accel_turn_on_bias_std = 0.0;  // [m/s^2]
};

class ImuModel : public SensorModel {
 public:
  ImuModel(const ImuParameters& parameters, std::uint64_t seed);
  /// Noise-free gyro and specific force at the IMU in imu_link axes (lever-arm terms included).
  static void idealMeasurement(const TruthSnapshot& truth, const StaticTransform& mount,
                               Eigen::Vector3d* angular_velocity_imu,
                               Eigen::Vector3d* specific_force_imu);
  const Eigen::Vector3d& gyroBias() const { return gyro_bias_; }
  const Eigen::Vector3d& accelBias() const { return accel_bias_; }

 protected:
  void sample(const TruthSnapshot& truth, const SampleTime& time, SampleSink* sink) override;

 private:
  Eigen::Vector3d normal3();
  ImuParameters parameters_;
  Eigen::Vector3d gyro_bias_, accel_bias_;
};

struct CompassParameters {
  SensorClock clock;
  double noise_std_rad = 0.0;
  double bias_rad = 0.0;  // fixed misalignment / deviation [rad]
  bool true_north = true;
};

class CompassModel : public SensorModel {
 public:
  CompassModel(const CompassParameters& parameters, std::uint64_t seed);

 protected:
  void sample(const TruthSnapshot& truth, const SampleTime& time, SampleSink* sink) override;

 private:
  CompassParameters parameters_;
};

struct GpsParameters {
  SensorClock clock;
  StaticTransform mount;  // gps_antenna in base_link
  double datum_latitude_deg = 0.0, datum_longitude_deg = 0.0, datum_height_m = 0.0;
  double white_horizontal_std_m = 0.0;  // per axis [m]
  double white_vertical_std_m = 0.0;
  double offset_horizontal_std_m = 0.0;  // slowly varying Gauss-Markov offset, per axis [m]
  double offset_vertical_std_m = 0.0;
  double offset_time_constant_s = 300.0;
  double step_mean_interval_s = 0.0;   // constellation changes (Poisson); <= 0: none [s]
  double step_horizontal_std_m = 0.0;  // new step offset per axis after a change [m]
  double step_vertical_std_m = 0.0;
  double multipath_probability = 0.0;                   // per fix [-]
  double multipath_min_m = 0.0, multipath_max_m = 0.0;  // horizontal outlier size [m]
  double dropout_mean_interval_s = 0.0;    // between dropouts (Poisson); <= 0: none [s]
  double dropout_mean_duration_s = 0.0;    // exponential [s]
  double reported_horizontal_std_m = 0.0;  // what the receiver puts in the covariance [m]
  double reported_vertical_std_m = 0.0;
};

/// GPS error processes, separate from the geodesy so tests can check them directly.
class GpsErrorModel {
 public:
  GpsErrorModel(const GpsParameters& parameters, std::uint64_t seed);
  /// Advances to `time_s` (monotonic) and returns the error of a fix there [m], map ENU;
  /// `available` is false during a dropout.
  Eigen::Vector3d next(double time_s, bool* available);
  const std::vector<double>& stepTimes() const { return step_times_s_; }
  Eigen::Vector3d stepOffset() const { return step_offset_; }
  long multipathCount() const { return multipath_count_; }

 private:
  GpsParameters parameters_;
  Rng rng_;
  GaussMarkov offset_[3];
  Eigen::Vector3d step_offset_ = Eigen::Vector3d::Zero();
  double last_time_s_ = 0.0, next_step_time_s_ = 0.0, next_dropout_time_s_ = 0.0,
         dropout_end_time_s_ = -1.0;
  std::vector<double> step_times_s_;
  long multipath_count_ = 0;
};

class GpsModel : public SensorModel {
 public:
  GpsModel(const GpsParameters& parameters, std::uint64_t seed);
  ~GpsModel() override;
  /// Mean horizontal error of the fixes produced so far [m].
  double meanHorizontalError() const { return fixes_ ? error_sum_m_ / fixes_ : 0.0; }

 protected:
  void sample(const TruthSnapshot& truth, const SampleTime& time, SampleSink* sink) override;

 private:
  struct Geodesy;
  GpsParameters parameters_;
  GpsErrorModel errors_;
  std::unique_ptr<Geodesy> geodesy_;
  double error_sum_m_ = 0.0;
  long fixes_ = 0;
};

struct TheodoliteParameters {
  SensorClock clock;
  StaticTransform mount;       // prism in base_link
  double noise_std_m = 0.002;  // per axis [m]
};

class TheodoliteModel : public SensorModel {
 public:
  TheodoliteModel(const TheodoliteParameters& parameters, std::uint64_t seed);

 protected:
  void sample(const TruthSnapshot& truth, const SampleTime& time, SampleSink* sink) override;

 private:
  TheodoliteParameters parameters_;
};

/// Publishes what the autopilot commands (the boat logs its commands, not the lagged thrust).
class ThrusterCommandLogger : public SensorModel {
 public:
  ThrusterCommandLogger(const SensorClock& clock, std::uint64_t seed);

 protected:
  void sample(const TruthSnapshot& truth, const SampleTime& time, SampleSink* sink) override;
};

class GroundTruthRecorder : public SensorModel {
 public:
  GroundTruthRecorder(const SensorClock& clock, std::uint64_t seed);

 protected:
  void sample(const TruthSnapshot& truth, const SampleTime& time, SampleSink* sink) override;
};

}  // namespace asv_simulation
