// The one place where ROS messages meet the core's types.
#pragma once

#include <string>

#include <geometry_msgs/Transform.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <Eigen/Geometry>

#include "asv_laser_assembler/types.h"

namespace asv_laser_assembler {

/// View onto the message's arrays (the message must outlive the view).
ScanView toScanView(const sensor_msgs::LaserScan& scan);

/// PointCloud2 with float32 fields x y z intensity t_offset origin_x origin_y origin_z, stamped
/// with the sweep's start time.
sensor_msgs::PointCloud2Ptr toPointCloud2(const Sweep& sweep, const std::string& frame_id);
/// The sweep's rays without return (Sweep::no_return) in the same layout and with the same
/// stamp as toPointCloud2, published on /laser/sweep_no_return: map maintenance pairs the two.
sensor_msgs::PointCloud2Ptr noReturnToPointCloud2(const Sweep& sweep, const std::string& frame_id);

Eigen::Isometry3d toIsometry(const geometry_msgs::Transform& transform);

/// Keeps only the yaw of `q` (ZYX): the attitude a 2D estimator would give (paper's baseline).
Eigen::Quaterniond yawOnly(const Eigen::Quaterniond& q);

}  // namespace asv_laser_assembler
