// ROS messages <-> core types: PointCloud2 sweeps and maps, the registration as Odometry (one
// builder for the live node and process_bag). Fields are read by name (the laser assembler's layout
// is not included as a header): x y z (required), origin_x origin_y origin_z (required), t_offset
// (optional), all FLOAT32.
#pragma once

#include "asv_map_maintenance/map_maintainer.h"
#include "asv_map_maintenance/point_map.h"
#include "asv_map_maintenance/sweep.h"

#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/PointCloud2.h>

#include <string>
#include <vector>

namespace asv_map_maintenance {

/// Fills `sweep` (stamp from the header); returns false with `error` set on a malformed cloud.
bool sweepFromCloud(const sensor_msgs::PointCloud2& cloud, Sweep* sweep, std::string* error);
/// Fills sweep->no_return_ends/origins from a /laser/sweep_no_return cloud (x y z = where each
/// beam leaves the laser's range, origin_x/y/z). False with `error` on a malformed cloud or one
/// whose stamp differs from the sweep's (they must be the same sweep).
bool addNoReturnFromCloud(const sensor_msgs::PointCloud2& cloud, Sweep* sweep, std::string* error);

/// Map points (all, or `subset`) as x y z normal_x normal_y normal_z p_dynamic (FLOAT32) and
/// observations (UINT32).
sensor_msgs::PointCloud2Ptr cloudFromMap(const PointMap& map,
                                         const std::vector<std::size_t>* subset,
                                         const std::string& frame_id);

/// An accepted registration as published on icp_odom: the corrected pose of `base_frame` in
/// `map_frame`, ICP's covariance (x y z rx ry rz, variance 1e6 along the free directions), no
/// twist (twist covariance[0] = -1).
nav_msgs::Odometry registrationOdometry(const SweepOutcome& out, const ros::Time& stamp,
                                        const std::string& map_frame,
                                        const std::string& base_frame);

}  // namespace asv_map_maintenance
