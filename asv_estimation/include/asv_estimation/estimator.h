// Common front end of the three filters: validation, reorder buffer and per-sensor counters.
//
// Measurements are queued with add*(); they are released to the filter in stamp order once the
// newest stamp seen is reorder_buffer_s ahead of them. Invalid values (NaN/Inf, absurd
// magnitudes, non-positive GPS covariance, NO_FIX), measurements older than what was already
// released and duplicate stamps of one sensor are rejected and counted, never fused.
#pragma once

#include "asv_estimation/params.h"
#include "asv_estimation/types.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <map>
#include <tuple>
#include <utility>

namespace asv_estimation {

class Estimator {
 public:
  explicit Estimator(const FrontendParams& frontend);
  virtual ~Estimator() = default;

  /// Queue a measurement. Returns false when it was rejected (and counted) on entry.
  bool addImu(const ImuSample& imu);
  bool addGps(const GpsSample& gps);
  bool addCompass(const CompassSample& compass);
  bool addThrust(const ThrustSample& thrust);
  /// Releases every buffered measurement (end of a recording).
  void flush();

  virtual const char* name() const = 0;
  virtual bool initialized() const = 0;
  /// Estimate at the stamp of the last released measurement.
  virtual NavState state() const = 0;

  const SensorCounters& counters(Sensor sensor) const {
    return counters_[static_cast<std::size_t>(sensor)];
  }
  std::uint64_t resets() const { return resets_; }
  /// Stamp [s] of the last measurement handed to the filter (NaN before the first).
  double releasedUntil() const { return released_until_; }
  std::size_t buffered() const { return buffer_.size(); }
  const FrontendParams& frontend() const { return frontend_; }
  /// Antenna position [m] relative to the CoG in FRD (the ROS wrapper sets it from TF).
  void setGpsLeverArm(const Eigen::Vector3d& lever_arm_frd) {
    frontend_.gps_lever_arm_frd = lever_arm_frd;
  }

  // Direct, unbuffered processing: used by the buffer and by benchmarks. Inputs must be valid and
  // in stamp order.
  virtual void processImu(const ImuSample& imu) = 0;
  virtual void processGps(const GpsSample& gps) = 0;
  virtual void processCompass(const CompassSample& compass) = 0;
  virtual void processThrust(const ThrustSample& thrust) = 0;

 protected:
  /// Number of thrust values expected per command; a negative value means commands are ignored.
  virtual int expectedThrusterCount() const = 0;
  virtual double maxThrust() const { return 0.0; }
  /// Back to the uninitialized state (after a forward time jump).
  virtual void reset() = 0;

  SensorCounters& mutableCounters(Sensor sensor) {
    return counters_[static_cast<std::size_t>(sensor)];
  }
  /// Result of one chi-squared-gated EKF update; returns true when it may be fused.
  template <int N>
  bool gateAndRecord(Sensor sensor, const Eigen::Matrix<double, N, 1>& innovation,
                     const Eigen::Matrix<double, N, N>& innovation_covariance, double gate_chi2) {
    SensorCounters& c = mutableCounters(sensor);
    const double nis = innovation.dot(innovation_covariance.inverse() * innovation);
    c.last_innovation.assign(innovation.data(), innovation.data() + N);
    c.last_nis = nis;
    if (!(nis <= gate_chi2)) {  // also catches NaN
      ++c.rejected_gate;
      return false;
    }
    ++c.accepted;
    return true;
  }

  FrontendParams frontend_;

 private:
  struct Pending {
    Sensor sensor = Sensor::kImu;
    ImuSample imu;
    GpsSample gps;
    CompassSample compass;
    ThrustSample thrust;
  };
  bool admit(Sensor sensor, double stamp, bool valid);
  void enqueue(double stamp, Pending&& pending);
  void release(double up_to_stamp);
  void dispatch(const Pending& pending);

  std::array<SensorCounters, kSensorCount> counters_;
  // Ordered by stamp, then by sensor (equal stamps are fused in a fixed order, whatever their
  // arrival order), then by arrival.
  std::map<std::tuple<double, std::size_t, std::uint64_t>, Pending> buffer_;
  std::array<double, kSensorCount> last_stamp_;  // last stamp admitted per sensor
  std::uint64_t sequence_ = 0;
  std::uint64_t resets_ = 0;
  double newest_stamp_;
  double released_until_;
};

bool isFinite(const Eigen::MatrixXd& m);

}  // namespace asv_estimation
