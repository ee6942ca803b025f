#include "asv_model_identification/recording.h"

#include <algorithm>
#include <cmath>

namespace asv_model_identification {

bool Recording::addMotion(const MotionSample& sample) {
  const bool in_order = motion_.empty() || sample.stamp > motion_.back().stamp;
  if (!std::isfinite(sample.stamp) || !sample.state.allFinite() || !in_order) {
    ++rejected_motion_;
    return false;
  }
  motion_.push_back(sample);
  return true;
}

bool Recording::addWrench(const WrenchSample& sample) {
  const bool in_order = wrenches_.empty() || sample.stamp > wrenches_.back().stamp;
  if (!std::isfinite(sample.stamp) || !sample.wrench.allFinite() ||
      !std::isfinite(sample.max_abs_thrust_n) || !in_order) {
    ++rejected_wrenches_;
    return false;
  }
  wrenches_.push_back(sample);
  return true;
}

Vector6d Recording::wrenchAt(double stamp, double timeout_s) const {
  const auto after = std::upper_bound(wrenches_.begin(), wrenches_.end(), stamp,
                                      [](double t, const WrenchSample& s) { return t < s.stamp; });
  if (after == wrenches_.begin()) return Vector6d::Zero();
  const WrenchSample& last = *(after - 1);
  if (stamp - last.stamp > timeout_s) return Vector6d::Zero();
  return last.wrench;
}

}  // namespace asv_model_identification
