// The TF message of a pose, for the tests and benchmarks that feed the pipeline and the nodelet.
#pragma once

#include <string>

#include <geometry_msgs/TransformStamped.h>
#include <ros/time.h>
#include <Eigen/Geometry>

namespace asv_laser_assembler {
namespace test {

/// parent <- child at `stamp`: child's origin `p` and orientation `q` in parent.
inline geometry_msgs::TransformStamped stampedTransform(const ros::Time& stamp,
                                                        const std::string& parent,
                                                        const std::string& child,
                                                        const Eigen::Vector3d& p,
                                                        const Eigen::Quaterniond& q) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation.x = p.x();
  t.transform.translation.y = p.y();
  t.transform.translation.z = p.z();
  t.transform.rotation.w = q.w();
  t.transform.rotation.x = q.x();
  t.transform.rotation.y = q.y();
  t.transform.rotation.z = q.z();
  return t;
}

}  // namespace test
}  // namespace asv_laser_assembler
