#include "asv_evaluation/ros/conversions.h"

namespace asv_evaluation {

TrajectorySample trajectorySampleFromOdometry(const nav_msgs::Odometry& odom) {
  TrajectorySample s;
  s.t = odom.header.stamp.toSec();
  const auto& p = odom.pose.pose.position;
  const auto& q = odom.pose.pose.orientation;
  s.position = Eigen::Vector3d(p.x, p.y, p.z);
  s.attitude = Eigen::Quaterniond(q.w, q.x, q.y, q.z);
  s.has_attitude = true;
  const auto& v = odom.twist.twist.linear;
  s.velocity = s.attitude.normalized() * Eigen::Vector3d(v.x, v.y, v.z);
  s.has_velocity = true;
  return s;
}

}  // namespace asv_evaluation
