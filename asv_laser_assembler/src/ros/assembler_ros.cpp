#include "assembler_ros.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <nodelet/nodelet.h>  // NODELET_* logging macros (resolved through getName())

#include "asv_common/strict_config.h"
#include "asv_laser_assembler/ros/conversions.h"

namespace asv_laser_assembler {

namespace {
// At 40 Hz this is 10 s of scans: only reached when the clock stalls (e.g. a paused bag).
constexpr std::size_t kMaxPendingScans = 400;
}  // namespace

AssemblerRos::AssemblerRos(ros::NodeHandle nh, ros::NodeHandle private_nh, std::string name)
    : name_(std::move(name)), nh_(nh), tf_listener_(tf_buffer_, nh) {
  std::string config_file;
  if (!private_nh.getParam("config_file", config_file)) {
    throw std::runtime_error(
        name_ + ": private parameter ~config_file (path of assembler.yaml) is required");
  }
  asv_common::StrictConfig config = asv_common::StrictConfig::fromFile(config_file);
  core_config_ = readAssemblerConfig(&config);
  options_ = readNodeOptions(&config);
  config.finish();
  core_ = std::make_unique<LaserAssembler>(core_config_);
  mount_known_ = !options_.mount_from_tf;

  ros::SubscriberStatusCallback changed = [this](const ros::SingleSubscriberPublisher&) {
    connectionChanged();
  };
  sweep_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("/laser/sweep", 2, changed, changed);
  NODELET_INFO("assembling /laser/scan + /laser/encoder into /laser/sweep in %s (config %s)",
               options_.fixed_frame.c_str(), config_file.c_str());
}

void AssemblerRos::connectionChanged() {
  std::lock_guard<std::mutex> lock(mutex_);
  const bool wanted = sweep_pub_.getNumSubscribers() > 0;
  if (wanted && !scan_sub_) {
    encoder_sub_ = nh_.subscribe("/laser/encoder", 200, &AssemblerRos::encoderCallback, this);
    scan_sub_ = nh_.subscribe("/laser/scan", 100, &AssemblerRos::scanCallback, this);
    NODELET_DEBUG("first /laser/sweep subscriber: subscribing to scan and encoder");
  } else if (!wanted && scan_sub_) {
    scan_sub_.shutdown();
    encoder_sub_.shutdown();
    // A later subscriber must not get a sweep stitched across the pause.
    resetState();
  }
}

void AssemblerRos::resetState() {
  pending_.clear();
  core_ = std::make_unique<LaserAssembler>(core_config_);
  mount_known_ = !options_.mount_from_tf;
  last_tf_sample_ = -1.0;
  newest_scan_stamp_ = -1.0;
  reported_ = AssemblerCounters();
}

void AssemblerRos::encoderCallback(const asv_msgs::EncoderAngleConstPtr& encoder) {
  std::lock_guard<std::mutex> lock(mutex_);
  const SampleStatus status =
      core_->addEncoderSample(encoder->header.stamp.toSec(), encoder->angle);
  if (status != SampleStatus::kAccepted) {
    NODELET_WARN_THROTTLE(5.0, "encoder sample at %.6f s rejected: %s",
                          encoder->header.stamp.toSec(), toString(status));
  }
  processReadyScans(ros::Time::now());
}

void AssemblerRos::scanCallback(const sensor_msgs::LaserScanConstPtr& scan) {
  std::lock_guard<std::mutex> lock(mutex_);
  const double stamp = scan->header.stamp.toSec();
  if (newest_scan_stamp_ > 0.0 && stamp < newest_scan_stamp_ - 1.0) {
    // Every later scan would be rejected as out of order: start over instead.
    NODELET_WARN("scan stamps jumped back by %.3f s (bag loop or restart): assembler reset",
                 newest_scan_stamp_ - stamp);
    resetState();
  }
  newest_scan_stamp_ = std::max(newest_scan_stamp_, stamp);
  if (pending_.size() >= kMaxPendingScans) {
    pending_.pop_front();
    ++scans_dropped_queue_full_;
    NODELET_WARN_THROTTLE(5.0, "scan queue full (clock stalled?): %lu scans dropped",
                          static_cast<unsigned long>(scans_dropped_queue_full_));
  }
  pending_.push_back(scan);
  processReadyScans(ros::Time::now());
}

bool AssemblerRos::ensureMount() {
  if (mount_known_) return true;
  try {
    const geometry_msgs::TransformStamped t =
        tf_buffer_.lookupTransform(options_.base_frame, options_.mount_frame, ros::Time(0));
    core_->setBaseToMount(toIsometry(t.transform));
    mount_known_ = true;
    NODELET_INFO("mount %s -> %s from TF", options_.base_frame.c_str(),
                 options_.mount_frame.c_str());
  } catch (const tf2::TransformException& e) {
    NODELET_WARN_THROTTLE(5.0, "no TF %s -> %s yet (%s): scans dropped",
                          options_.base_frame.c_str(), options_.mount_frame.c_str(), e.what());
  }
  return mount_known_;
}

void AssemblerRos::sampleTf(double t_begin, double t_end) {
  const double period = options_.tf_sample_period;
  // A global grid: consecutive scans share samples and never add one out of order.
  for (double k = std::floor(t_begin / period) - 1.0; k * period <= t_end + period; k += 1.0) {
    const double t = k * period;
    if (t <= last_tf_sample_) continue;
    try {
      const geometry_msgs::TransformStamped tf =
          tf_buffer_.lookupTransform(options_.fixed_frame, options_.base_frame, ros::Time(t));
      const Eigen::Isometry3d pose = toIsometry(tf.transform);
      if (core_->addPoseSample(t, pose.translation(), Eigen::Quaterniond(pose.linear())) ==
          SampleStatus::kAccepted) {
        last_tf_sample_ = t;
      }
    } catch (const tf2::TransformException&) {
      // Counted by the core as beams without pose, reported in reportDrops().
    }
  }
}

void AssemblerRos::processReadyScans(const ros::Time& now) {
  while (!pending_.empty()) {
    const sensor_msgs::LaserScan& scan = *pending_.front();
    const double t_begin = scan.header.stamp.toSec();
    const double duration =
        scan.ranges.empty() ? 0.0
                            : (scan.ranges.size() - 1) * static_cast<double>(scan.time_increment);
    const double t_end =
        t_begin + (std::isfinite(duration) && duration >= 0.0 && duration < 1.0 ? duration : 0.0);
    if (t_end + options_.tf_wait > now.toSec()) break;
    if (!ensureMount()) {
      ++scans_dropped_no_mount_;
      pending_.pop_front();
      continue;
    }
    sampleTf(t_begin, t_end);
    core_->addScan(toScanView(scan));
    pending_.pop_front();
    core_->discardBefore(t_begin - options_.buffer_duration);
    for (const Sweep& sweep : core_->takeSweeps()) {
      sweep_pub_.publish(toPointCloud2(sweep, options_.fixed_frame));
    }
  }
  reportDrops();
}

void AssemblerRos::reportDrops() {
  const AssemblerCounters& c = core_->counters();
  if (c.beams_no_pose > reported_.beams_no_pose) {
    NODELET_WARN_THROTTLE(5.0, "%lu beams dropped so far: no TF %s -> %s at the beam's time",
                          static_cast<unsigned long>(c.beams_no_pose), options_.fixed_frame.c_str(),
                          options_.base_frame.c_str());
  }
  if (c.beams_no_encoder > reported_.beams_no_encoder ||
      c.beams_encoder_stalled > reported_.beams_encoder_stalled) {
    NODELET_WARN_THROTTLE(
        5.0, "%lu beams dropped without encoder (gap or outside), %lu with a stalled encoder",
        static_cast<unsigned long>(c.beams_no_encoder),
        static_cast<unsigned long>(c.beams_encoder_stalled));
  }
  const std::uint64_t rejected = c.scans_rejected_empty + c.scans_rejected_stamp +
                                 c.scans_rejected_time_increment + c.scans_rejected_angles +
                                 c.scans_rejected_intensity_size;
  const std::uint64_t rejected_before =
      reported_.scans_rejected_empty + reported_.scans_rejected_stamp +
      reported_.scans_rejected_time_increment + reported_.scans_rejected_angles +
      reported_.scans_rejected_intensity_size;
  if (rejected > rejected_before) {
    NODELET_WARN_THROTTLE(
        5.0,
        "scans rejected so far: %lu empty, %lu bad stamp, %lu bad time_increment, %lu bad "
        "angles, %lu wrong-sized intensities",
        static_cast<unsigned long>(c.scans_rejected_empty),
        static_cast<unsigned long>(c.scans_rejected_stamp),
        static_cast<unsigned long>(c.scans_rejected_time_increment),
        static_cast<unsigned long>(c.scans_rejected_angles),
        static_cast<unsigned long>(c.scans_rejected_intensity_size));
  }
  reported_ = c;
}

}  // namespace asv_laser_assembler
