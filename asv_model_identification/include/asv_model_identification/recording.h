// Time series the identification fits: measured motion (NED/FRD, the MB3D filter's frames) and the
// generalized thrust force computed from the commands. ROS-free; the bag reader fills it.
#pragma once

#include "asv_model_identification/fossen_model.h"

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace asv_model_identification {

class IdentificationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MotionSample {
  double stamp = 0.0;               // [s]
  State12 state = State12::Zero();  // see fossen_model.h (NED, ZYX Euler, FRD)
};

struct WrenchSample {
  double stamp = 0.0;                  // [s]
  Vector6d wrench = Vector6d::Zero();  // tau_m [N, N m] about the CoG, FRD
  double max_abs_thrust_n = 0.0;       // [N] largest single-thruster command
};

/// Accumulates samples, rejecting and counting non-finite values and stamps that do not increase.
class Recording {
 public:
  bool addMotion(const MotionSample& sample);
  bool addWrench(const WrenchSample& sample);

  const std::vector<MotionSample>& motion() const { return motion_; }
  const std::vector<WrenchSample>& wrenches() const { return wrenches_; }
  std::size_t rejectedMotion() const { return rejected_motion_; }
  std::size_t rejectedWrenches() const { return rejected_wrenches_; }

  /// Zero-order hold of the last command at `stamp`, zero without a command newer than
  /// `timeout_s` (as asv_estimation::ThrustInput does in the filter).
  Vector6d wrenchAt(double stamp, double timeout_s) const;

 private:
  std::vector<MotionSample> motion_;
  std::vector<WrenchSample> wrenches_;
  std::size_t rejected_motion_ = 0;
  std::size_t rejected_wrenches_ = 0;
};

}  // namespace asv_model_identification
