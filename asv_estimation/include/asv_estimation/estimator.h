// Common front end of the three filters: validation, reorder buffer and per-sensor counters.
//
// Measurements are queued with add*(); they are released to the filter in stamp order once the
// newest stamp seen is reorder_buffer_s ahead of them. Invalid values (NaN/Inf, absurd
// magnitudes, non-positive GPS covariance, NO_FIX), measurements older than what was already
// released and duplicate stamps of one sensor are rejected and counted, never fused. A stamp more
// than frontend.max_time_jump_s off the current timeline (ahead of the newest stamp or behind the
// released one) is rejected as out of order unless kTimelineConfirmations consecutive
// measurements confirm the new timeline (bag loop, clock step, pause): the filter then restarts.
#pragma once

#include "asv_estimation/params.h"
#include "asv_estimation/types.h"

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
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
  /// Restarts on another timeline (a forward or backward stamp jump beyond
  /// frontend.max_time_jump_s confirmed by kTimelineConfirmations consecutive measurements).
  std::uint64_t resets() const { return resets_; }
  static constexpr int kTimelineConfirmations = 10;
  /// Consecutive gated GPS fixes after which the next one is fused anyway (see gateGps).
  static constexpr int kGpsReacquireAfterGated = 10;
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

  /// One block of a diagonal initial covariance: `size` error-state entries from `offset` with
  /// standard deviation `std_dev` (in the units of those states).
  struct InitialStd {
    int offset;
    int size;
    double std_dev;
  };
  /// Initial covariance set-up of the three filters: diagonal, zero outside the named blocks.
  template <int Dim>
  static Eigen::Matrix<double, Dim, Dim> initialCovariance(
      std::initializer_list<InitialStd> blocks) {
    Eigen::Matrix<double, Dim, Dim> p = Eigen::Matrix<double, Dim, Dim>::Zero();
    for (const InitialStd& b : blocks)
      p.diagonal().segment(b.offset, b.size).setConstant(b.std_dev * b.std_dev);
    return p;
  }

  /// GPS update skeleton of the three filters: measurement covariance (symmetrized, variances
  /// floored at frontend.gps_min_variance_m2), innovation covariance and chi-squared gate.
  /// Returns true when the fix may be fused with *r (the caller applies its own update, with
  /// H P H^T + R recomputed from *covariance). A run of kGpsReacquireAfterGated consecutive
  /// gated fixes means the filter, not the receiver, is off (it dead-reckoned through an outage
  /// on a model that missed the wind or the current, and its covariance did not grow enough):
  /// the position block at `position_offset` of *covariance is then inflated by the squared
  /// innovation and the fix is fused (counted accepted), instead of locking the GPS out for good.
  template <int Dim>
  bool gateGps(const GpsSample& gps, const Eigen::Vector3d& innovation,
               const Eigen::Matrix<double, 3, Dim>& h, int position_offset,
               Eigen::Matrix<double, Dim, Dim>* covariance, Eigen::Matrix3d* r) {
    *r = 0.5 * (gps.covariance_ned + gps.covariance_ned.transpose());
    r->diagonal() = r->diagonal().cwiseMax(frontend_.gps_min_variance_m2);
    const Eigen::Matrix3d s = h * *covariance * h.transpose() + *r;
    SensorCounters& c = mutableCounters(Sensor::kGps);
    const double nis = innovation.dot(s.inverse() * innovation);
    c.last_innovation.assign(innovation.data(), innovation.data() + 3);
    c.last_nis = nis;
    if (nis <= frontend_.gps_gate_chi2) {
      consecutive_gps_gated_ = 0;
      ++c.accepted;
      return true;
    }
    if (!std::isfinite(nis) || ++consecutive_gps_gated_ < kGpsReacquireAfterGated) {
      ++c.rejected_gate;
      return false;
    }
    consecutive_gps_gated_ = 0;
    // The whole covariance is scaled (not only the position block): the velocity, the biases and
    // any force state drifted with the position, and keeping the correlations lets this fix
    // correct them too. Scaled by NIS / gate, the fix lies on the gate; the position block is
    // then inflated by the squared innovation once more so that the fix dominates.
    *covariance *= nis / frontend_.gps_gate_chi2;
    covariance->template block<3, 3>(position_offset, position_offset).diagonal().array() +=
        innovation.squaredNorm();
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
  int consecutive_gps_gated_ = 0;          // GPS fixes gated in a row (see gateGps)
  int timeline_candidates_ = 0;            // consecutive measurements off the current timeline
  double timeline_candidate_stamp_ = 0.0;  // [s] stamp of the last of them
  double newest_stamp_;
  double released_until_;
};

bool isFinite(const Eigen::MatrixXd& m);

}  // namespace asv_estimation
