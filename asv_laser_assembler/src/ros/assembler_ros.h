// ROS wrapper of the assembler: /laser/scan + /laser/encoder + /tf + /tf_static -> /laser/sweep,
// counters on /diagnostics. Holds no algorithm and no bad-input policy: both live in
// AssemblerPipeline (messages in, sweeps out), which this class feeds with ros::Time::now().
// Subscriptions exist only while someone listens to /laser/sweep; the rays without return are
// assembled only while someone listens to /laser/sweep_no_return as well.
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include <asv_msgs/EncoderAngle.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/buffer_core.h>
#include <tf2_msgs/TFMessage.h>

#include "assembler_pipeline.h"
#include "asv_laser_assembler/assembler_config.h"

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
  void tfCallback(const tf2_msgs::TFMessageConstPtr& message, bool is_static);
  void processAndPublish(double now);
  void reportDrops();
  void publishDiagnostics();

  std::string name_;
  ros::NodeHandle nh_;
  NodeOptions options_;
  // TF is fed by our own /tf subscriptions (not a TransformListener), so that the pipeline sees
  // every TF stamp of base_frame and screens TF like every other input.
  tf2::BufferCore tf_buffer_;
  std::unique_ptr<AssemblerPipeline> pipeline_;

  ros::Publisher sweep_pub_, no_return_pub_, diagnostics_pub_;
  ros::Subscriber scan_sub_, encoder_sub_, tf_sub_, tf_static_sub_;
  ros::WallTimer diagnostics_timer_;

  std::mutex mutex_;
  bool active_ = false;
  AssemblerPipeline::Counters logged_, diagnosed_;
};

}  // namespace asv_laser_assembler
