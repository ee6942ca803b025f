#include "ground_truth_tf_broadcaster.h"

#include <geometry_msgs/TransformStamped.h>
#include <nodelet/nodelet.h>

#include <cmath>

namespace asv_simulation {

GroundTruthTfBroadcaster::GroundTruthTfBroadcaster(ros::NodeHandle nh, ros::NodeHandle private_nh,
                                                   std::string name)
    : name_(std::move(name)) {
  private_nh.param<std::string>("parent_frame", parent_frame_, "map");
  private_nh.param<std::string>("child_frame", child_frame_, "base_link");
  if (parent_frame_.empty() || child_frame_.empty() || parent_frame_ == child_frame_) {
    NODELET_ERROR(
        "parent_frame '%s' and child_frame '%s' must be distinct and non-empty; using map -> "
        "base_link",
        parent_frame_.c_str(), child_frame_.c_str());
    parent_frame_ = "map";
    child_frame_ = "base_link";
  }
  subscriber_ =
      nh.subscribe("ground_truth/odometry", 200, &GroundTruthTfBroadcaster::onOdometry, this);
  NODELET_INFO("broadcasting %s -> %s from %s", parent_frame_.c_str(), child_frame_.c_str(),
               subscriber_.getTopic().c_str());
}

void GroundTruthTfBroadcaster::onOdometry(const nav_msgs::Odometry::ConstPtr& odometry) {
  const geometry_msgs::Point& p = odometry->pose.pose.position;
  const geometry_msgs::Quaternion& q = odometry->pose.pose.orientation;
  const double q_norm = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  const bool finite =
      std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(q_norm);
  if (!finite || q_norm < 1e-6) {
    ++rejected_;
    NODELET_WARN_THROTTLE(
        5.0, "rejected odometry with a non-finite pose or a zero quaternion (%ld rejected)",
        rejected_);
    return;
  }
  // TF refuses repeated stamps and a jump back means a restarted bag: drop, count and say so.
  if (!last_stamp_.isZero() && odometry->header.stamp <= last_stamp_) {
    ++rejected_;
    NODELET_WARN_THROTTLE(5.0, "rejected odometry stamped %.6f, not after %.6f (%ld rejected)",
                          odometry->header.stamp.toSec(), last_stamp_.toSec(), rejected_);
    return;
  }
  last_stamp_ = odometry->header.stamp;
  geometry_msgs::TransformStamped transform;
  transform.header.stamp = odometry->header.stamp;
  transform.header.frame_id = parent_frame_;
  transform.child_frame_id = child_frame_;
  transform.transform.translation.x = p.x;
  transform.transform.translation.y = p.y;
  transform.transform.translation.z = p.z;
  transform.transform.rotation.w = q.w / q_norm;
  transform.transform.rotation.x = q.x / q_norm;
  transform.transform.rotation.y = q.y / q_norm;
  transform.transform.rotation.z = q.z / q_norm;
  broadcaster_.sendTransform(transform);
}

}  // namespace asv_simulation
