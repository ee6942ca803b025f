#include "asv_estimation/estimator.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace asv_estimation {

const char* sensorName(Sensor sensor) {
  switch (sensor) {
    case Sensor::kImu:
      return "imu";
    case Sensor::kGps:
      return "gps";
    case Sensor::kCompass:
      return "compass";
    case Sensor::kThrusters:
      return "thrusters";
    case Sensor::kMapFix:
      return "map_fix";
  }
  return "unknown";
}

bool isFinite(const Eigen::MatrixXd& m) {
  return m.allFinite();
}

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A measurement covariance the filters can fuse: finite, symmetric (to rounding), positive
/// variances, positive definite.
bool usableCovariance(const Eigen::Matrix3d& covariance) {
  if (!covariance.allFinite()) return false;
  const Eigen::Matrix3d sym = 0.5 * (covariance + covariance.transpose());
  return (sym - covariance).cwiseAbs().maxCoeff() <= 1e-9 * (1.0 + sym.norm()) &&
         sym.diagonal().minCoeff() > 0.0 && sym.llt().info() == Eigen::Success;
}
}  // namespace

Estimator::Estimator(const FrontendParams& frontend)
    : frontend_(frontend), newest_stamp_(kNaN), released_until_(kNaN) {
  last_stamp_.fill(kNaN);
}

bool Estimator::admit(Sensor sensor, double stamp, bool valid) {
  SensorCounters& c = mutableCounters(sensor);
  if (!valid || !std::isfinite(stamp)) {
    ++c.rejected_invalid;
    return false;
  }
  if (std::isfinite(newest_stamp_)) {
    // A stamp beyond max_time_jump_s of the current timeline is either one stray stamp (a glitch,
    // an unset header) or the start of another timeline (a bag loop, a clock step, a pause).
    // Only a run of kTimelineConfirmations consecutive measurements agreeing on the new timeline
    // restarts the filter there; a stray stamp is rejected and cannot move the timeline.
    const double reference = std::isfinite(released_until_) ? released_until_ : newest_stamp_;
    const bool off_timeline = stamp > newest_stamp_ + frontend_.max_time_jump_s ||
                              stamp < reference - frontend_.max_time_jump_s;
    if (!off_timeline) {
      timeline_candidates_ = 0;
    } else {
      const bool continues_candidate =
          timeline_candidates_ > 0 &&
          std::abs(stamp - timeline_candidate_stamp_) <= frontend_.max_time_jump_s;
      timeline_candidates_ = continues_candidate ? timeline_candidates_ + 1 : 1;
      timeline_candidate_stamp_ = stamp;
      if (timeline_candidates_ < kTimelineConfirmations) {
        ++c.rejected_out_of_order;
        return false;
      }
      // The model cannot bridge the gap (or the time went backwards): finish what is queued,
      // then start over at the next fix of the new timeline.
      release(std::numeric_limits<double>::infinity());
      restartFilter();
      ++resets_;
      last_stamp_.fill(kNaN);
      newest_stamp_ = kNaN;
      released_until_ = kNaN;
      timeline_candidates_ = 0;
    }
  }
  const std::size_t index = static_cast<std::size_t>(sensor);
  if (std::isfinite(released_until_) && stamp < released_until_) {
    ++c.rejected_out_of_order;  // older than the reorder buffer
    return false;
  }
  if (stamp == last_stamp_[index]) {
    ++c.rejected_out_of_order;  // duplicate
    return false;
  }
  // A stamp older than the last one of the same sensor but still inside the buffer is a
  // reordering the buffer exists for; an exact duplicate in the buffer is caught here.
  for (const auto& entry : buffer_) {
    if (std::get<0>(entry.first) == stamp && entry.second.sensor == sensor) {
      ++c.rejected_out_of_order;
      return false;
    }
  }
  if (!std::isfinite(last_stamp_[index]) || stamp > last_stamp_[index]) last_stamp_[index] = stamp;
  return true;
}

void Estimator::enqueue(double stamp, Pending&& pending) {
  const std::size_t sensor_rank = static_cast<std::size_t>(pending.sensor);
  buffer_.emplace(std::make_tuple(stamp, sensor_rank, sequence_++), std::move(pending));
  if (!std::isfinite(newest_stamp_) || stamp > newest_stamp_) newest_stamp_ = stamp;
  release(newest_stamp_ - frontend_.reorder_buffer_s);
}

void Estimator::release(double up_to_stamp) {
  while (!buffer_.empty() && std::get<0>(buffer_.begin()->first) <= up_to_stamp) {
    const Pending pending = std::move(buffer_.begin()->second);
    released_until_ = std::get<0>(buffer_.begin()->first);
    buffer_.erase(buffer_.begin());
    dispatch(pending);
    checkHealth(pending.sensor, released_until_);
    if (!fusesMapFixes()) continue;
    // The motion history bridges late map fixes: one entry per released stamp, as far back as a
    // fix may be late (plus the reorder buffer it waited in).
    if (motion_history_.empty() || released_until_ > motion_history_.back().stamp)
      motion_history_.push_back(MotionSample{released_until_, motion_ned_});
    else
      motion_history_.back().motion_ned = motion_ned_;
    const double keep_from =
        released_until_ - map_fix_.max_delay_s - frontend_.reorder_buffer_s - 0.5;
    while (motion_history_.size() > 2 && motion_history_[1].stamp < keep_from)
      motion_history_.pop_front();
  }
}

std::string Estimator::divergenceReason() const {
  const NavState s = state();
  const Eigen::Vector3d position_variance = s.pose_covariance.diagonal().head<3>();
  std::ostringstream why;
  if (!s.position_ned.allFinite() || !s.velocity_frd.allFinite() ||
      !s.orientation_ned_frd.coeffs().allFinite() || !s.pose_covariance.allFinite() ||
      !s.twist_covariance.allFinite()) {
    why << "non-finite state or covariance";
  } else if (s.velocity_frd.norm() > frontend_.max_speed_mps) {
    why << "speed " << s.velocity_frd.norm() << " m/s above frontend.max_speed_mps ("
        << frontend_.max_speed_mps << ")";
  } else if (position_variance.minCoeff() < 0.0 ||
             position_variance.maxCoeff() >
                 frontend_.max_position_std_m * frontend_.max_position_std_m) {
    why << "position variance " << position_variance.maxCoeff()
        << " m^2 beyond frontend.max_position_std_m (" << frontend_.max_position_std_m
        << " m) or negative";
  } else {
    for (Sensor sensor : {Sensor::kCompass, Sensor::kMapFix}) {
      const int gated = consecutive_gated_[static_cast<std::size_t>(sensor)];
      if (gated < frontend_.max_consecutive_gated) continue;
      why << gated << " " << sensorName(sensor)
          << " measurements gated in a row (frontend.max_consecutive_gated)";
      break;
    }
  }
  return why.str();
}

void Estimator::checkHealth(Sensor sensor, double stamp) {
  if (sensor == Sensor::kImu && ++imu_since_health_check_ < kImuSamplesPerHealthCheck) return;
  imu_since_health_check_ = 0;
  if (!initialized()) return;
  const std::string why = divergenceReason();
  if (why.empty()) return;
  // A diverged state is not an estimate: start over from the next fixes, as after a new
  // timeline, and say so (status, diagnostics, the headless summary).
  restartFilter();
  ++divergences_;
  if (divergence_log_.size() < kDivergencesLogged) divergence_log_.push_back({stamp, why});
}

void Estimator::restartFilter() {
  reset();
  motion_history_.clear();
  consecutive_gated_.fill(0);
  consecutive_gps_gated_ = 0;
}

void Estimator::flush() {
  release(std::numeric_limits<double>::infinity());
}

void Estimator::dispatch(const Pending& pending) {
  switch (pending.sensor) {
    case Sensor::kImu:
      processImu(pending.imu);
      break;
    case Sensor::kGps:
      processGps(pending.gps);
      break;
    case Sensor::kCompass:
      compass_repeats_ = pending.compass.heading == last_released_compass_heading_;
      last_released_compass_heading_ = pending.compass.heading;
      processCompass(pending.compass);
      break;
    case Sensor::kThrusters:
      processThrust(pending.thrust);
      break;
    case Sensor::kMapFix:
      processMapFix(pending.map_fix, Eigen::Vector3d::Zero(), 0.0);
      break;
  }
}

void Estimator::processMapFix(const MapFixSample&, const Eigen::Vector3d&, double) {
  ++mutableCounters(Sensor::kMapFix).rejected_invalid;  // no map-offset state in this filter
}

void Estimator::setMapOffsetPrior(const Eigen::Vector3d& offset_ned,
                                  const Eigen::Matrix3d& covariance_ned) {
  map_offset_prior_.known = true;
  map_offset_prior_.mean_ned = offset_ned;
  map_offset_prior_.covariance_ned = 0.5 * (covariance_ned + covariance_ned.transpose());
  applyMapOffsetPrior();
}

void Estimator::setMapOffsetPriorFromGpsStatistics() {
  const double h = gps_offset_.horizontal_std_m, v = gps_offset_.vertical_std_m;
  setMapOffsetPrior(Eigen::Vector3d::Zero(), Eigen::Vector3d(h * h, h * h, v * v).asDiagonal());
}

bool Estimator::addMapFix(const MapFixSample& fix) {
  SensorCounters& c = mutableCounters(Sensor::kMapFix);
  const bool valid = fusesMapFixes() && std::isfinite(fix.stamp) && fix.position_ned.allFinite() &&
                     usableCovariance(fix.covariance_ned);
  if (!valid) {
    ++c.rejected_invalid;
    return false;
  }
  // A fix can neither start a timeline nor confirm a new one: it must lie on the current one.
  // Sweeps are registered in order, so a fix not newer than the last one is a duplicate (or a
  // replay) and would be fused twice.
  const std::size_t index = static_cast<std::size_t>(Sensor::kMapFix);
  if (!std::isfinite(newest_stamp_) || fix.stamp > newest_stamp_ + frontend_.max_time_jump_s ||
      fix.stamp <= last_stamp_[index]) {
    ++c.rejected_out_of_order;
    return false;
  }
  if (!std::isfinite(released_until_) || fix.stamp >= released_until_) {
    if (!admit(Sensor::kMapFix, fix.stamp, true)) return false;
    Pending p;
    p.sensor = Sensor::kMapFix;
    p.map_fix = fix;
    enqueue(fix.stamp, std::move(p));
    return true;
  }
  // Late: bridged with the predicted motion since its stamp.
  const double delay = released_until_ - fix.stamp;
  if (delay > map_fix_.max_delay_s || motion_history_.empty() ||
      fix.stamp < motion_history_.front().stamp) {
    ++c.rejected_out_of_order;
    return false;
  }
  auto after =
      std::lower_bound(motion_history_.begin(), motion_history_.end(), fix.stamp,
                       [](const MotionSample& m, double stamp) { return m.stamp < stamp; });
  Eigen::Vector3d motion_at_fix = after->motion_ned;
  if (after != motion_history_.begin() && after->stamp > fix.stamp) {
    const MotionSample& before = *(after - 1);
    const double w = (fix.stamp - before.stamp) / (after->stamp - before.stamp);
    motion_at_fix = (1.0 - w) * before.motion_ned + w * after->motion_ned;
  }
  if (!(fix.stamp <= last_stamp_[index])) last_stamp_[index] = fix.stamp;  // also when NaN
  processMapFix(fix, motion_ned_ - motion_at_fix, delay);
  return true;
}

bool Estimator::addImu(const ImuSample& imu) {
  // An accelerometer on a floating boat always measures about g: three exact zeros are a driver
  // that leaves the field unset (an orientation-only AHRS), not a measurement, and would tilt
  // every filter's attitude to nowhere.
  const bool unset_acceleration = (imu.specific_force_frd.array() == 0.0).all();
  const bool valid = !unset_acceleration && imu.angular_velocity_frd.allFinite() &&
                     imu.specific_force_frd.allFinite() &&
                     imu.specific_force_frd.norm() <= frontend_.max_specific_force_mps2 &&
                     imu.angular_velocity_frd.norm() <= frontend_.max_angular_rate_radps;
  if (valid && !gravityCheck(imu)) {
    ++mutableCounters(Sensor::kImu).rejected_invalid;
    return false;
  }
  if (!admit(Sensor::kImu, imu.stamp, valid)) return false;
  Pending p;
  p.sensor = Sensor::kImu;
  p.imu = imu;
  enqueue(imu.stamp, std::move(p));
  return true;
}

bool Estimator::gravityCheck(const ImuSample& imu) {
  if (!imu_refusal_.empty()) return false;
  if (gravity_checked_ || frontend_.gravity_check_s <= 0.0) return true;
  if (gravity_samples_ == 0) gravity_check_from_s_ = imu.stamp;
  gravity_sum_frd_ += imu.specific_force_frd;
  ++gravity_samples_;
  if (imu.stamp - gravity_check_from_s_ < frontend_.gravity_check_s || gravity_samples_ < 2)
    return true;
  gravity_checked_ = true;
  // At rest and on average underway the accelerometer measures the reaction to gravity: up,
  // -z in FRD, about g. Waves and turns average out over the window; a mounting rotated in TF
  // (an IMU stamped in base_link but mounted on its side) does not.
  constexpr double kStandardGravityMps2 = 9.80665;
  const Eigen::Vector3d mean = gravity_sum_frd_ / gravity_samples_;
  const double tilt = std::acos(std::max(-1.0, std::min(1.0, -mean.z() / mean.norm())));
  std::ostringstream why;
  if (!(mean.norm() > 0.5 * kStandardGravityMps2 && mean.norm() < 1.5 * kStandardGravityMps2)) {
    why << "mean specific force over the first " << frontend_.gravity_check_s << " s is "
        << mean.norm() << " m/s^2, not about g: the accelerometer (or its units) is wrong";
  } else if (!(tilt <= frontend_.max_gravity_tilt_rad)) {
    why << "mean specific force over the first " << frontend_.gravity_check_s << " s points "
        << tilt << " rad from base_link's up (imu.max_gravity_tilt_rad "
        << frontend_.max_gravity_tilt_rad << "): the IMU's mounting in TF is wrong";
  }
  if (why.str().empty()) return true;
  imu_refusal_ = why.str();
  // Whatever was initialized from the refused samples is void.
  if (initialized()) restartFilter();
  return false;
}

bool Estimator::addGps(const GpsSample& gps) {
  const bool valid =
      gps.has_fix && gps.antenna_position_ned.allFinite() && usableCovariance(gps.covariance_ned);
  if (!admit(Sensor::kGps, gps.stamp, valid)) return false;
  Pending p;
  p.sensor = Sensor::kGps;
  p.gps = gps;
  enqueue(gps.stamp, std::move(p));
  return true;
}

bool Estimator::addCompass(const CompassSample& compass) {
  const bool valid = std::isfinite(compass.heading) && std::isfinite(compass.variance) &&
                     std::abs(compass.heading) <= 2.0 * M_PI;
  if (!admit(Sensor::kCompass, compass.stamp, valid)) return false;
  Pending p;
  p.sensor = Sensor::kCompass;
  p.compass = compass;
  enqueue(compass.stamp, std::move(p));
  return true;
}

bool Estimator::addThrust(const ThrustSample& thrust) {
  const int expected = expectedThrusterCount();
  if (expected < 0) return true;  // this filter does not use the thrusters
  bool valid = thrust.thrust.size() == static_cast<std::size_t>(expected);
  for (double t : thrust.thrust) valid = valid && std::isfinite(t) && std::abs(t) <= maxThrust();
  if (!admit(Sensor::kThrusters, thrust.stamp, valid)) return false;
  Pending p;
  p.sensor = Sensor::kThrusters;
  p.thrust = thrust;
  enqueue(thrust.stamp, std::move(p));
  return true;
}

}  // namespace asv_estimation
