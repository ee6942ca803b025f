// Sensor mountings from static transforms (a bag's /tf_static, or transforms a caller knows),
// answered as EstimatorAdapter::MountLookup. Offline tools (headless processor, bag-driven tests)
// use it where the nodelets use a live tf2 buffer.
#pragma once

#include <geometry_msgs/TransformStamped.h>
#include <tf2/buffer_core.h>
#include <tf2_msgs/TFMessage.h>

#include <Eigen/Geometry>

#include <string>

#include "asv_estimation/ros/estimator_adapter.h"

namespace asv_estimation {

/// A static transform parent -> child from a translation [m] and ZYX angles [rad], in the order
/// of static_transform_publisher's arguments (x y z yaw pitch roll).
geometry_msgs::TransformStamped staticTransform(const std::string& parent, const std::string& child,
                                                double x, double y, double z, double yaw,
                                                double pitch, double roll);

class StaticMounts {
 public:
  void add(const geometry_msgs::TransformStamped& transform);
  void add(const tf2_msgs::TFMessage& message);

  /// Pose of `sensor_frame` in `base_frame`; false (with tf2's reason in `error`) when the two
  /// frames are not connected by the transforms added so far.
  bool lookup(const std::string& base_frame, const std::string& sensor_frame,
              Eigen::Quaterniond* q_base_sensor, Eigen::Vector3d* t_base_sensor,
              std::string* error) const;

  /// A lookup bound to this object, which must outlive it.
  EstimatorAdapter::MountLookup asLookup() const;

 private:
  // Static transforms never expire; the cache length only bounds dynamic ones, which this
  // class does not hold.
  tf2::BufferCore core_{ros::Duration(1.0e6)};
};

}  // namespace asv_estimation
