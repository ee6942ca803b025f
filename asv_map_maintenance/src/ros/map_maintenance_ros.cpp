#include "map_maintenance_ros.h"

#include "asv_map_maintenance/map_io.h"
#include "asv_map_maintenance/ros/cloud_conversion.h"

#include <asv_common/strict_config.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <tf2_eigen/tf2_eigen.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace asv_map_maintenance {

namespace {
enum MapTopic { kFullMap = 0, kStaticMap = 1, kDynamicPoints = 2 };

std::string stemOf(const std::string& path) {
  const std::string ext = ".pcd";
  if (path.size() > ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0) {
    return path.substr(0, path.size() - ext.size());
  }
  return path;
}
}  // namespace

MapMaintenanceRos::MapMaintenanceRos(ros::NodeHandle nh, ros::NodeHandle pnh,
                                     const std::string& name)
    : name_(name), tf_listener_(tf_buffer_) {
  std::string config_file;
  if (!pnh.getParam("config_file", config_file)) {
    throw std::runtime_error(name +
                             ": private parameter ~config_file (path of the YAML) is not set");
  }
  auto config = asv_common::StrictConfig::fromFile(config_file);
  ros_params_ = readNodeParams(&config);
  const NodeParams& rp = ros_params_;
  const MapMaintenanceParams params = readParams(&config);
  config.finish();  // throws ConfigError naming every missing, unknown or out-of-range key

  maintainer_.reset(new MapMaintainer(params));
  Mode mode = Mode::kMapping;
  parseMode(rp.initial_mode, &mode);
  maintainer_->setMode(mode);
  if (rp.load_map_on_start) {
    maintainer_->loadMap(rp.map_file);  // a corrupt or mismatched file stops start-up
    NODELET_INFO("loaded map %s: %zu points, %u sessions", rp.map_file.c_str(),
                 maintainer_->map().size(), maintainer_->map().metadata().sessions_seen);
  }

  odom_pub_ = nh.advertise<nav_msgs::Odometry>("icp_odom", 10);
  map_pub_ = nh.advertise<sensor_msgs::PointCloud2>(
      "point_map", 1,
      [this](const ros::SingleSubscriberPublisher& p) { onMapSubscriber(p, kFullMap); });
  static_pub_ = nh.advertise<sensor_msgs::PointCloud2>(
      "static_map", 1,
      [this](const ros::SingleSubscriberPublisher& p) { onMapSubscriber(p, kStaticMap); });
  dynamic_pub_ = nh.advertise<sensor_msgs::PointCloud2>(
      "dynamic_points", 1,
      [this](const ros::SingleSubscriberPublisher& p) { onMapSubscriber(p, kDynamicPoints); });
  services_.push_back(pnh.advertiseService("save_map", &MapMaintenanceRos::onSaveMap, this));
  services_.push_back(pnh.advertiseService("load_map", &MapMaintenanceRos::onLoadMap, this));
  services_.push_back(pnh.advertiseService("reset", &MapMaintenanceRos::onReset, this));
  services_.push_back(pnh.advertiseService("set_mode", &MapMaintenanceRos::onSetMode, this));
  services_.push_back(pnh.advertiseService("get_mode", &MapMaintenanceRos::onGetMode, this));
  services_.push_back(
      pnh.advertiseService("get_bounded_map", &MapMaintenanceRos::onGetBoundedMap, this));
  services_.push_back(
      pnh.advertiseService("correct_pose", &MapMaintenanceRos::onCorrectPose, this));
  // The sweep is always needed (it builds the map), so this subscription is not lazy.
  sweep_sub_ = nh.subscribe("laser/sweep", 2, &MapMaintenanceRos::onSweep, this);
  // The live map-fix loop (boat.launch map_feedback): the pose source fuses this node's
  // registrations and publishes its map-offset estimate, which then corrects the prior instead of
  // the node's own last registration (MapMaintainer::correctPoseByOffset). A deployment choice,
  // like an estimator's publish_tf: a private parameter, not a key of the map YAML.
  const std::string offset_topic = pnh.param<std::string>("prior_offset_topic", "");
  if (!offset_topic.empty()) {
    prior_offset_sub_ = nh.subscribe<geometry_msgs::Vector3Stamped>(
        offset_topic, 5, [this](const geometry_msgs::Vector3StampedConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          prior_offset_m_ = Eigen::Vector3d(m->vector.x, m->vector.y, m->vector.z);
          have_prior_offset_ = prior_offset_m_.allFinite();
        });
    NODELET_INFO("prior corrected by the pose source's map offset on %s (map fixes fed back)",
                 offset_topic.c_str());
  }
  // The assembler publishes each sweep's rays without return just before the sweep, same stamp.
  if (maintainer_->params().dynamic.use_no_return_rays) {
    ros::SubscribeOptions options = ros::SubscribeOptions::create<sensor_msgs::PointCloud2>(
        "laser/sweep_no_return", 4,
        [this](const sensor_msgs::PointCloud2ConstPtr& cloud) { onNoReturn(cloud); },
        ros::VoidPtr(), &no_return_queue_);
    no_return_sub_ = nh.subscribe(options);
    no_return_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &no_return_queue_);
    no_return_spinner_->start();
  }
  NODELET_INFO("map maintenance ready in %s mode (config %s)", rp.initial_mode.c_str(),
               config_file.c_str());
}

bool MapMaintenanceRos::lookupPrior(const ros::Time& stamp, Eigen::Isometry3d* pose,
                                    std::string* error) {
  try {
    const auto tf =
        tf_buffer_.lookupTransform(maintainer_->params().frame.frame_id, ros_params_.base_frame,
                                   stamp, ros::Duration(ros_params_.tf_timeout_s));
    *pose = tf2::transformToEigen(tf);
    return true;
  } catch (const tf2::TransformException& e) {
    *error = e.what();
    return false;
  }
}

MapMaintenanceRos::~MapMaintenanceRos() {
  if (no_return_spinner_) no_return_spinner_->stop();
  no_return_sub_.shutdown();
}

void MapMaintenanceRos::onNoReturn(const sensor_msgs::PointCloud2ConstPtr& cloud) {
  {
    std::lock_guard<std::mutex> lock(no_return_mutex_);
    no_return_.push_back(cloud);
    while (no_return_.size() > 4) no_return_.pop_front();
  }
  no_return_arrived_.notify_all();
}

sensor_msgs::PointCloud2ConstPtr MapMaintenanceRos::takeNoReturn(const ros::Time& stamp) {
  std::unique_lock<std::mutex> lock(no_return_mutex_);
  sensor_msgs::PointCloud2ConstPtr found;
  const auto paired = [&] {
    for (auto it = no_return_.begin(); it != no_return_.end(); ++it) {
      if ((*it)->header.stamp != stamp) continue;
      found = *it;
      no_return_.erase(no_return_.begin(), it + 1);  // older ones lost their sweep
      return true;
    }
    return false;
  };
  // Wall time: the wait covers the transport of the other topic, not the recording's clock.
  // Without a publisher of the rays nothing can arrive: no wait (it would delay every sweep).
  const double wait_s = no_return_sub_.getNumPublishers() > 0 ? ros_params_.no_return_wait_s : 0.0;
  no_return_arrived_.wait_for(lock, std::chrono::duration<double>(wait_s), paired);
  return found;
}

void MapMaintenanceRos::onSweep(const sensor_msgs::PointCloud2ConstPtr& cloud) {
  const std::string& map_frame = maintainer_->params().frame.frame_id;
  if (cloud->header.frame_id != map_frame) {
    NODELET_WARN_THROTTLE(5.0, "sweep in frame '%s', expected '%s': dropped",
                          cloud->header.frame_id.c_str(), map_frame.c_str());
    return;
  }
  Sweep sweep;
  std::string error;
  if (!sweepFromCloud(*cloud, &sweep, &error)) {
    NODELET_WARN_THROTTLE(5.0, "malformed sweep dropped: %s", error.c_str());
    return;
  }
  if (no_return_sub_) {
    // Without its rays the sweep is still used (the reference rule); the loss is reported.
    const sensor_msgs::PointCloud2ConstPtr rays = takeNoReturn(cloud->header.stamp);
    if (!rays) {
      ++sweeps_without_no_return_;
      NODELET_WARN_THROTTLE(
          30.0,
          "%zu sweeps came without their laser/sweep_no_return cloud (assembler's "
          "scan.no_return_rays off?): used without free-space evidence",
          sweeps_without_no_return_);
    } else if (rays->header.frame_id != map_frame || !addNoReturnFromCloud(*rays, &sweep, &error)) {
      NODELET_WARN_THROTTLE(5.0, "malformed laser/sweep_no_return cloud ignored: %s",
                            rays->header.frame_id != map_frame ? "wrong frame" : error.c_str());
    }
  }
  Eigen::Isometry3d prior;
  if (!lookupPrior(cloud->header.stamp, &prior, &error)) {
    NODELET_WARN_THROTTLE(5.0, "no prior %s -> %s at the sweep time: %s", map_frame.c_str(),
                          ros_params_.base_frame.c_str(), error.c_str());
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (prior_offset_sub_) {
    // Zero until the pose source has anchored the map (its first fix): the prior as it is.
    maintainer_->correctPoseByOffset(have_prior_offset_ ? prior_offset_m_ : Eigen::Vector3d::Zero(),
                                     prior);
  }
  const SweepOutcome out = maintainer_->processSweep(std::move(sweep), prior);
  if (!out.processed) {
    NODELET_WARN_THROTTLE(5.0, "sweep refused: %s (%zu refused so far)", out.error.c_str(),
                          maintainer_->counters().refused_sweeps);
    return;
  }
  if (out.rejected_points.non_finite + out.rejected_points.out_of_range > 0) {
    NODELET_DEBUG("sweep: %zu non-finite and %zu out-of-range points dropped",
                  out.rejected_points.non_finite, out.rejected_points.out_of_range);
  }
  if (!out.registration.accepted) {
    NODELET_WARN_THROTTLE(5.0, "registration rejected, prior kept: %s",
                          out.registration.reason.c_str());
  } else {
    odom_pub_.publish(nav_msgs::OdometryPtr(new nav_msgs::Odometry(
        registrationOdometry(out, cloud->header.stamp, map_frame, ros_params_.base_frame))));
    NODELET_DEBUG("registered in %d iterations, overlap %.2f, rms %.3f m, %zu points added",
                  out.registration.iterations, out.registration.overlap_ratio,
                  out.registration.residual_rms_m, out.added.added);
  }
  if (out.added.map_full > 0) {
    NODELET_WARN_THROTTLE(30.0, "map full (%zu points): %zu new points refused",
                          maintainer_->map().size(), out.added.map_full);
  }
  ++processed_sweeps_;
  if (processed_sweeps_ % static_cast<std::size_t>(ros_params_.publish_map_every_n_sweeps) == 0) {
    publishMaps(cloud->header.stamp);
  }
}

void MapMaintenanceRos::publishMaps(const ros::Time& stamp) {
  const PointMap& map = maintainer_->map();
  const std::string& frame = map.metadata().frame_id;
  // Lazy: a map is converted only when someone listens.
  if (map_pub_.getNumSubscribers() > 0) {
    auto msg = cloudFromMap(map, nullptr, frame);
    msg->header.stamp = stamp;
    map_pub_.publish(msg);
  }
  if (static_pub_.getNumSubscribers() > 0) {
    const auto idx = map.staticIndices();
    auto msg = cloudFromMap(map, &idx, frame);
    msg->header.stamp = stamp;
    static_pub_.publish(msg);
  }
  if (dynamic_pub_.getNumSubscribers() > 0) {
    const auto idx = map.dynamicIndices();
    auto msg = cloudFromMap(map, &idx, frame);
    msg->header.stamp = stamp;
    dynamic_pub_.publish(msg);
  }
}

void MapMaintenanceRos::onMapSubscriber(const ros::SingleSubscriberPublisher& pub, int which) {
  std::lock_guard<std::mutex> lock(mutex_);
  const PointMap& map = maintainer_->map();
  std::vector<std::size_t> idx;
  if (which == kStaticMap) idx = map.staticIndices();
  if (which == kDynamicPoints) idx = map.dynamicIndices();
  auto msg = cloudFromMap(map, which == kFullMap ? nullptr : &idx, map.metadata().frame_id);
  msg->header.stamp = ros::Time::now();
  pub.publish(msg);
}

bool MapMaintenanceRos::onSaveMap(MapFile::Request& req, MapFile::Response& res) {
  const std::string path = req.path.empty() ? ros_params_.map_file : req.path;
  if (path.empty()) {
    res.success = false;
    res.message = "no path given and ros.map_file is empty";
    return true;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  try {
    if (maintainer_->params().pose_graph.enabled) {
      const SessionOptimisation graph = maintainer_->optimiseSession();
      if (graph.optimised)
        NODELET_INFO("pose graph: %zu sweeps re-inserted at optimised poses (median change %.3f m)",
                     graph.sweeps, graph.median_change_m);
      else
        NODELET_WARN("pose graph not applied (%s); the map built online is saved",
                     graph.error.c_str());
    }
    const PointMap& map = maintainer_->map();
    maintainer_->saveMap(path);
    const auto static_idx = map.staticIndices();
    const auto dynamic_idx = map.dynamicIndices();
    saveMap(map, stemOf(path) + "_static.pcd", &static_idx);
    saveMap(map, stemOf(path) + "_dynamic.pcd", &dynamic_idx);
    res.success = true;
    res.message = "saved " + std::to_string(map.size()) + " points to " + path + " (" +
                  std::to_string(static_idx.size()) + " static, " +
                  std::to_string(dynamic_idx.size()) + " dynamic alongside, " +
                  std::to_string(map.size() - static_idx.size() - dynamic_idx.size()) +
                  " unknown in neither)";
    NODELET_INFO("%s", res.message.c_str());
  } catch (const std::exception& e) {
    res.success = false;
    res.message = e.what();
    NODELET_ERROR("save_map failed: %s", e.what());
  }
  return true;
}

bool MapMaintenanceRos::onLoadMap(MapFile::Request& req, MapFile::Response& res) {
  const std::string path = req.path.empty() ? ros_params_.map_file : req.path;
  std::lock_guard<std::mutex> lock(mutex_);
  try {
    if (path.empty()) throw MapIoError("no path given and ros.map_file is empty");
    maintainer_->loadMap(path);
    res.success = true;
    res.message = "loaded " + std::to_string(maintainer_->map().size()) + " points from " + path;
    NODELET_INFO("%s", res.message.c_str());
  } catch (const std::exception& e) {
    res.success = false;
    res.message = std::string(e.what()) + "; the current map is kept";
    NODELET_ERROR("load_map refused: %s", res.message.c_str());
  }
  return true;
}

bool MapMaintenanceRos::onReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  maintainer_->reset();
  res.success = true;
  res.message = "map emptied, correction and stamps forgotten";
  NODELET_INFO("%s", res.message.c_str());
  return true;
}

bool MapMaintenanceRos::onSetMode(SetMode::Request& req, SetMode::Response& res) {
  Mode mode;
  if (!parseMode(req.mode, &mode)) {
    res.success = false;
    res.message = "unknown mode '" + req.mode + "' (mapping or localization)";
    return true;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  maintainer_->setMode(mode);
  res.success = true;
  res.message = std::string("mode ") + modeName(mode);
  NODELET_INFO("%s", res.message.c_str());
  return true;
}

bool MapMaintenanceRos::onGetMode(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  res.success = true;
  res.message = modeName(maintainer_->mode());
  return true;
}

bool MapMaintenanceRos::onGetBoundedMap(GetBoundedMap::Request& req, GetBoundedMap::Response& res) {
  const Eigen::Vector3d c(req.center.x, req.center.y, req.center.z);
  if (!c.allFinite() || !std::isfinite(req.radius_m) || req.radius_m <= 0.0 || req.radius_m > 1e5) {
    res.success = false;
    res.message = "center must be finite and radius_m in (0, 1e5] m";
    return true;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  const PointMap& map = maintainer_->map();
  const auto idx = map.indicesWithin(c.cast<float>(), req.radius_m);
  res.map = *cloudFromMap(map, &idx, map.metadata().frame_id);
  res.map.header.stamp = ros::Time::now();
  res.success = true;
  res.message = std::to_string(idx.size()) + " points";
  return true;
}

bool MapMaintenanceRos::onCorrectPose(CorrectPose::Request& req, CorrectPose::Response& res) {
  const std::string& map_frame = maintainer_->params().frame.frame_id;
  if (req.pose.header.frame_id != map_frame) {
    res.success = false;
    res.message = "pose must be in '" + map_frame + "'";
    return true;
  }
  Eigen::Isometry3d pose;
  tf2::fromMsg(req.pose.pose, pose);
  Eigen::Isometry3d prior;
  std::string error;
  if (!lookupPrior(req.pose.header.stamp, &prior, &error)) {
    res.success = false;
    res.message = "no prior at the pose's stamp: " + error;
    return true;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  try {
    maintainer_->correctPose(pose, prior);
  } catch (const std::exception& e) {
    res.success = false;
    res.message = e.what();
    return true;
  }
  res.success = true;
  res.message = "correction set";
  NODELET_INFO("correct_pose: correction set by operator");
  return true;
}

}  // namespace asv_map_maintenance
