// The paper's evaluation metrics (Hitz et al. 2014, Eq. 5-9), computed on interpolated,
// time-aligned streams.
#pragma once

#include <Eigen/Core>

#include <vector>

#include "asv_evaluation/trajectory.h"

namespace asv_evaluation {

/// One value per evaluation instant.
struct MetricSeries {
  std::vector<double> t;      // [s]
  std::vector<double> value;  // metric unit: [m], [m/s] or [rad]
  void push(double time, double v) {
    t.push_back(time);
    value.push_back(v);
  }
  std::size_t size() const { return value.size(); }
  void reserve(std::size_t n) {
    t.reserve(n);
    value.reserve(n);
  }
};

struct AlignmentOptions {
  double max_gap = 0.5;  // [s] longest stretch of an estimate across which it may be interpolated
};

/// Eq. 5, e_pos,k = ||p_k - p_l,k||: the estimate interpolated at every ground-truth stamp.
MetricSeries positionError(const Trajectory& estimate, const Trajectory& truth,
                           const AlignmentOptions& options);

/// Eq. 5 in the horizontal plane only (east, north): for fixes whose height is far noisier than
/// their position, or a vessel whose height the water fixes.
MetricSeries horizontalPositionError(const Trajectory& estimate, const Trajectory& truth,
                                     const AlignmentOptions& options);

/// Eq. 6, e_vel,k = ||v_k - v_l,k||: at every ground-truth stamp where both have a velocity.
MetricSeries velocityError(const Trajectory& estimate, const Trajectory& truth,
                           const AlignmentOptions& options);

/// Eq. 7-9 over consecutive samples. With resample_period > 0 [s] the estimate is first resampled
/// on a common grid (so filters publishing at different rates compare fairly); otherwise its own
/// samples are used. Eq. 9 is taken literally: |ln(q_{k+1} q_k^-1)|, i.e. half the rotation angle.
MetricSeries positionDiscontinuity(const Trajectory& estimate, double resample_period);
MetricSeries velocityDiscontinuity(const Trajectory& estimate, double resample_period);
MetricSeries attitudeDiscontinuity(const Trajectory& estimate, double resample_period);

/// Roll, pitch and heading errors [rad] (ZYX Euler angles of the ENU/FLU attitudes, wrapped to
/// [-pi, pi)) at every ground-truth stamp with attitude.
struct AttitudeErrors {
  MetricSeries roll, pitch, yaw;
};
AttitudeErrors attitudeErrors(const Trajectory& estimate, const Trajectory& truth,
                              const AlignmentOptions& options);

/// A point mounted on the boat -> base_link (the centre of gravity): p_base = p - R(q) * lever_arm,
/// lever arm in base_link [m]. Used for the theodolite prism (1.16 m above the CoG in the paper)
/// and for the GPS antenna, so that the baseline is judged at the point the truth and the
/// estimates describe (left at the antenna, the baseline would carry its lever arm as error).
/// q comes from `attitude_source` at each stamp (samples without one are left out); with
/// use_attitude false the lever arm is removed as if the boat were level (the paper's second
/// option for the prism: the residual is < 0.1 m at 5 deg).
Trajectory mountedPointToBaseLink(const Trajectory& point, const Eigen::Vector3d& lever_arm,
                                  const Trajectory* attitude_source, bool use_attitude,
                                  const AlignmentOptions& options);

}  // namespace asv_evaluation
