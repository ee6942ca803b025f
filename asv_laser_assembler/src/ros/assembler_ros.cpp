#include "assembler_ros.h"

#include <stdexcept>
#include <utility>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <nodelet/nodelet.h>  // NODELET_* logging macros (resolved through getName())

#include "asv_common/strict_config.h"
#include "asv_laser_assembler/ros/conversions.h"

namespace asv_laser_assembler {

AssemblerRos::AssemblerRos(ros::NodeHandle nh, ros::NodeHandle private_nh, std::string name)
    : name_(std::move(name)), nh_(nh) {
  std::string config_file;
  if (!private_nh.getParam("config_file", config_file)) {
    throw std::runtime_error(
        name_ + ": private parameter ~config_file (path of assembler.yaml) is required");
  }
  asv_common::StrictConfig config = asv_common::StrictConfig::fromFile(config_file);
  const AssemblerConfig core_config = readAssemblerConfig(&config);
  options_ = readNodeOptions(&config);
  config.finish();
  pipeline_ = std::make_unique<AssemblerPipeline>(core_config, options_, &tf_buffer_);

  ros::SubscriberStatusCallback changed = [this](const ros::SingleSubscriberPublisher&) {
    connectionChanged();
  };
  sweep_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("/laser/sweep", 2, changed, changed);
  // Free-space rays of each sweep, same stamp; assembled only while this topic has subscribers
  // too (decided per scan, see processAndPublish).
  no_return_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("/laser/sweep_no_return", 2);
  diagnostics_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  diagnostics_timer_ =
      nh_.createWallTimer(ros::WallDuration(options_.diagnostics_period),
                          [this](const ros::WallTimerEvent&) { publishDiagnostics(); });
  NODELET_INFO("assembling /laser/scan + /laser/encoder into /laser/sweep in %s (config %s)",
               options_.fixed_frame.c_str(), config_file.c_str());
}

void AssemblerRos::connectionChanged() {
  std::lock_guard<std::mutex> lock(mutex_);
  const bool wanted = sweep_pub_.getNumSubscribers() > 0;
  if (wanted && !active_) {
    active_ = true;
    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    tf_sub_ = nh_.subscribe<tf2_msgs::TFMessage>(
        "/tf", 200, [this](const tf2_msgs::TFMessageConstPtr& m) { tfCallback(m, false); },
        ros::VoidConstPtr(), hints);
    tf_static_sub_ = nh_.subscribe<tf2_msgs::TFMessage>(
        "/tf_static", 10, [this](const tf2_msgs::TFMessageConstPtr& m) { tfCallback(m, true); },
        ros::VoidConstPtr(), hints);
    encoder_sub_ =
        nh_.subscribe("/laser/encoder", 200, &AssemblerRos::encoderCallback, this, hints);
    scan_sub_ = nh_.subscribe("/laser/scan", 100, &AssemblerRos::scanCallback, this, hints);
    NODELET_DEBUG("first /laser/sweep subscriber: subscribing to scan, encoder and TF");
  } else if (!wanted && active_) {
    active_ = false;
    scan_sub_.shutdown();
    encoder_sub_.shutdown();
    tf_sub_.shutdown();
    tf_static_sub_.shutdown();
    // A later subscriber must not get a sweep stitched across the pause.
    pipeline_->restart();
  }
}

void AssemblerRos::encoderCallback(const asv_msgs::EncoderAngleConstPtr& encoder) {
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = ros::Time::now().toSec();
  pipeline_->addEncoder(*encoder, now);
  processAndPublish(now);
}

void AssemblerRos::scanCallback(const sensor_msgs::LaserScanConstPtr& scan) {
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = ros::Time::now().toSec();
  pipeline_->addScan(scan, now);
  processAndPublish(now);
}

void AssemblerRos::tfCallback(const tf2_msgs::TFMessageConstPtr& message, bool is_static) {
  std::lock_guard<std::mutex> lock(mutex_);
  pipeline_->addTf(*message, is_static, ros::Time::now().toSec());
}

void AssemblerRos::processAndPublish(double now) {
  // Lazy as image_pipeline's nodelets, decided before every assembly (each scan or encoder
  // message): the rays without return add half again to the time of a sparse scan, and only map
  // maintenance with dynamic.use_no_return_rays reads them.
  // A subscriber arriving mid-sweep gets that sweep's rays from then on (less free-space
  // evidence, never wrong evidence).
  const bool rays_wanted = no_return_pub_.getNumSubscribers() > 0;
  pipeline_->setNoReturnRaysWanted(rays_wanted);
  for (Sweep& sweep : pipeline_->process(now)) {
    // The rays first: a map maintenance nodelet in the same manager then has them when the sweep
    // (which it pairs them with by stamp) arrives.
    if (rays_wanted) no_return_pub_.publish(noReturnToPointCloud2(sweep, options_.fixed_frame));
    sweep_pub_.publish(toPointCloud2(sweep, options_.fixed_frame));
    pipeline_->recycle(std::move(sweep));  // copied into the messages: the next sweep refills it
  }
  reportDrops();
}

void AssemblerRos::reportDrops() {
  const AssemblerPipeline::Counters p = pipeline_->counters();
  const AssemblerCounters& c = p.core;
  const AssemblerCounters& r = logged_.core;
  if (c.beams_no_pose > r.beams_no_pose) {
    NODELET_WARN_THROTTLE(5.0, "%lu beams dropped so far: no TF %s -> %s at the beam's time",
                          static_cast<unsigned long>(c.beams_no_pose), options_.fixed_frame.c_str(),
                          options_.base_frame.c_str());
  }
  if (c.beams_no_encoder > r.beams_no_encoder ||
      c.beams_encoder_stalled > r.beams_encoder_stalled) {
    NODELET_WARN_THROTTLE(
        5.0, "%lu beams dropped without encoder (gap or outside), %lu with a stalled encoder",
        static_cast<unsigned long>(c.beams_no_encoder),
        static_cast<unsigned long>(c.beams_encoder_stalled));
  }
  const auto scans_rejected = [](const AssemblerCounters& k) {
    return k.scans_rejected_empty + k.scans_rejected_stamp + k.scans_rejected_time_increment +
           k.scans_rejected_angles + k.scans_rejected_range_limits +
           k.scans_rejected_intensity_size;
  };
  if (scans_rejected(c) > scans_rejected(r) ||
      p.scans_rejected_future > logged_.scans_rejected_future) {
    NODELET_WARN_THROTTLE(
        5.0,
        "scans rejected so far: %lu empty, %lu bad stamp, %lu stamped ahead of the clock, %lu bad "
        "timing, %lu bad angles, %lu bad range limits, %lu wrong-sized intensities",
        static_cast<unsigned long>(c.scans_rejected_empty),
        static_cast<unsigned long>(c.scans_rejected_stamp),
        static_cast<unsigned long>(p.scans_rejected_future),
        static_cast<unsigned long>(c.scans_rejected_time_increment),
        static_cast<unsigned long>(c.scans_rejected_angles),
        static_cast<unsigned long>(c.scans_rejected_range_limits),
        static_cast<unsigned long>(c.scans_rejected_intensity_size));
  }
  if (p.scans_dropped_no_mount > logged_.scans_dropped_no_mount) {
    NODELET_WARN_THROTTLE(5.0, "no TF %s -> %s yet: %lu scans dropped", options_.base_frame.c_str(),
                          options_.mount_frame.c_str(),
                          static_cast<unsigned long>(p.scans_dropped_no_mount));
  }
  if (p.scans_dropped_queue_full > logged_.scans_dropped_queue_full) {
    NODELET_WARN_THROTTLE(5.0, "scan queue full (clock stalled?): %lu scans dropped",
                          static_cast<unsigned long>(p.scans_dropped_queue_full));
  }
  if (p.restarts_scan_jump > logged_.restarts_scan_jump ||
      p.restarts_clock_jump > logged_.restarts_clock_jump) {
    NODELET_WARN("scan stamps or the clock jumped back (bag loop or restart): assembler restarted");
  }
  if (c.encoder_restarts > r.encoder_restarts || p.tf_restarts > logged_.tf_restarts) {
    NODELET_WARN("encoder or TF stamps jumped back: that buffer was restarted");
  }
  if (c.encoder_samples_rejected > r.encoder_samples_rejected ||
      p.encoder_rejected_future > logged_.encoder_rejected_future ||
      p.tf_rejected > logged_.tf_rejected) {
    NODELET_WARN_THROTTLE(
        5.0,
        "rejected so far: %lu encoder samples (non-finite, out of order, duplicate), %lu "
        "stamped ahead of the clock, %lu TF transforms",
        static_cast<unsigned long>(c.encoder_samples_rejected),
        static_cast<unsigned long>(p.encoder_rejected_future),
        static_cast<unsigned long>(p.tf_rejected));
  }
  logged_ = p;
}

void AssemblerRos::publishDiagnostics() {
  diagnostic_msgs::DiagnosticArrayPtr array(new diagnostic_msgs::DiagnosticArray);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const AssemblerPipeline::Counters current = pipeline_->counters();
    array->status.push_back(
        diagnosticStatus(name_, current, diagnosed_, pipeline_->sizes(), active_));
    diagnosed_ = current;
  }
  array->header.stamp = ros::Time::now();
  diagnostics_pub_.publish(array);
}

}  // namespace asv_laser_assembler
