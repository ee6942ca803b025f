// A time-ordered trajectory (position, attitude, world-frame velocity) that is sampled between its
// stamps by interpolation. Evaluation aligns every stream through this class, never by nearest
// index: sensor and estimator stamps do not coincide and their rates differ.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace asv_evaluation {

struct TrajectorySample {
  double t = 0.0;                                                // [s]
  Eigen::Vector3d position = Eigen::Vector3d::Zero();            // [m] in the world frame (map)
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body (base_link) to world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();            // [m/s] in the world frame
  bool has_attitude = false;
  bool has_velocity = false;
};

class Trajectory {
 public:
  Trajectory() = default;
  explicit Trajectory(std::string name) : name_(std::move(name)) {}

  /// Appends a sample. Samples must come with strictly increasing stamps and finite values;
  /// anything else is rejected (returns false) and counted, so one bad message cannot bend a
  /// metric.
  bool append(const TrajectorySample& sample);

  /// Interpolated sample at t (position and velocity linearly, attitude by slerp). False outside
  /// [front().t, back().t] or across a gap longer than max_gap [s].
  bool interpolate(double t, double max_gap, TrajectorySample* out) const;

  /// Velocity by central differences of the positions over +-half_window [s] (the paper's
  /// "derived velocity" of the theodolite and the GPS baseline). Samples whose window is not
  /// covered keep has_velocity = false.
  Trajectory withDifferentiatedVelocity(double half_window) const;

  const std::vector<TrajectorySample>& samples() const { return samples_; }
  /// Releases the growth slack of the sample storage (up to as much again) once complete.
  void shrinkToFit() { samples_.shrink_to_fit(); }
  const std::string& name() const { return name_; }
  std::size_t rejected() const { return rejected_; }
  bool empty() const { return samples_.empty(); }

 private:
  std::string name_;
  std::vector<TrajectorySample> samples_;
  std::size_t rejected_ = 0;
};

}  // namespace asv_evaluation
