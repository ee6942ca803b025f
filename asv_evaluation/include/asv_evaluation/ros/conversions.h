// ROS messages -> evaluation samples (the one place; used by `evaluate` and the headless
// processor).
#pragma once

#include <nav_msgs/Odometry.h>

#include "asv_evaluation/trajectory.h"

namespace asv_evaluation {

/// Pose in header.frame_id (map) and twist: nav_msgs/Odometry carries the twist in child_frame_id
/// (base_link), so it is rotated into the world frame here.
TrajectorySample trajectorySampleFromOdometry(const nav_msgs::Odometry& odom);

}  // namespace asv_evaluation
