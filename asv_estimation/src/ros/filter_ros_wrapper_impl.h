// Definition of FilterRosWrapper<FilterT>; included only by the three instantiation units.
// Everything from message to estimate lives in EstimatorAdapter (shared with the headless bag
// processor); this file only adds the node: subscriptions, TF, publishers, status and diagnostics.
#pragma once

#include "filter_ros_wrapper.h"

#include "asv_estimation/ic_filter.h"
#include "asv_estimation/mb3d_filter.h"
#include "asv_estimation/mbcf_filter.h"
#include "asv_estimation/ros/estimator_adapter.h"
#include "asv_estimation/ros/estimator_diagnostics.h"

#include <asv_msgs/EstimatorStatus.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Vector3Stamped.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <Eigen/Cholesky>

#include <cmath>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace asv_estimation {

template <class FilterT>
struct FilterTraits;
template <>
struct FilterTraits<IcFilter> {
  static constexpr const char* kKind = "ic";
};
template <>
struct FilterTraits<Mb3dFilter> {
  static constexpr const char* kKind = "mb3d";
};
template <>
struct FilterTraits<MbcfFilter> {
  static constexpr const char* kKind = "mbcf";
};

template <class FilterT>
struct FilterRosWrapper<FilterT>::Impl {
  Impl(ros::NodeHandle nh_in, ros::NodeHandle pnh_in, const std::string& name_in)
      : nh(nh_in),
        pnh(pnh_in),
        name(name_in),
        tf_listener(tf_buffer),
        diagnostics(nh_in, pnh_in, name_in) {
    std::string config_file;
    if (!pnh.getParam("config_file", config_file)) {
      throw std::runtime_error(name + ": private parameter 'config_file' (filter YAML) is not set");
    }
    adapter.reset(new EstimatorAdapter(
        FilterTraits<FilterT>::kKind, config_file,
        [this](const std::string& base, const std::string& frame, Eigen::Quaterniond* q,
               Eigen::Vector3d* t,
               std::string* error) { return lookupMount(base, frame, q, t, error); }));
    // Which filter publishes TF is a deployment choice (boat.launch), not a filter parameter:
    // the private parameter overrides output.publish_tf of the YAML when set.
    bool publish_tf = false;
    if (pnh.getParam("publish_tf", publish_tf)) adapter->setPublishTf(publish_tf);

    odometry_pub = pnh.advertise<nav_msgs::Odometry>("odometry", 20);
    status_pub = pnh.advertise<asv_msgs::EstimatorStatus>("status", 2);
    // The estimators subscribe eagerly: the state must follow every measurement even while
    // nobody listens, or the first subscriber would get a filter restarting from scratch.
    imu_sub =
        nh.subscribe("/imu/data", 200, &Impl::onImu, this, ros::TransportHints().tcpNoDelay());
    gps_sub = nh.subscribe("/gps/fix", 20, &Impl::onGps, this);
    compass_sub = nh.subscribe("/compass/heading", 50, &Impl::onCompass, this);
    if (std::string(FilterTraits<FilterT>::kKind) != "ic") {
      thrust_sub = nh.subscribe("/thrusters/command", 50, &Impl::onThrust, this);
    }
    if (adapter->usesMapFixes()) {
      setUpMapAnchor();
      map_fix_sub = nh.subscribe("/map_fix", 10, &Impl::onMapFix, this);
      // For the map node fed by this filter's TF (its prior_offset_topic): the correction of its
      // prior into the map, so that it does not apply its own last registration again.
      map_offset_pub = pnh.advertise<geometry_msgs::Vector3Stamped>("map_offset", 2);
    }

    diagnostics.setHardwareID(std::string("asv_estimation/") + adapter->filter().name());
    diagnostics.add(std::string(adapter->filter().name()) + " estimator", this, &Impl::diagnose);
    status_timer = pnh.createTimer(ros::Duration(adapter->output().status_period_s),
                                   &Impl::onStatusTimer, this);
    NODELET_INFO("%s filter started: world frame %s, TF %s, config %s", adapter->filter().name(),
                 adapter->output().world_frame_type.c_str(),
                 adapter->output().publish_tf ? "published" : "not published", config_file.c_str());
  }

  const std::string& getName() const { return name; }  // for the NODELET_* macros

  bool lookupMount(const std::string& base, const std::string& frame, Eigen::Quaterniond* q,
                   Eigen::Vector3d* t, std::string* error) {
    try {
      const geometry_msgs::TransformStamped tf =
          tf_buffer.lookupTransform(base, frame, ros::Time(0));
      *q = Eigen::Quaterniond(tf.transform.rotation.w, tf.transform.rotation.x,
                              tf.transform.rotation.y, tf.transform.rotation.z);
      *t = Eigen::Vector3d(tf.transform.translation.x, tf.transform.translation.y,
                           tf.transform.translation.z);
      NODELET_INFO("%s: mounting of %s in %s found (t = %.3f %.3f %.3f m)", name.c_str(),
                   frame.c_str(), base.c_str(), t->x(), t->y(), t->z());
      return true;
    } catch (const tf2::TransformException& e) {
      *error = e.what();
      NODELET_WARN_THROTTLE(5.0, "%s: no TF %s -> %s yet (%s); its messages are dropped",
                            name.c_str(), base.c_str(), frame.c_str(), e.what());
      return false;
    }
  }

  void onImu(const sensor_msgs::ImuConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex);
    if (adapter->onImu(*msg)) publishIfNew();
  }

  void onGps(const sensor_msgs::NavSatFixConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex);
    if (adapter->onGps(*msg)) publishIfNew();
  }

  void onCompass(const asv_msgs::CompassHeadingConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex);
    if (adapter->onCompass(*msg)) publishIfNew();
  }

  void onThrust(const asv_msgs::ThrusterCommandConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex);
    adapter->onThrust(*msg);
  }

  /// The map's offset prior from the private parameters: map_anchor/anchor_m [3] and
  /// map_anchor/covariance_m2 [9, row-major] (asv_map_anchoring's sidecar loaded with rosparam),
  /// or map_anchor/new_map (the map node starts a new map from this filter's poses: anchored to
  /// the estimate at the first fix), or else the GPS-offset statistics.
  void setUpMapAnchor() {
    std::vector<double> anchor, covariance;
    const bool has_anchor = pnh.getParam("map_anchor/anchor_m", anchor);
    const bool has_covariance = pnh.getParam("map_anchor/covariance_m2", covariance);
    pnh.param("map_anchor/new_map", anchor_at_first_fix, false);
    if (has_anchor || has_covariance) {
      Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
      bool ok = anchor.size() == 3 && covariance.size() == 9;
      for (std::size_t i = 0; ok && i < 9; ++i) c(i / 3, i % 3) = covariance[i];
      ok = ok && c.allFinite() && std::isfinite(anchor[0] + anchor[1] + anchor[2]) &&
           (c - c.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * (1.0 + c.norm()) &&
           c.llt().info() == Eigen::Success && !anchor_at_first_fix;
      if (!ok)
        throw std::runtime_error(
            name +
            ": map_anchor/anchor_m needs 3 finite values and map_anchor/covariance_m2 9 "
            "(row-major, symmetric positive definite), without map_anchor/new_map");
      adapter->setMapOffsetPrior(Eigen::Vector3d(anchor[0], anchor[1], anchor[2]), c);
      NODELET_INFO("%s: map anchored at (%.2f, %.2f, %.2f) m, std (%.2f, %.2f, %.2f) m",
                   name.c_str(), anchor[0], anchor[1], anchor[2], std::sqrt(c(0, 0)),
                   std::sqrt(c(1, 1)), std::sqrt(c(2, 2)));
    } else if (!anchor_at_first_fix) {
      adapter->setMapOffsetPriorFromGpsStatistics();
    }
  }

  void onMapFix(const nav_msgs::OdometryConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex);
    if (anchor_at_first_fix) {
      if (!adapter->anchorMapToCurrentEstimate()) return;  // not initialized yet
      anchor_at_first_fix = false;
      NODELET_INFO("%s: new map anchored to the current estimate", name.c_str());
    }
    if (adapter->onMapFix(*msg)) {
      publishMapOffset(msg->header.stamp);
    } else {
      NODELET_WARN_THROTTLE(5.0, "%s: map fix in frames %s -> %s dropped (expected %s -> %s)",
                            name.c_str(), msg->header.frame_id.c_str(), msg->child_frame_id.c_str(),
                            adapter->output().world_frame_id.c_str(),
                            adapter->output().base_frame_id.c_str());
    }
  }

  void publishIfNew() {
    const nav_msgs::OdometryPtr odom = adapter->takeOdometry();
    if (!odom) return;
    odometry_pub.publish(odom);
    const OutputParams& output = adapter->output();
    if (output.publish_tf) {
      geometry_msgs::TransformStamped t;
      t.header.stamp = odom->header.stamp;
      t.header.frame_id = output.tf_parent_frame;
      t.child_frame_id = output.base_frame_id;
      t.transform.translation.x = odom->pose.pose.position.x;
      t.transform.translation.y = odom->pose.pose.position.y;
      t.transform.translation.z = odom->pose.pose.position.z;
      t.transform.rotation = odom->pose.pose.orientation;
      tf_broadcaster.sendTransform(t);
    }
  }

  /// ~map_offset: map minus world (ENU [m]) once a map is anchored, in the world frame.
  void publishMapOffset(const ros::Time& stamp) {
    Eigen::Vector3d offset;
    if (!map_offset_pub || !adapter->mapOffsetEnu(&offset)) return;
    geometry_msgs::Vector3Stamped msg;
    msg.header.stamp = stamp;
    msg.header.frame_id = adapter->output().world_frame_id;
    msg.vector.x = offset.x();
    msg.vector.y = offset.y();
    msg.vector.z = offset.z();
    map_offset_pub.publish(msg);
  }

  void onStatusTimer(const ros::TimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex);
    status_pub.publish(adapter->status(ros::Time::now()));
    publishMapOffset(ros::Time::now());
    // update() publishes only once its own period has elapsed; on this timer of the same period
    // half the calls land just short of it (0.6 Hz measured): this timer is the period.
    diagnostics.force_update();
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    // Called from diagnostics.update() inside onStatusTimer (mutex held).
    diagnostic_builder.fill(*adapter, &stat);
  }

  ros::NodeHandle nh, pnh;
  std::string name;
  std::mutex mutex;
  tf2_ros::Buffer tf_buffer;
  tf2_ros::TransformListener tf_listener;
  tf2_ros::TransformBroadcaster tf_broadcaster;
  diagnostic_updater::Updater diagnostics;
  std::unique_ptr<EstimatorAdapter> adapter;
  EstimatorDiagnostics diagnostic_builder;
  ros::Publisher odometry_pub, status_pub, map_offset_pub;
  ros::Subscriber imu_sub, gps_sub, compass_sub, thrust_sub, map_fix_sub;
  bool anchor_at_first_fix = false;  // map_anchor/new_map until the first fix
  ros::Timer status_timer;
};

template <class FilterT>
FilterRosWrapper<FilterT>::FilterRosWrapper(ros::NodeHandle nh, ros::NodeHandle private_nh,
                                            const std::string& name)
    : impl_(new Impl(nh, private_nh, name)) {}

template <class FilterT>
FilterRosWrapper<FilterT>::~FilterRosWrapper() = default;

}  // namespace asv_estimation
