// Replays a bag through EstimatorAdapter exactly as the nodelets and the headless processor do:
// mountings from a tf2::BufferCore, messages in bag order, odometry drained after every message
// and converted with asv_evaluation's trajectorySampleFromOdometry.
#pragma once

#include <asv_evaluation/ros/conversions.h>
#include <asv_evaluation/trajectory.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>
#include <tf2_msgs/TFMessage.h>

#include <memory>
#include <string>

#include "asv_estimation/ros/estimator_adapter.h"

namespace asv_estimation {
namespace test {

/// Static mountings (a bag's /tf_static, or transforms the test knows from a README).
class StaticMounts {
 public:
  void add(const geometry_msgs::TransformStamped& t) { core_.setTransform(t, "test", true); }
  void add(const tf2_msgs::TFMessage& msg) {
    for (const geometry_msgs::TransformStamped& t : msg.transforms) add(t);
  }
  EstimatorAdapter::MountLookup lookup() const {
    return [this](const std::string& base, const std::string& frame, Eigen::Quaterniond* q,
                  Eigen::Vector3d* t, std::string* error) {
      try {
        const geometry_msgs::TransformStamped tf = core_.lookupTransform(base, frame, ros::Time(0));
        *q = Eigen::Quaterniond(tf.transform.rotation.w, tf.transform.rotation.x,
                                tf.transform.rotation.y, tf.transform.rotation.z);
        *t = Eigen::Vector3d(tf.transform.translation.x, tf.transform.translation.y,
                             tf.transform.translation.z);
        return true;
      } catch (const tf2::TransformException& e) {
        if (error) *error = e.what();
        return false;
      }
    };
  }

 private:
  tf2::BufferCore core_{ros::Duration(1.0e6)};
};

/// One filter being fed, and the trajectory it produced.
struct FedFilter {
  FedFilter(const std::string& kind, const std::string& config, const StaticMounts& mounts)
      : name(kind),
        adapter(new EstimatorAdapter(kind, config, mounts.lookup())),
        trajectory(kind) {}
  void drain() {
    while (nav_msgs::OdometryPtr odom = adapter->takeOdometry())
      trajectory.append(asv_evaluation::trajectorySampleFromOdometry(*odom));
  }
  std::string name;
  std::unique_ptr<EstimatorAdapter> adapter;
  asv_evaluation::Trajectory trajectory;
};

}  // namespace test
}  // namespace asv_estimation
