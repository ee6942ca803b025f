#include "asv_evaluation/trajectory.h"

#include <algorithm>
#include <cmath>

namespace asv_evaluation {

bool Trajectory::append(const TrajectorySample& s) {
  const bool finite = std::isfinite(s.t) && s.position.allFinite() &&
                      (!s.has_attitude || s.attitude.coeffs().allFinite()) &&
                      (!s.has_velocity || s.velocity.allFinite());
  const bool ordered = samples_.empty() || s.t > samples_.back().t;
  if (!finite || !ordered || (s.has_attitude && s.attitude.norm() < 1e-9)) {
    ++rejected_;
    return false;
  }
  samples_.push_back(s);
  if (s.has_attitude) samples_.back().attitude.normalize();
  return true;
}

bool Trajectory::interpolate(double t, double max_gap, TrajectorySample* out) const {
  if (samples_.empty() || !std::isfinite(t) || t < samples_.front().t || t > samples_.back().t) {
    return false;
  }
  const auto upper =
      std::lower_bound(samples_.begin(), samples_.end(), t,
                       [](const TrajectorySample& s, double time) { return s.t < time; });
  if (upper->t == t) {
    *out = *upper;
    return true;
  }
  const TrajectorySample& b = *upper;
  const TrajectorySample& a = *(upper - 1);
  if (b.t - a.t > max_gap) return false;
  const double w = (t - a.t) / (b.t - a.t);
  out->t = t;
  out->position = (1.0 - w) * a.position + w * b.position;
  out->has_attitude = a.has_attitude && b.has_attitude;
  out->attitude =
      out->has_attitude ? a.attitude.slerp(w, b.attitude) : Eigen::Quaterniond::Identity();
  out->has_velocity = a.has_velocity && b.has_velocity;
  out->velocity = out->has_velocity ? Eigen::Vector3d((1.0 - w) * a.velocity + w * b.velocity)
                                    : Eigen::Vector3d::Zero();
  return true;
}

Trajectory Trajectory::withDifferentiatedVelocity(double half_window) const {
  Trajectory result(name_);
  result.samples_ = samples_;
  result.rejected_ = rejected_;
  if (samples_.empty()) return result;
  const double t_first = samples_.front().t;
  const double t_last = samples_.back().t;
  for (TrajectorySample& s : result.samples_) {
    s.has_velocity = false;
    const double t0 = s.t - half_window;
    const double t1 = s.t + half_window;
    if (t0 < t_first || t1 > t_last) continue;
    TrajectorySample a, b;
    // A gap of more than the window means a dropout: no velocity is better than a wrong one.
    if (!interpolate(t0, 2.0 * half_window, &a) || !interpolate(t1, 2.0 * half_window, &b))
      continue;
    s.velocity = (b.position - a.position) / (t1 - t0);
    s.has_velocity = true;
  }
  return result;
}

}  // namespace asv_evaluation
