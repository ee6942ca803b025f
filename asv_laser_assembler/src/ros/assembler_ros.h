// ROS wrapper of the assembler core: /laser/scan + /laser/encoder + TF -> /laser/sweep.
// Holds no algorithm: it buffers scans for the TF latency, samples TF every tf_sample_period
// over each scan into the core's pose buffer (the core interpolates per beam), and publishes the
// core's sweeps. Subscriptions exist only while someone listens to /laser/sweep.
#pragma once

#include <deque>
#include <memory>
#include <mutex>
#include <string>

#include <asv_msgs/EncoderAngle.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "asv_laser_assembler/assembler_config.h"
#include "asv_laser_assembler/laser_assembler.h"

namespace asv_laser_assembler {

class AssemblerRos {
 public:
  /// Reads the YAML named by the private parameter `config_file`; throws asv_common::ConfigError
  /// (naming every bad key) or std::runtime_error when it is missing.
  AssemblerRos(ros::NodeHandle nh, ros::NodeHandle private_nh, std::string name);

  /// For the NODELET_* logging macros (named after the nodelet / node).
  const std::string& getName() const { return name_; }

 private:
  void connectionChanged();
  void scanCallback(const sensor_msgs::LaserScanConstPtr& scan);
  void encoderCallback(const asv_msgs::EncoderAngleConstPtr& encoder);
  void processReadyScans(const ros::Time& now);
  bool ensureMount();
  void sampleTf(double t_begin, double t_end);
  void reportDrops();
  void resetState();

  std::string name_;
  ros::NodeHandle nh_;
  AssemblerConfig core_config_;
  NodeOptions options_;
  std::unique_ptr<LaserAssembler> core_;
  bool mount_known_ = false;

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Publisher sweep_pub_;
  ros::Subscriber scan_sub_, encoder_sub_;

  std::mutex mutex_;
  std::deque<sensor_msgs::LaserScanConstPtr> pending_;
  double last_tf_sample_ = -1.0;     ///< [s] newest pose sample taken from TF
  double newest_scan_stamp_ = -1.0;  ///< [s] to detect the clock jumping back (bag loop, restart)
  std::uint64_t scans_dropped_queue_full_ = 0;
  std::uint64_t scans_dropped_no_mount_ = 0;
  AssemblerCounters reported_;
};

}  // namespace asv_laser_assembler
