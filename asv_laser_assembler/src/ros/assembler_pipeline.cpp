#include "assembler_pipeline.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <tf2/exceptions.h>

#include "asv_laser_assembler/ros/conversions.h"

namespace asv_laser_assembler {

// Every AssemblerCounters field once: the sum and the diagnostics cannot forget one (the
// static_assert fails when a field is added to the struct but not here).
// clang-format reflows X-macro lists differently on every run: one entry per line instead.
// clang-format off
#define ASV_CORE_COUNTERS(X) \
  X(scans_received) \
  X(scans_processed) \
  X(scans_rejected_empty) \
  X(scans_rejected_stamp) \
  X(scans_rejected_time_increment) \
  X(scans_rejected_angles) \
  X(scans_rejected_range_limits) \
  X(scans_rejected_intensity_size) \
  X(beams_total) \
  X(beams_out_of_range) \
  X(beams_no_return) \
  X(beams_no_encoder) \
  X(beams_encoder_stalled) \
  X(beams_encoder_too_fast) \
  X(beams_no_pose) \
  X(beams_bad_intensity) \
  X(points_assembled) \
  X(encoder_samples_rejected) \
  X(pose_samples_rejected) \
  X(sweeps_emitted) \
  X(sweeps_rejected_too_few_points) \
  X(sweeps_closed_by_gap) \
  X(sweeps_closed_too_long) \
  X(encoder_restarts)
// clang-format on
#define ASV_COUNT_ONE(name) +1
static_assert(sizeof(AssemblerCounters) ==
                  (0 ASV_CORE_COUNTERS(ASV_COUNT_ONE)) * sizeof(std::uint64_t),
              "ASV_CORE_COUNTERS must list every AssemblerCounters field");

// clang-format reflows X-macro lists differently on every run: one entry per line instead.
// clang-format off
#define ASV_PIPELINE_COUNTERS(X) \
  X(scans_rejected_future) \
  X(scans_dropped_queue_full) \
  X(scans_dropped_no_mount) \
  X(encoder_rejected_future) \
  X(tf_rejected) \
  X(tf_restarts) \
  X(pose_samples_without_tf) \
  X(restarts_scan_jump) \
  X(restarts_clock_jump)
// clang-format on

AssemblerCounters operator+(const AssemblerCounters& a, const AssemblerCounters& b) {
  AssemblerCounters sum;
#define ASV_ADD(name) sum.name = a.name + b.name;
  ASV_CORE_COUNTERS(ASV_ADD)
#undef ASV_ADD
  return sum;
}

AssemblerPipeline::AssemblerPipeline(const AssemblerConfig& config, const NodeOptions& options,
                                     tf2::BufferCore* tf)
    : config_(config),
      options_(options),
      tf_(tf),
      core_(std::make_unique<LaserAssembler>(config)),
      mount_known_(!options.mount_from_tf) {}

void AssemblerPipeline::restart() {
  earlier_core_counters_ = earlier_core_counters_ + core_->counters();
  core_ = std::make_unique<LaserAssembler>(config_);
  core_->setNoReturnRaysWanted(no_return_rays_wanted_);
  // The mount is static calibration: keep it (its /tf_static may never come again).
  if (mount_known_ && options_.mount_from_tf) core_->setBaseToMount(base_to_mount_);
  pending_.clear();
  base_tf_stamps_.clear();
  tf_->clear();
  have_scan_ = have_encoder_ = have_tf_ = have_tf_sample_ = false;
  scan_jump_seen_ = encoder_jump_seen_ = tf_jump_seen_ = false;
}

void AssemblerPipeline::setNoReturnRaysWanted(bool wanted) {
  no_return_rays_wanted_ = wanted;
  core_->setNoReturnRaysWanted(wanted);
}

void AssemblerPipeline::checkClock(double now) {
  if (have_now_ && now < newest_now_ - options_.max_backward_jump) {
    ++counters_.restarts_clock_jump;
    restart();
    newest_now_ = now;
  }
  newest_now_ = have_now_ ? std::max(newest_now_, now) : now;
  have_now_ = true;
}

void AssemblerPipeline::addScan(const sensor_msgs::LaserScanConstPtr& scan, double now) {
  checkClock(now);
  const double stamp = scan->header.stamp.toSec();
  if (stamp > now + options_.max_stamp_lead) {
    ++counters_.scans_rejected_future;
    return;
  }
  // A single stale scan is the core's to reject as out of order; a second one in a row means
  // the stamps did jump back, and every later scan would be rejected: start over instead.
  if (have_scan_ && stamp < newest_scan_ - options_.max_backward_jump) {
    if (scan_jump_seen_) {
      ++counters_.restarts_scan_jump;
      restart();
    } else {
      scan_jump_seen_ = true;
    }
  } else {
    scan_jump_seen_ = false;
  }
  newest_scan_ = have_scan_ ? std::max(newest_scan_, stamp) : stamp;
  have_scan_ = true;
  if (pending_.size() >= kMaxPendingScans) {
    pending_.pop_front();
    ++counters_.scans_dropped_queue_full;
  }
  pending_.push_back(scan);
}

void AssemblerPipeline::addEncoder(const asv_msgs::EncoderAngle& encoder, double now) {
  checkClock(now);
  const double stamp = encoder.header.stamp.toSec();
  if (stamp > now + options_.max_stamp_lead) {
    ++counters_.encoder_rejected_future;
    return;
  }
  // Same rule as for scans: one stale sample is rejected by the core, two in a row restart.
  if (have_encoder_ && stamp < newest_encoder_ - options_.max_backward_jump) {
    if (encoder_jump_seen_) {
      core_->resetEncoder();  // counted by the core
      have_encoder_ = false;
      encoder_jump_seen_ = false;
    } else {
      encoder_jump_seen_ = true;
    }
  } else {
    encoder_jump_seen_ = false;
  }
  if (core_->addEncoderSample(stamp, encoder.angle) == SampleStatus::kAccepted) {
    newest_encoder_ = have_encoder_ ? std::max(newest_encoder_, stamp) : stamp;
    have_encoder_ = true;
  }
}

namespace {
std::string stripSlash(const std::string& frame) {
  return !frame.empty() && frame[0] == '/' ? frame.substr(1) : frame;
}
}  // namespace

void AssemblerPipeline::addTf(const tf2_msgs::TFMessage& message, bool is_static, double now) {
  checkClock(now);
  const std::string base = stripSlash(options_.base_frame);
  for (const geometry_msgs::TransformStamped& t : message.transforms) {
    const double stamp = t.header.stamp.toSec();
    const bool into_base = !is_static && stripSlash(t.child_frame_id) == base;
    const geometry_msgs::Vector3& p = t.transform.translation;
    const geometry_msgs::Quaternion& q = t.transform.rotation;
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(q.x) ||
        !std::isfinite(q.y) || !std::isfinite(q.z) || !std::isfinite(q.w)) {
      // tf2 refuses NaN but stores an infinite translation.
      ++counters_.tf_rejected;
      continue;
    }
    if (!is_static && stamp > now + options_.max_stamp_lead) {
      // tf2 would evict every normal transform as older than its cache behind this one.
      ++counters_.tf_rejected;
      continue;
    }
    if (into_base && have_tf_ && stamp < newest_tf_ - options_.max_backward_jump) {
      // One stale transform is dropped; two in a row: the TF clock went back and tf2 would
      // refuse all of it as older than its cache, so its buffer starts over.
      if (!tf_jump_seen_) {
        tf_jump_seen_ = true;
        ++counters_.tf_rejected;
        continue;
      }
      ++counters_.tf_restarts;
      tf_->clear();
      base_tf_stamps_.clear();
      have_tf_ = false;
      tf_jump_seen_ = false;
    } else if (into_base) {
      tf_jump_seen_ = false;
    }
    bool accepted = false;
    try {
      accepted = tf_->setTransform(t, "assembler", is_static);
    } catch (const tf2::TransformException&) {
      accepted = false;
    }
    if (!accepted) {
      ++counters_.tf_rejected;
      continue;
    }
    if (!into_base) continue;
    newest_tf_ = have_tf_ ? std::max(newest_tf_, stamp) : stamp;
    have_tf_ = true;
    if (base_tf_stamps_.empty() || stamp > base_tf_stamps_.back()) {
      base_tf_stamps_.push_back(stamp);
    } else {
      const auto it = std::lower_bound(base_tf_stamps_.begin(), base_tf_stamps_.end(), stamp);
      if (it == base_tf_stamps_.end() || *it != stamp) base_tf_stamps_.insert(it, stamp);
    }
    if (base_tf_stamps_.size() > kMaxBaseTfStamps) base_tf_stamps_.pop_front();
  }
}

bool AssemblerPipeline::ensureMount() {
  if (mount_known_) return true;
  const ros::Time latest(0);
  if (!tf_->canTransform(options_.base_frame, options_.mount_frame, latest, nullptr)) {
    return false;
  }
  try {
    const geometry_msgs::TransformStamped t =
        tf_->lookupTransform(options_.base_frame, options_.mount_frame, latest);
    base_to_mount_ = toIsometry(t.transform);
    core_->setBaseToMount(base_to_mount_);
    mount_known_ = true;
  } catch (const tf2::TransformException&) {
    return false;
  }
  return true;
}

bool AssemblerPipeline::tfStampsBracket(double t) const {
  const auto after = std::lower_bound(base_tf_stamps_.begin(), base_tf_stamps_.end(), t);
  if (after == base_tf_stamps_.end()) return false;
  if (*after == t) return true;
  if (after == base_tf_stamps_.begin()) return false;
  return *after - *(after - 1) <= config_.max_pose_gap;
}

void AssemblerPipeline::sampleTf(double t_begin, double t_end) {
  const double period = options_.tf_sample_period;
  // Without any dynamic TF into base_frame (e.g. base_frame behind a static link) nothing tells
  // where the TF holes are; tf2 alone decides then.
  const bool check_holes = !base_tf_stamps_.empty();
  // A global grid: consecutive scans share samples and never add one out of order.
  for (double k = std::floor(t_begin / period) - 1.0; k * period <= t_end + period; k += 1.0) {
    const double t = k * period;
    if ((have_tf_sample_ && t <= last_tf_sample_) || t < 0.0) continue;  // ros::Time >= 0
    if (check_holes && !tfStampsBracket(t)) {
      ++counters_.pose_samples_without_tf;
      continue;
    }
    const ros::Time stamp(t);
    if (!tf_->canTransform(options_.fixed_frame, options_.base_frame, stamp, nullptr)) {
      ++counters_.pose_samples_without_tf;
      continue;
    }
    try {
      const geometry_msgs::TransformStamped tf =
          tf_->lookupTransform(options_.fixed_frame, options_.base_frame, stamp);
      const Eigen::Isometry3d pose = toIsometry(tf.transform);
      if (core_->addPoseSample(t, pose.translation(), Eigen::Quaterniond(pose.linear())) ==
          SampleStatus::kAccepted) {
        last_tf_sample_ = t;
        have_tf_sample_ = true;
      }
    } catch (const tf2::TransformException&) {
      ++counters_.pose_samples_without_tf;
    }
  }
}

void AssemblerPipeline::discardBefore(double time) {
  core_->discardBefore(time);
  // Keep the last stamp before `time`: it brackets the first sample after it.
  while (base_tf_stamps_.size() > 1 && base_tf_stamps_[1] <= time) base_tf_stamps_.pop_front();
}

std::vector<Sweep> AssemblerPipeline::process(double now) {
  checkClock(now);
  std::vector<Sweep> sweeps;
  while (!pending_.empty()) {
    const sensor_msgs::LaserScan& scan = *pending_.front();
    const double t_begin = scan.header.stamp.toSec();
    const double duration =
        scan.ranges.empty() ? 0.0
                            : (scan.ranges.size() - 1) * static_cast<double>(scan.time_increment);
    // An absurd time_increment is the core's to reject; it must not keep the scan waiting.
    const double t_end =
        t_begin + (std::isfinite(duration) && duration >= 0.0 && duration < 1.0 ? duration : 0.0);
    if (t_end + options_.tf_wait > now) break;
    const sensor_msgs::LaserScanConstPtr keep = pending_.front();
    pending_.pop_front();
    if (!ensureMount()) {
      ++counters_.scans_dropped_no_mount;
    } else {
      sampleTf(t_begin, t_end);
      core_->addScan(toScanView(scan));
      for (Sweep& sweep : core_->takeSweeps()) sweeps.push_back(std::move(sweep));
    }
  }
  // Bounded whichever stream is silent: behind the newest stamp of any stream (not the clock: a
  // bag played without sim time has stamps far behind it), or the oldest scan still waiting.
  bool any = false;
  double newest = 0.0;
  for (const auto& stream :
       {std::make_pair(have_scan_, newest_scan_), std::make_pair(have_encoder_, newest_encoder_),
        std::make_pair(have_tf_, newest_tf_)}) {
    if (!stream.first) continue;
    newest = any ? std::max(newest, stream.second) : stream.second;
    any = true;
  }
  if (any) {
    const double keep_from =
        pending_.empty() ? newest : std::min(newest, pending_.front()->header.stamp.toSec());
    discardBefore(keep_from - options_.buffer_duration);
  }
  return sweeps;
}

AssemblerPipeline::Counters AssemblerPipeline::counters() const {
  Counters c = counters_;
  c.core = earlier_core_counters_ + core_->counters();
  return c;
}

AssemblerPipeline::BufferSizes AssemblerPipeline::sizes() const {
  BufferSizes s;
  s.pending_scans = pending_.size();
  s.encoder_samples = core_->encoderBuffer().size();
  s.pose_samples = core_->poseBuffer().size();
  s.base_tf_stamps = base_tf_stamps_.size();
  s.sweep_points = core_->pendingPoints();
  return s;
}

diagnostic_msgs::DiagnosticStatus diagnosticStatus(const std::string& name,
                                                   const AssemblerPipeline::Counters& current,
                                                   const AssemblerPipeline::Counters& previous,
                                                   const AssemblerPipeline::BufferSizes& sizes,
                                                   bool active) {
  diagnostic_msgs::DiagnosticStatus status;
  status.name = name + ": laser assembler";
  status.hardware_id = "nodding_laser";
  const auto add = [&status](const std::string& key, std::uint64_t value) {
    diagnostic_msgs::KeyValue kv;
    kv.key = key;
    kv.value = std::to_string(value);
    status.values.push_back(kv);
  };
#define ASV_ADD_CORE(field) add(#field, current.core.field);
  ASV_CORE_COUNTERS(ASV_ADD_CORE)
#undef ASV_ADD_CORE
#define ASV_ADD_PIPELINE(field) add(#field, current.field);
  ASV_PIPELINE_COUNTERS(ASV_ADD_PIPELINE)
#undef ASV_ADD_PIPELINE
  add("pending_scans", sizes.pending_scans);
  add("encoder_samples_buffered", sizes.encoder_samples);
  add("pose_samples_buffered", sizes.pose_samples);
  add("base_tf_stamps_buffered", sizes.base_tf_stamps);
  add("sweep_points_in_progress", sizes.sweep_points);

  // Sky beams (out of range) are normal; everything else below is a loss worth a warning.
  const auto grew = [](std::uint64_t now, std::uint64_t before) { return now - before; };
  const AssemblerCounters& c = current.core;
  const AssemblerCounters& p = previous.core;
  const std::uint64_t scans_lost =
      grew(c.scans_rejected_empty, p.scans_rejected_empty) +
      grew(c.scans_rejected_stamp, p.scans_rejected_stamp) +
      grew(c.scans_rejected_time_increment, p.scans_rejected_time_increment) +
      grew(c.scans_rejected_angles, p.scans_rejected_angles) +
      grew(c.scans_rejected_range_limits, p.scans_rejected_range_limits) +
      grew(c.scans_rejected_intensity_size, p.scans_rejected_intensity_size) +
      grew(current.scans_rejected_future, previous.scans_rejected_future) +
      grew(current.scans_dropped_queue_full, previous.scans_dropped_queue_full) +
      grew(current.scans_dropped_no_mount, previous.scans_dropped_no_mount);
  const std::uint64_t beams_lost = grew(c.beams_no_encoder, p.beams_no_encoder) +
                                   grew(c.beams_encoder_stalled, p.beams_encoder_stalled) +
                                   grew(c.beams_encoder_too_fast, p.beams_encoder_too_fast) +
                                   grew(c.beams_no_pose, p.beams_no_pose) +
                                   grew(c.beams_bad_intensity, p.beams_bad_intensity);
  const std::uint64_t samples_lost =
      grew(c.encoder_samples_rejected, p.encoder_samples_rejected) +
      grew(current.encoder_rejected_future, previous.encoder_rejected_future) +
      grew(current.tf_rejected, previous.tf_rejected);
  const std::uint64_t restarts = grew(c.encoder_restarts, p.encoder_restarts) +
                                 grew(current.tf_restarts, previous.tf_restarts) +
                                 grew(current.restarts_scan_jump, previous.restarts_scan_jump) +
                                 grew(current.restarts_clock_jump, previous.restarts_clock_jump);
  std::ostringstream message;
  if (!active) {
    status.level = diagnostic_msgs::DiagnosticStatus::OK;
    message << "idle (no /laser/sweep subscriber)";
  } else if (scans_lost + beams_lost + samples_lost + restarts == 0) {
    status.level = diagnostic_msgs::DiagnosticStatus::OK;
    message << grew(c.sweeps_emitted, p.sweeps_emitted) << " sweeps, "
            << grew(c.scans_processed, p.scans_processed) << " scans assembled";
  } else {
    status.level = diagnostic_msgs::DiagnosticStatus::WARN;
    message << "since the last report: " << scans_lost << " scans rejected or dropped, "
            << beams_lost << " beams without encoder/pose/intensity, " << samples_lost
            << " encoder/TF samples rejected, " << restarts << " restarts";
  }
  status.message = message.str();
  return status;
}

}  // namespace asv_laser_assembler
