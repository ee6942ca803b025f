#include "asv_evaluation/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace asv_evaluation {

namespace {

double wrapAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a < 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

// ZYX Euler angles (roll, pitch, yaw) of a body-to-world rotation.
Eigen::Vector3d rollPitchYaw(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double pitch = std::asin(std::max(-1.0, std::min(1.0, -r(2, 0))));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return Eigen::Vector3d(roll, pitch, yaw);
}

std::vector<TrajectorySample> resampled(const Trajectory& estimate, double period) {
  if (period <= 0.0 || estimate.empty()) return estimate.samples();
  std::vector<TrajectorySample> out;
  const double t0 = estimate.samples().front().t, t1 = estimate.samples().back().t;
  // Integer steps from t0 keep the grid free of accumulated rounding.
  for (std::size_t k = 0;; ++k) {
    const double t = t0 + static_cast<double>(k) * period;
    if (t > t1) break;
    TrajectorySample s;
    if (estimate.interpolate(t, std::numeric_limits<double>::infinity(), &s)) out.push_back(s);
  }
  return out;
}

}  // namespace

namespace {

/// Eq. 5 at every truth stamp; `horizontal`: east and north only.
MetricSeries positionDistance(const Trajectory& estimate, const Trajectory& truth,
                              const AlignmentOptions& options, bool horizontal) {
  MetricSeries series;
  series.reserve(truth.samples().size());  // no growth slack: a 2 h series is ~10 MB
  for (const TrajectorySample& gt : truth.samples()) {
    TrajectorySample est;
    if (!estimate.interpolate(gt.t, options.max_gap, &est)) continue;
    const Eigen::Vector3d d = est.position - gt.position;
    series.push(gt.t, horizontal ? d.head<2>().norm() : d.norm());
  }
  return series;
}

}  // namespace

MetricSeries positionError(const Trajectory& estimate, const Trajectory& truth,
                           const AlignmentOptions& options) {
  return positionDistance(estimate, truth, options, false);
}

MetricSeries horizontalPositionError(const Trajectory& estimate, const Trajectory& truth,
                                     const AlignmentOptions& options) {
  return positionDistance(estimate, truth, options, true);
}

MetricSeries velocityError(const Trajectory& estimate, const Trajectory& truth,
                           const AlignmentOptions& options) {
  MetricSeries series;
  series.reserve(truth.samples().size());
  for (const TrajectorySample& gt : truth.samples()) {
    if (!gt.has_velocity) continue;
    TrajectorySample est;
    if (!estimate.interpolate(gt.t, options.max_gap, &est) || !est.has_velocity) continue;
    series.push(gt.t, (est.velocity - gt.velocity).norm());
  }
  return series;
}

MetricSeries positionDiscontinuity(const Trajectory& estimate, double resample_period) {
  const std::vector<TrajectorySample> s = resampled(estimate, resample_period);
  MetricSeries series;
  for (std::size_t k = 0; k + 1 < s.size(); ++k)
    series.push(s[k].t, (s[k + 1].position - s[k].position).norm());
  return series;
}

MetricSeries velocityDiscontinuity(const Trajectory& estimate, double resample_period) {
  const std::vector<TrajectorySample> s = resampled(estimate, resample_period);
  MetricSeries series;
  for (std::size_t k = 0; k + 1 < s.size(); ++k) {
    if (!s[k].has_velocity || !s[k + 1].has_velocity) continue;
    series.push(s[k].t, (s[k + 1].velocity - s[k].velocity).norm());
  }
  return series;
}

MetricSeries attitudeDiscontinuity(const Trajectory& estimate, double resample_period) {
  const std::vector<TrajectorySample> s = resampled(estimate, resample_period);
  MetricSeries series;
  for (std::size_t k = 0; k + 1 < s.size(); ++k) {
    if (!s[k].has_attitude || !s[k + 1].has_attitude) continue;
    const Eigen::Quaterniond dq = s[k + 1].attitude * s[k].attitude.inverse();
    // |ln q| of a unit quaternion is half its rotation angle; atan2 keeps it exact near zero.
    const double half_angle = std::atan2(dq.vec().norm(), std::abs(dq.w()));
    series.push(s[k].t, half_angle);
  }
  return series;
}

AttitudeErrors attitudeErrors(const Trajectory& estimate, const Trajectory& truth,
                              const AlignmentOptions& options) {
  AttitudeErrors errors;
  for (MetricSeries* s : {&errors.roll, &errors.pitch, &errors.yaw})
    s->reserve(truth.samples().size());
  for (const TrajectorySample& gt : truth.samples()) {
    if (!gt.has_attitude) continue;
    TrajectorySample est;
    if (!estimate.interpolate(gt.t, options.max_gap, &est) || !est.has_attitude) continue;
    const Eigen::Vector3d e = rollPitchYaw(est.attitude) - rollPitchYaw(gt.attitude);
    errors.roll.push(gt.t, wrapAngle(e.x()));
    errors.pitch.push(gt.t, wrapAngle(e.y()));
    errors.yaw.push(gt.t, wrapAngle(e.z()));
  }
  return errors;
}

Trajectory mountedPointToBaseLink(const Trajectory& point, const Eigen::Vector3d& lever_arm,
                                  const Trajectory* attitude_source, bool use_attitude,
                                  const AlignmentOptions& options) {
  Trajectory cog(point.name());
  for (TrajectorySample s : point.samples()) {
    Eigen::Vector3d offset = lever_arm;
    if (use_attitude) {
      TrajectorySample att;
      if (attitude_source == nullptr || !attitude_source->interpolate(s.t, options.max_gap, &att) ||
          !att.has_attitude) {
        continue;  // no attitude at this instant: leaving it out beats a wrong correction
      }
      offset = att.attitude * lever_arm;
    }
    s.position -= offset;
    s.has_velocity = false;
    cog.append(s);
  }
  return cog;
}

}  // namespace asv_evaluation
