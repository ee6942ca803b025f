// ROS wrapper of MapMaintainer: /laser/sweep in, icp_odom / point_map / static_map /
// dynamic_points out, map services. Holds no algorithm. Used by the nodelet (and, through the
// nodelet loader, by map_maintenance_node).
#pragma once

#include "asv_map_maintenance/map_maintainer.h"

#include <asv_map_maintenance/CorrectPose.h>
#include <asv_map_maintenance/GetBoundedMap.h>
#include <asv_map_maintenance/MapFile.h>
#include <asv_map_maintenance/SetMode.h>
#include <geometry_msgs/Vector3Stamped.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>

namespace asv_map_maintenance {

class MapMaintenanceRos {
 public:
  /// Throws std::runtime_error (naming every bad key) when the configuration is invalid.
  MapMaintenanceRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);
  /// Stops the rays' thread and subscription before the members they use go.
  ~MapMaintenanceRos();
  /// Used by the NODELET_* logging macros.
  const std::string& getName() const { return name_; }

 private:
  void onSweep(const sensor_msgs::PointCloud2ConstPtr& cloud);
  void onNoReturn(const sensor_msgs::PointCloud2ConstPtr& cloud);
  /// The laser/sweep_no_return cloud stamped like the sweep (removed from the buffer), waiting up
  /// to ros.no_return_wait_s for it; null if it does not come.
  sensor_msgs::PointCloud2ConstPtr takeNoReturn(const ros::Time& stamp);
  void publishMaps(const ros::Time& stamp);
  void onMapSubscriber(const ros::SingleSubscriberPublisher& pub, int which);
  bool onSaveMap(MapFile::Request& req, MapFile::Response& res);
  bool onLoadMap(MapFile::Request& req, MapFile::Response& res);
  bool onReset(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool onSetMode(SetMode::Request& req, SetMode::Response& res);
  bool onGetMode(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool onGetBoundedMap(GetBoundedMap::Request& req, GetBoundedMap::Response& res);
  bool onCorrectPose(CorrectPose::Request& req, CorrectPose::Response& res);
  bool lookupPrior(const ros::Time& stamp, Eigen::Isometry3d* pose, std::string* error);

  std::string name_;
  NodeParams ros_params_;
  std::unique_ptr<MapMaintainer> maintainer_;
  std::mutex mutex_;  // sweeps and services may run on different threads of a nodelet manager
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Subscriber sweep_sub_, no_return_sub_;
  ros::Subscriber prior_offset_sub_;  // the pose source's map offset (prior_offset_topic)
  Eigen::Vector3d prior_offset_m_ = Eigen::Vector3d::Zero();  // [m] map minus world, ENU
  bool have_prior_offset_ = false;
  // The rays arrive on their own queue and thread, so that a sweep callback can wait for them.
  ros::CallbackQueue no_return_queue_;
  std::unique_ptr<ros::AsyncSpinner> no_return_spinner_;
  std::mutex no_return_mutex_;
  std::condition_variable no_return_arrived_;
  std::deque<sensor_msgs::PointCloud2ConstPtr> no_return_;  // newest last, a few sweeps deep
  std::size_t sweeps_without_no_return_ = 0;
  ros::Publisher odom_pub_, map_pub_, static_pub_, dynamic_pub_;
  std::vector<ros::ServiceServer> services_;
  std::size_t processed_sweeps_ = 0;
};

}  // namespace asv_map_maintenance
