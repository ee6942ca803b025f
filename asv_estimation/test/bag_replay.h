// Replays a bag through EstimatorAdapter exactly as the nodelets and the headless processor do:
// mountings from StaticMounts, messages in bag order, odometry drained after every message
// and converted with asv_evaluation's trajectorySampleFromOdometry.
#pragma once

#include <asv_evaluation/ros/conversions.h>
#include <asv_evaluation/trajectory.h>

#include <memory>
#include <string>

#include "asv_estimation/ros/estimator_adapter.h"
#include "asv_estimation/ros/static_mounts.h"

namespace asv_estimation {
namespace test {

/// One filter being fed, and the trajectory it produced.
struct FedFilter {
  FedFilter(const std::string& kind, const std::string& config, const StaticMounts& mounts)
      : name(kind),
        adapter(new EstimatorAdapter(kind, config, mounts.asLookup())),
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
