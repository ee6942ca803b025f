#include "asv_estimation/ros/static_mounts.h"

#include <tf2/LinearMath/Quaternion.h>
#include <tf2/exceptions.h>

namespace asv_estimation {

geometry_msgs::TransformStamped staticTransform(const std::string& parent, const std::string& child,
                                                double x, double y, double z, double yaw,
                                                double pitch, double roll) {
  geometry_msgs::TransformStamped t;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation.x = x;
  t.transform.translation.y = y;
  t.transform.translation.z = z;
  tf2::Quaternion q;
  q.setRPY(roll, pitch, yaw);
  t.transform.rotation.x = q.x();
  t.transform.rotation.y = q.y();
  t.transform.rotation.z = q.z();
  t.transform.rotation.w = q.w();
  return t;
}

void StaticMounts::add(const geometry_msgs::TransformStamped& transform) {
  core_.setTransform(transform, "static_mounts", true);
}

void StaticMounts::add(const tf2_msgs::TFMessage& message) {
  for (const geometry_msgs::TransformStamped& t : message.transforms) add(t);
}

bool StaticMounts::lookup(const std::string& base_frame, const std::string& sensor_frame,
                          Eigen::Quaterniond* q_base_sensor, Eigen::Vector3d* t_base_sensor,
                          std::string* error) const {
  try {
    const geometry_msgs::TransformStamped tf =
        core_.lookupTransform(base_frame, sensor_frame, ros::Time(0));
    *q_base_sensor = Eigen::Quaterniond(tf.transform.rotation.w, tf.transform.rotation.x,
                                        tf.transform.rotation.y, tf.transform.rotation.z);
    *t_base_sensor = Eigen::Vector3d(tf.transform.translation.x, tf.transform.translation.y,
                                     tf.transform.translation.z);
    return true;
  } catch (const tf2::TransformException& e) {
    if (error) *error = e.what();
    return false;
  }
}

EstimatorAdapter::MountLookup StaticMounts::asLookup() const {
  return
      [this](const std::string& base, const std::string& frame, Eigen::Quaterniond* q,
             Eigen::Vector3d* t, std::string* error) { return lookup(base, frame, q, t, error); };
}

}  // namespace asv_estimation
