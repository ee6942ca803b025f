#include "asv_laser_assembler/time_buffers.h"

#include <algorithm>
#include <cmath>

namespace asv_laser_assembler {

const char* toString(SampleStatus status) {
  switch (status) {
    case SampleStatus::kAccepted:
      return "accepted";
    case SampleStatus::kNonFinite:
      return "non-finite value or stamp";
    case SampleStatus::kOutOfOrder:
      return "stamp older than the previous sample";
    case SampleStatus::kDuplicateStamp:
      return "duplicate stamp";
    case SampleStatus::kBadQuaternion:
      return "quaternion norm not 1";
  }
  return "unknown";
}

namespace {

template <typename Deque>
SampleStatus checkOrder(const Deque& samples, double time) {
  if (samples.empty()) return SampleStatus::kAccepted;
  if (time == samples.back().time) return SampleStatus::kDuplicateStamp;
  if (time < samples.back().time) return SampleStatus::kOutOfOrder;
  return SampleStatus::kAccepted;
}

template <typename Deque>
std::size_t lastAtOrBefore(const Deque& samples, double time) {
  if (samples.empty() || time < samples.front().time) return samples.size();
  auto it =
      std::upper_bound(samples.begin(), samples.end(), time,
                       [](double t, const typename Deque::value_type& s) { return t < s.time; });
  return static_cast<std::size_t>(std::distance(samples.begin(), it)) - 1;
}

template <typename Deque>
void dropOlder(Deque* samples, double time) {
  const std::size_t i = lastAtOrBefore(*samples, time);
  if (i < samples->size() && i > 0) samples->erase(samples->begin(), samples->begin() + i);
}

}  // namespace

SampleStatus EncoderBuffer::add(double time, double angle) {
  if (!std::isfinite(time) || !std::isfinite(angle)) return SampleStatus::kNonFinite;
  const SampleStatus order = checkOrder(samples_, time);
  if (order != SampleStatus::kAccepted) return order;
  double last_motion_time = time;
  if (!samples_.empty()) {
    if (std::abs(angle - anchor_angle_) > stall_tolerance_) {
      anchor_angle_ = angle;
    } else {
      last_motion_time = samples_.back().last_motion_time;
    }
  } else {
    anchor_angle_ = angle;
  }
  samples_.push_back(Sample{time, angle, last_motion_time});
  return SampleStatus::kAccepted;
}

std::size_t EncoderBuffer::intervalIndex(double time) const {
  return lastAtOrBefore(samples_, time);
}

LookupStatus EncoderBuffer::interpolate(double time, double max_gap, double stall_timeout,
                                        double* angle) const {
  const std::size_t i = intervalIndex(time);
  if (i >= samples_.size()) return LookupStatus::kOutside;
  const Sample& a = samples_[i];
  if (time == a.time) {
    *angle = a.angle;
    if (time - a.last_motion_time > stall_timeout) return LookupStatus::kStalled;
    return LookupStatus::kOk;
  }
  {
    if (i + 1 >= samples_.size()) return LookupStatus::kOutside;
    const Sample& b = samples_[i + 1];
    if (b.time - a.time > max_gap) return LookupStatus::kGap;
    *angle = a.angle + (time - a.time) / (b.time - a.time) * (b.angle - a.angle);
    // An interval that ends with motion is moving, however long the encoder stood before it.
    const bool interval_moving = b.last_motion_time > a.last_motion_time;
    if (!interval_moving && time - a.last_motion_time > stall_timeout) {
      return LookupStatus::kStalled;
    }
  }
  return LookupStatus::kOk;
}

void EncoderBuffer::discardBefore(double time) {
  dropOlder(&samples_, time);
}

SampleStatus PoseBuffer::add(double time, const Eigen::Vector3d& position,
                             const Eigen::Quaterniond& orientation) {
  if (!std::isfinite(time) || !position.allFinite() || !orientation.coeffs().allFinite()) {
    return SampleStatus::kNonFinite;
  }
  const double norm = orientation.norm();
  if (std::abs(norm - 1.0) > 1e-3) return SampleStatus::kBadQuaternion;
  const SampleStatus order = checkOrder(samples_, time);
  if (order != SampleStatus::kAccepted) return order;
  Eigen::Quaterniond q = orientation.normalized();
  // Keeping neighbours in one hemisphere lets interpolation take the short way without a test.
  if (!samples_.empty() && samples_.back().orientation.coeffs().dot(q.coeffs()) < 0.0) {
    q.coeffs() = -q.coeffs();
  }
  samples_.push_back(Sample{time, position, q});
  return SampleStatus::kAccepted;
}

std::size_t PoseBuffer::intervalIndex(double time) const {
  return lastAtOrBefore(samples_, time);
}

LookupStatus PoseBuffer::interpolate(double time, double max_gap, Eigen::Vector3d* position,
                                     Eigen::Quaterniond* orientation) const {
  const std::size_t i = intervalIndex(time);
  if (i >= samples_.size()) return LookupStatus::kOutside;
  const Sample& a = samples_[i];
  if (time == a.time) {
    *position = a.position;
    *orientation = a.orientation;
    return LookupStatus::kOk;
  }
  if (i + 1 >= samples_.size()) return LookupStatus::kOutside;
  const Sample& b = samples_[i + 1];
  if (b.time - a.time > max_gap) return LookupStatus::kGap;
  const double s = (time - a.time) / (b.time - a.time);
  *position = a.position + s * (b.position - a.position);
  *orientation = Eigen::Quaterniond(a.orientation).slerp(s, Eigen::Quaterniond(b.orientation));
  return LookupStatus::kOk;
}

void PoseBuffer::discardBefore(double time) {
  dropOlder(&samples_, time);
}

}  // namespace asv_laser_assembler
