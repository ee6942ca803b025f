// Turns /ground_truth/odometry into TF parent -> child (default map -> base_link).
#pragma once

#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include <string>

namespace asv_simulation {

class GroundTruthTfBroadcaster {
 public:
  /// `nh` resolves the odometry topic, `private_nh` holds ~parent_frame and ~child_frame.
  GroundTruthTfBroadcaster(ros::NodeHandle nh, ros::NodeHandle private_nh, std::string name);
  const std::string& getName() const { return name_; }  // for the NODELET_* macros
  long rejectedMessages() const { return rejected_; }

 private:
  void onOdometry(const nav_msgs::Odometry::ConstPtr& odometry);

  std::string name_;
  std::string parent_frame_, child_frame_;
  ros::Subscriber subscriber_;
  tf2_ros::TransformBroadcaster broadcaster_;
  ros::Time last_stamp_;
  long rejected_ = 0;
};

}  // namespace asv_simulation
