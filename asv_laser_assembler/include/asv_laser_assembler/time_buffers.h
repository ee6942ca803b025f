// Time-ordered sample buffers of the nodding encoder and of the vehicle pose. Both reject bad
// samples (non-finite, out-of-order or duplicate stamps) with a reason instead of storing them,
// and never extrapolate: a time outside the buffer or inside a gap has no value.
#pragma once

#include <cstddef>
#include <deque>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace asv_laser_assembler {

enum class SampleStatus { kAccepted, kNonFinite, kOutOfOrder, kDuplicateStamp, kBadQuaternion };
const char* toString(SampleStatus status);

enum class LookupStatus { kOk, kOutside, kGap, kStalled };

/// Encoder angle samples stamped by the motor's own clock.
class EncoderBuffer {
 public:
  struct Sample {
    double time;   ///< [s] motor clock
    double angle;  ///< [rad] raw encoder reading
    double
        last_motion_time;  ///< [s] latest sample time at which the angle had moved by > tolerance
  };

  /// `stall_tolerance` [rad]: movement below this does not count as motion (stall detection).
  explicit EncoderBuffer(double stall_tolerance = 0.0) : stall_tolerance_(stall_tolerance) {}

  SampleStatus add(double time, double angle);
  /// Linear interpolation at `time`. kGap when the bracketing samples are more than `max_gap`
  /// [s] apart, kStalled when the encoder has not moved for more than `stall_timeout` [s].
  LookupStatus interpolate(double time, double max_gap, double stall_timeout, double* angle) const;

  /// Index i of the last sample with time_i <= time, or size() when time < front().time.
  std::size_t intervalIndex(double time) const;
  /// Drops samples older than `time`, keeping the last one at or before it (interpolation base).
  void discardBefore(double time);

  const Sample& operator[](std::size_t i) const { return samples_[i]; }
  std::size_t size() const { return samples_.size(); }
  bool empty() const { return samples_.empty(); }
  void clear() { samples_.clear(); }

 private:
  double stall_tolerance_;
  std::deque<Sample> samples_;
  double anchor_angle_ = 0.0;  ///< [rad] angle at the latest detected motion
};

/// Vehicle pose samples T_fixed_base (position linear, attitude slerp in between).
class PoseBuffer {
 public:
  struct Sample {
    double time;               ///< [s]
    Eigen::Vector3d position;  ///< [m] base origin in the fixed frame
    /// fixed <- base, unit, same hemisphere as its predecessor (unaligned: lives in a std::deque)
    Eigen::Quaternion<double, Eigen::DontAlign> orientation;
  };

  /// Quaternions are normalised; a norm off 1 by more than 1e-3 is rejected (kBadQuaternion).
  SampleStatus add(double time, const Eigen::Vector3d& position,
                   const Eigen::Quaterniond& orientation);
  LookupStatus interpolate(double time, double max_gap, Eigen::Vector3d* position,
                           Eigen::Quaterniond* orientation) const;

  std::size_t intervalIndex(double time) const;
  void discardBefore(double time);

  const Sample& operator[](std::size_t i) const { return samples_[i]; }
  std::size_t size() const { return samples_.size(); }
  bool empty() const { return samples_.empty(); }
  void clear() { samples_.clear(); }

 private:
  std::deque<Sample> samples_;
};

}  // namespace asv_laser_assembler
