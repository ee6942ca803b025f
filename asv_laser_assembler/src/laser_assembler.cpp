#include "asv_laser_assembler/laser_assembler.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace asv_laser_assembler {

LaserAssembler::LaserAssembler(const AssemblerConfig& config)
    : config_(config), encoder_(config.stall_tolerance) {
  const std::string error = config_.validate();
  if (!error.empty())
    throw std::invalid_argument("LaserAssembler: invalid configuration: " + error);
  rebuildConstantTerms();
}

SampleStatus LaserAssembler::addEncoderSample(double time_motor_clock, double angle) {
  const SampleStatus status = encoder_.add(time_motor_clock, angle);
  if (status != SampleStatus::kAccepted) ++counters_.encoder_samples_rejected;
  return status;
}

SampleStatus LaserAssembler::addPoseSample(double time, const Eigen::Vector3d& position_in_fixed,
                                           const Eigen::Quaterniond& fixed_from_base) {
  const SampleStatus status = poses_.add(time, position_in_fixed, fixed_from_base);
  if (status != SampleStatus::kAccepted) ++counters_.pose_samples_rejected;
  return status;
}

void LaserAssembler::setBaseToMount(const Eigen::Isometry3d& base_to_mount) {
  config_.base_to_mount = base_to_mount;
  rebuildConstantTerms();
}

void LaserAssembler::setNoReturnRaysWanted(bool wanted) {
  no_return_rays_wanted_ = wanted;
  if (producesNoReturnRays()) return;
  // Nobody will read the rays of the sweep in progress: they go now, not with the sweep.
  std::vector<SweepPoint>().swap(current_.no_return);
  std::vector<SweepPoint>().swap(spare_rays_);
}

void LaserAssembler::recycle(Sweep&& sweep) {
  // The larger vector is kept, unless mostly empty (left from an unusually long sweep): a spare
  // never holds more than four times what its last sweep needed (one doubling past a longer
  // stroke, and some).
  const auto keep = [](std::vector<SweepPoint>* spare, std::vector<SweepPoint>* used) {
    if (used->capacity() > spare->capacity() && used->capacity() <= 4 * used->size())
      spare->swap(*used);
  };
  keep(&spare_points_, &sweep.points);
  if (producesNoReturnRays()) keep(&spare_rays_, &sweep.no_return);
}

void LaserAssembler::takeSpareVectors(Sweep* sweep) {
  if (spare_points_.capacity() > sweep->points.capacity()) sweep->points.swap(spare_points_);
  sweep->points.clear();
  if (spare_rays_.capacity() > sweep->no_return.capacity()) sweep->no_return.swap(spare_rays_);
  sweep->no_return.clear();
}

void LaserAssembler::rebuildConstantTerms() {
  // R_axis(theta) v = v_par + cos(theta) v_perp + sin(theta) (k x v): the parts that do not depend
  // on theta are rotated into base_link once, so a beam costs two 3x3 products and no sin/cos.
  const Eigen::Vector3d& k = config_.nod_axis_in_mount;
  const Eigen::Matrix3d& r_bm = config_.base_to_mount.linear();
  const Eigen::Vector3d t_al = config_.axis_to_laser.translation();
  const Eigen::Vector3d par = k.dot(t_al) * k;
  origin_parallel_ = r_bm * par + config_.base_to_mount.translation();
  origin_perpendicular_ = r_bm * (t_al - par);
  origin_cross_ = r_bm * k.cross(t_al);
  cache_valid_ = false;
}

void LaserAssembler::updateBeamCache(const ScanView& scan) {
  if (cache_valid_ && beam_cache_.size() == scan.num_ranges &&
      cached_angle_min_ == scan.angle_min && cached_angle_increment_ == scan.angle_increment) {
    return;
  }
  const Eigen::Vector3d& k = config_.nod_axis_in_mount;
  const Eigen::Matrix3d& r_bm = config_.base_to_mount.linear();
  const Eigen::Matrix3d& r_al = config_.axis_to_laser.linear();
  beam_cache_.resize(scan.num_ranges);
  for (std::size_t i = 0; i < scan.num_ranges; ++i) {
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    const Eigen::Vector3d u = r_al * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
    const Eigen::Vector3d par = k.dot(u) * k;
    beam_cache_[i].parallel = r_bm * par;
    beam_cache_[i].perpendicular = r_bm * (u - par);
    beam_cache_[i].cross = r_bm * k.cross(u);
  }
  cached_angle_min_ = scan.angle_min;
  cached_angle_increment_ = scan.angle_increment;
  cache_valid_ = true;
}

bool LaserAssembler::addScan(const ScanView& scan) {
  ++counters_.scans_received;
  const std::size_t n = scan.num_ranges;
  if (n == 0 || scan.ranges == nullptr) {
    ++counters_.scans_rejected_empty;
    return false;
  }
  if (!std::isfinite(scan.stamp) || (have_last_scan_ && scan.stamp <= last_scan_stamp_)) {
    ++counters_.scans_rejected_stamp;
    return false;
  }
  const double ti = scan.time_increment;
  const double duration = static_cast<double>(n - 1) * ti;  // [s] first to last beam
  // scan_time 0 means unknown; a scan cannot last longer than the time between two scans.
  const bool bad_scan_time =
      scan.has_extent && (!std::isfinite(scan.scan_time) || scan.scan_time < 0.0 ||
                          (scan.scan_time > 0.0 && duration > scan.scan_time * (1.0 + 1e-6)));
  if (!std::isfinite(ti) || ti < 0.0 || duration > config_.max_scan_duration || bad_scan_time) {
    ++counters_.scans_rejected_time_increment;
    return false;
  }
  const double last_angle = scan.angle_min + static_cast<double>(n - 1) * scan.angle_increment;
  // One increment of slack: drivers disagree whether angle_max is the last beam or one past it.
  const bool bad_angle_max = scan.has_extent && (!std::isfinite(scan.angle_max) ||
                                                 std::abs(scan.angle_max - last_angle) >
                                                     std::abs(scan.angle_increment) + 1e-4);
  if (!std::isfinite(scan.angle_min) || !std::isfinite(scan.angle_increment) ||
      scan.angle_increment == 0.0 ||
      std::abs(scan.angle_increment) * static_cast<double>(n - 1) > 2.0 * M_PI + 1e-6 ||
      bad_angle_max) {
    ++counters_.scans_rejected_angles;
    return false;
  }
  // Hand-made views may leave the driver limits at 0 (= no limit of the driver's own).
  const bool limits_given = scan.has_extent || scan.range_min != 0.0 || scan.range_max != 0.0;
  if (limits_given && (!std::isfinite(scan.range_min) || !std::isfinite(scan.range_max) ||
                       scan.range_min < 0.0 || scan.range_max <= scan.range_min)) {
    ++counters_.scans_rejected_range_limits;
    return false;
  }
  if (scan.num_intensities != 0 && (scan.num_intensities != n || scan.intensities == nullptr)) {
    // No way to tell which intensity belongs to which beam: the scan is not trusted.
    ++counters_.scans_rejected_intensity_size;
    return false;
  }
  ++counters_.scans_processed;
  counters_.beams_total += n;
  updateBeamCache(scan);

  const double range_min =
      limits_given ? std::max(config_.range_min, scan.range_min) : config_.range_min;
  const double range_max =
      limits_given ? std::min(config_.range_max, scan.range_max) : config_.range_max;
  const double scale = config_.encoder_scale;
  const double zero = config_.encoder_zero;
  // Without a consumer a +Inf beam is just out of range: it costs its pose recurrence, no point.
  const bool keep_rays = producesNoReturnRays();
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

  // Encoder interval [enc_t0, enc_t1) and the nod-angle recurrence (c, s) valid for beam enc_beam.
  bool enc_interval = false;
  LookupStatus enc_status = LookupStatus::kOutside;
  double enc_t0 = 0.0, enc_t1 = 0.0, enc_a0 = 0.0, enc_rate = 0.0, enc_motion_time = 0.0;
  bool enc_moving = false, enc_too_fast = false;
  std::size_t enc_beam = kNone;
  double theta = 0.0, c = 1.0, s = 0.0, dtheta = 0.0, cd = 1.0, sd = 0.0;

  // Pose interval [pose_t0, pose_t1) and the slerp recurrence q valid for beam pose_beam.
  bool pose_interval = false;
  LookupStatus pose_status = LookupStatus::kOutside;
  double pose_t0 = 0.0, pose_t1 = 0.0, omega = 0.0;  // omega [rad/s] about rot_axis (body)
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero(), velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d rot_axis = Eigen::Vector3d::UnitX();
  Eigen::Quaterniond qa = Eigen::Quaterniond::Identity(), q = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond dq = Eigen::Quaterniond::Identity();
  std::size_t pose_beam = kNone;
  bool tracked_any = false;

  for (std::size_t i = 0; i < n; ++i) {
    const double t = scan.stamp + static_cast<double>(i) * ti;
    const double te = t + config_.encoder_time_offset;

    // --- encoder at the beam's own time (motor clock)
    if (!(enc_interval && te >= enc_t0 && te < enc_t1)) {
      enc_interval = false;
      enc_too_fast = false;
      enc_beam = kNone;
      const std::size_t j = encoder_.intervalIndex(te);
      if (j + 1 < encoder_.size()) {
        const EncoderBuffer::Sample& a = encoder_[j];
        const EncoderBuffer::Sample& b = encoder_[j + 1];
        enc_interval = true;
        enc_t0 = a.time;
        enc_t1 = b.time;
        enc_a0 = a.angle;
        enc_rate = (b.angle - a.angle) / (b.time - a.time);
        const bool gap = b.time - a.time > config_.max_encoder_gap;
        // A spike, or a frozen encoder catching up, moves faster than the motor can.
        enc_too_fast = !gap && std::abs(scale * enc_rate) > config_.max_encoder_rate;
        enc_status = (gap || enc_too_fast) ? LookupStatus::kGap : LookupStatus::kOk;
        enc_motion_time = a.last_motion_time;
        enc_moving = b.last_motion_time > a.last_motion_time;
      } else {
        enc_status = LookupStatus::kOutside;
      }
      // A beam exactly at a sample needs no neighbour (last sample, or a sample before a gap).
      if (enc_status != LookupStatus::kOk && !enc_too_fast && j < encoder_.size() &&
          encoder_[j].time == te) {
        enc_interval = true;
        enc_status = LookupStatus::kOk;
        enc_t0 = enc_t1 = te;  // empty interval: the next beam looks up again
        enc_a0 = encoder_[j].angle;
        enc_rate = 0.0;
        enc_motion_time = encoder_[j].last_motion_time;
        enc_moving = false;
      }
    }
    if (enc_status != LookupStatus::kOk) {
      ++(enc_too_fast ? counters_.beams_encoder_too_fast : counters_.beams_no_encoder);
      continue;
    }
    if (!enc_moving && te - enc_motion_time > config_.stall_timeout) {
      ++counters_.beams_encoder_stalled;
      continue;
    }
    if (enc_beam != i - 1 || i == 0) {
      theta = scale * (enc_a0 + (te - enc_t0) * enc_rate - zero);
      c = std::cos(theta);
      s = std::sin(theta);
      dtheta = scale * enc_rate * ti;
      cd = std::cos(dtheta);
      sd = std::sin(dtheta);
    } else {
      theta += dtheta;
      const double c_next = c * cd - s * sd;
      s = s * cd + c * sd;
      c = c_next;
    }
    enc_beam = i;
    if (!tracked_any) {
      // Only a scan that reached the sweep orders later ones: a stray scan stamped hours ahead
      // without encoder data must not make every later scan look out of order.
      tracked_any = true;
      have_last_scan_ = true;
      last_scan_stamp_ = scan.stamp;
    }
    if (current_started_ && t - last_tracked_time_ > config_.max_sweep_gap) {
      // Stall, outage or time jump: the sweep in progress ends before it.
      ++counters_.sweeps_closed_by_gap;
      flush();
    } else if (current_started_ && t - current_.start_time > config_.max_sweep_duration) {
      // A nod that never reverses (or a hysteresis too wide for it) must not grow without end.
      ++counters_.sweeps_closed_too_long;
      flush();
    }
    last_tracked_time_ = t;
    trackNod(theta, t);

    // --- vehicle pose at the beam's own time
    if (!(pose_interval && t >= pose_t0 && t < pose_t1)) {
      pose_interval = false;
      pose_beam = kNone;
      const std::size_t j = poses_.intervalIndex(t);
      if (j + 1 < poses_.size()) {
        const PoseBuffer::Sample& a = poses_[j];
        const PoseBuffer::Sample& b = poses_[j + 1];
        pose_interval = true;
        pose_t0 = a.time;
        pose_t1 = b.time;
        const double dt = b.time - a.time;
        pose_status = (dt > config_.max_pose_gap) ? LookupStatus::kGap : LookupStatus::kOk;
        p0 = a.position;
        velocity = (b.position - a.position) / dt;
        qa = a.orientation;
        const Eigen::Quaterniond relative = qa.conjugate() * Eigen::Quaterniond(b.orientation);
        const double vec_norm = relative.vec().norm();
        const double angle = 2.0 * std::atan2(vec_norm, relative.w());
        rot_axis = vec_norm > 1e-300 ? Eigen::Vector3d(relative.vec() / vec_norm)
                                     : Eigen::Vector3d::UnitX();
        omega = angle / dt;
      } else {
        pose_status = LookupStatus::kOutside;
      }
      if (pose_status != LookupStatus::kOk && j < poses_.size() && poses_[j].time == t) {
        pose_interval = true;
        pose_status = LookupStatus::kOk;
        pose_t0 = pose_t1 = t;
        p0 = poses_[j].position;
        velocity.setZero();
        qa = poses_[j].orientation;
        rot_axis = Eigen::Vector3d::UnitX();
        omega = 0.0;
      }
    }
    if (pose_status != LookupStatus::kOk) {
      ++counters_.beams_no_pose;
      continue;
    }
    if (pose_beam != i - 1 || i == 0) {
      q = qa * Eigen::Quaterniond(Eigen::AngleAxisd(omega * (t - pose_t0), rot_axis));
      dq = Eigen::Quaterniond(Eigen::AngleAxisd(omega * ti, rot_axis));
    } else {
      q = q * dq;
    }
    pose_beam = i;

    // --- range
    const float r = scan.ranges[i];
    const bool no_return = keep_rays && r == std::numeric_limits<float>::infinity();
    if (!no_return && (!std::isfinite(r) || r < range_min || r > range_max)) {
      ++counters_.beams_out_of_range;
      continue;
    }

    const Eigen::Matrix3d r_fb = q.toRotationMatrix();
    const Eigen::Vector3d position = p0 + (t - pose_t0) * velocity;
    const Eigen::Vector3d origin_base =
        origin_parallel_ + c * origin_perpendicular_ + s * origin_cross_;
    const BeamGeometry& g = beam_cache_[i];
    const Eigen::Vector3d direction_base = g.parallel + c * g.perpendicular + s * g.cross;
    const Eigen::Vector3d origin = r_fb * origin_base + position;
    const double range = no_return ? range_max : static_cast<double>(r);
    const Eigen::Vector3d point = origin + range * (r_fb * direction_base);

    const float intensity =
        no_return ? 0.0f : (scan.num_intensities != 0 ? scan.intensities[i] : 0.0f);
    if (!std::isfinite(intensity)) {
      ++counters_.beams_bad_intensity;
      continue;
    }

    SweepPoint sp;
    sp.x = static_cast<float>(point.x());
    sp.y = static_cast<float>(point.y());
    sp.z = static_cast<float>(point.z());
    sp.intensity = intensity;
    sp.t_offset = static_cast<float>(t - current_.start_time);
    sp.origin_x = static_cast<float>(origin.x());
    sp.origin_y = static_cast<float>(origin.y());
    sp.origin_z = static_cast<float>(origin.z());
    if (no_return) {
      ++counters_.beams_out_of_range;
      ++counters_.beams_no_return;
      current_.no_return.push_back(sp);
      continue;
    }
    current_.points.push_back(sp);
    ++counters_.points_assembled;
  }
  return true;
}

void LaserAssembler::trackNod(double nod_angle, double time) {
  if (!current_started_) {
    current_started_ = true;
    current_.start_time = time;
    takeSpareVectors(&current_);
    direction_ = NodDirection::kUnknown;
    reference_angle_ = nod_angle;
    return;
  }
  const double h = config_.reversal_hysteresis;
  switch (direction_) {
    case NodDirection::kUnknown:
      if (std::abs(nod_angle - reference_angle_) > h) {
        direction_ =
            nod_angle > reference_angle_ ? NodDirection::kIncreasing : NodDirection::kDecreasing;
        current_.direction = direction_;
        extremum_angle_ = nod_angle;
        extremum_time_ = time;
        extremum_index_ = current_.points.size();
      }
      return;
    case NodDirection::kIncreasing:
    case NodDirection::kDecreasing: {
      const double sign = direction_ == NodDirection::kIncreasing ? 1.0 : -1.0;
      if (sign * (nod_angle - extremum_angle_) >= 0.0) {
        extremum_angle_ = nod_angle;
        extremum_time_ = time;
        extremum_index_ = current_.points.size();
        return;
      }
      if (sign * (extremum_angle_ - nod_angle) <= h) return;
      const NodDirection next = direction_ == NodDirection::kIncreasing ? NodDirection::kDecreasing
                                                                        : NodDirection::kIncreasing;
      // Full sweeps run from one lowest point to the next.
      const bool cut = config_.sweep_mode == SweepMode::kHalf || next == NodDirection::kIncreasing;
      if (cut) closeSweep(extremum_index_, extremum_time_, next);
      direction_ = next;
      extremum_angle_ = nod_angle;
      extremum_time_ = time;
      extremum_index_ = current_.points.size();
      return;
    }
  }
}

void LaserAssembler::closeSweep(std::size_t split_index, double split_time,
                                NodDirection next_direction) {
  Sweep next;
  takeSpareVectors(&next);
  next.start_time = split_time;
  next.direction = next_direction;
  const double shift = split_time - current_.start_time;
  next.points.assign(current_.points.begin() + static_cast<std::ptrdiff_t>(split_index),
                     current_.points.end());
  // The rays without return split at the same time. Their times never decrease (beam-time order,
  // t_offset rounded monotonically), so a binary search finds the first one at or after it.
  const auto ray_split = std::partition_point(
      current_.no_return.begin(), current_.no_return.end(),
      [&](const SweepPoint& p) { return current_.start_time + p.t_offset < split_time; });
  next.no_return.assign(ray_split, current_.no_return.end());
  current_.no_return.erase(ray_split, current_.no_return.end());
  for (std::vector<SweepPoint>* v : {&next.points, &next.no_return}) {
    for (SweepPoint& p : *v) {
      // The extremum point itself can come out a few 1e-8 s negative from float rounding.
      p.t_offset = static_cast<float>(std::max(0.0, static_cast<double>(p.t_offset) - shift));
    }
  }
  current_.points.resize(split_index);
  emit(std::move(current_));
  current_ = std::move(next);
}

void LaserAssembler::emit(Sweep&& sweep) {
  if (sweep.points.empty()) return;
  if (sweep.points.size() < static_cast<std::size_t>(config_.min_sweep_points)) {
    ++counters_.sweeps_rejected_too_few_points;
    recycle(std::move(sweep));
    return;
  }
  sweep.end_time = sweep.start_time + static_cast<double>(sweep.points.back().t_offset);
  ++counters_.sweeps_emitted;
  completed_.push_back(std::move(sweep));
}

void LaserAssembler::flush() {
  if (current_started_) emit(std::move(current_));
  current_ = Sweep();
  current_started_ = false;
  direction_ = NodDirection::kUnknown;
}

std::vector<Sweep> LaserAssembler::takeSweeps() {
  std::vector<Sweep> out;
  out.swap(completed_);
  return out;
}

void LaserAssembler::resetEncoder() {
  encoder_ = EncoderBuffer(config_.stall_tolerance);
  ++counters_.encoder_restarts;
}

void LaserAssembler::discardBefore(double time) {
  encoder_.discardBefore(time + config_.encoder_time_offset);
  poses_.discardBefore(time);
}

}  // namespace asv_laser_assembler
