// ROS wrapper shared by the three filters (IC, MB3D, MBCF): one class template, instantiated
// once per filter in src/ros/wrapper_*.cpp. The node and nodelet shells only construct it.
//
// Private parameters: config_file (the filter's YAML, read with asv_common::StrictConfig: every
// key required, unknown keys rejected); MB3D and MBCF: map_anchor/anchor_m,
// map_anchor/covariance_m2 or map_anchor/new_map (the map's offset prior, see
// Impl::setUpMapAnchor). Inputs (remappable): /imu/data, /gps/fix, /compass/heading,
// /thrusters/command, /map_fix (MB3D, MBCF: registrations to the shore map, nav_msgs/Odometry map
// -> base_link, e.g. the map node's icp_odom). Outputs in the private namespace (/<filter>/...):
// odometry (nav_msgs/Odometry, map -> base_link, twist in base_link), status
// (asv_msgs/EstimatorStatus); optional TF; diagnostics on /diagnostics.
#pragma once

#include <ros/node_handle.h>

#include <memory>
#include <string>

namespace asv_estimation {

template <class FilterT>
class FilterRosWrapper {
 public:
  /// Throws std::runtime_error (naming every bad key) when the configuration is unusable.
  FilterRosWrapper(ros::NodeHandle nh, ros::NodeHandle private_nh, const std::string& name);
  ~FilterRosWrapper();
  FilterRosWrapper(const FilterRosWrapper&) = delete;
  FilterRosWrapper& operator=(const FilterRosWrapper&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class IcFilter;
class Mb3dFilter;
class MbcfFilter;
extern template class FilterRosWrapper<IcFilter>;
extern template class FilterRosWrapper<Mb3dFilter>;
extern template class FilterRosWrapper<MbcfFilter>;

}  // namespace asv_estimation
