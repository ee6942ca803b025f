// Definition of FilterRosWrapper<FilterT>; included only by the three instantiation units.
#pragma once

#include "filter_ros_wrapper.h"
#include "ros_conversions.h"

#include "asv_estimation/geodesy.h"
#include "asv_estimation/ic_filter.h"
#include "asv_estimation/mb3d_filter.h"
#include "asv_estimation/mbcf_filter.h"
#include "asv_estimation/params.h"

#include <asv_common/strict_config.h>
#include <asv_msgs/EstimatorStatus.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <mutex>
#include <stdexcept>

namespace asv_estimation {

template <class FilterT>
struct FilterTraits;

template <>
struct FilterTraits<IcFilter> {
  using Params = IcParams;
  static Params load(asv_common::StrictConfig& c) { return loadIcParams(c); }
  static std::vector<std::string> thrusterNames(const Params&) { return {}; }
};

template <>
struct FilterTraits<Mb3dFilter> {
  using Params = Mb3dParams;
  static Params load(asv_common::StrictConfig& c) { return loadMb3dParams(c); }
  static std::vector<std::string> thrusterNames(const Params& p) {
    std::vector<std::string> names;
    for (const auto& t : p.model.thrusters) names.push_back(t.name);
    return names;
  }
};

template <>
struct FilterTraits<MbcfFilter> {
  using Params = MbcfParams;
  static Params load(asv_common::StrictConfig& c) { return loadMbcfParams(c); }
  static std::vector<std::string> thrusterNames(const Params& p) {
    std::vector<std::string> names;
    for (const auto& t : p.model.thrusters) names.push_back(t.name);
    return names;
  }
};

template <class FilterT>
struct FilterRosWrapper<FilterT>::Impl {
  using Traits = FilterTraits<FilterT>;

  /// Sensor mounting from TF, looked up once per sensor.
  struct Mount {
    std::string frame;
    bool known = false;
    Eigen::Quaterniond q_base_sensor = Eigen::Quaterniond::Identity();
    Eigen::Vector3d t_base_sensor = Eigen::Vector3d::Zero();  // [m] FLU
  };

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
    asv_common::StrictConfig config = asv_common::StrictConfig::fromFile(config_file);
    const typename Traits::Params params = Traits::load(config);
    output = loadOutputParams(config);
    config.finish();  // throws naming every missing, unknown or out-of-range key
    thruster_names = Traits::thrusterNames(params);
    geodesy.reset(
        new GeodeticConverter(GeodeticConverter::frameFromName(output.world_frame_type),
                              GeodeticDatum{output.datum_latitude_deg, output.datum_longitude_deg,
                                            output.datum_height_m}));
    grid_convergence =
        geodesy->gridConvergence(output.datum_latitude_deg, output.datum_longitude_deg);
    filter.reset(new FilterT(params));

    odometry_pub = pnh.advertise<nav_msgs::Odometry>("odometry", 20);
    status_pub = pnh.advertise<asv_msgs::EstimatorStatus>("status", 2);
    // The estimators subscribe eagerly: the state must follow every measurement even while
    // nobody listens, or the first subscriber would get a filter restarting from scratch.
    imu_sub =
        nh.subscribe("/imu/data", 200, &Impl::onImu, this, ros::TransportHints().tcpNoDelay());
    gps_sub = nh.subscribe("/gps/fix", 20, &Impl::onGps, this);
    compass_sub = nh.subscribe("/compass/heading", 50, &Impl::onCompass, this);
    if (!thruster_names.empty()) {
      thrust_sub = nh.subscribe("/thrusters/command", 50, &Impl::onThrust, this);
    }
    imu_mount.frame = "imu_link";
    gps_mount.frame = "gps_antenna";
    compass_mount.frame = "compass_link";

    diagnostics.setHardwareID(std::string("asv_estimation/") + filter->name());
    diagnostics.add(std::string(filter->name()) + " estimator", this, &Impl::diagnose);
    status_timer =
        pnh.createTimer(ros::Duration(output.status_period_s), &Impl::onStatusTimer, this);
    NODELET_INFO("%s filter started: world frame %s, config %s", filter->name(),
                 output.world_frame_type.c_str(), config_file.c_str());
  }

  const std::string& getName() const { return name; }  // for the NODELET_* macros

  /// True when the mounting of `mount` is known (looked up now if needed).
  bool mounted(Mount* mount, const std::string& message_frame) {
    if (mount->known) return true;
    if (!message_frame.empty()) {
      // tf2 rejects the leading slash some drivers still write ("/gps").
      mount->frame = message_frame[0] == '/' ? message_frame.substr(1) : message_frame;
    }
    try {
      const geometry_msgs::TransformStamped t =
          tf_buffer.lookupTransform(output.base_frame_id, mount->frame, ros::Time(0));
      mount->q_base_sensor = Eigen::Quaterniond(t.transform.rotation.w, t.transform.rotation.x,
                                                t.transform.rotation.y, t.transform.rotation.z)
                                 .normalized();
      mount->t_base_sensor = Eigen::Vector3d(t.transform.translation.x, t.transform.translation.y,
                                             t.transform.translation.z);
      mount->known = true;
      NODELET_INFO("%s: mounting of %s in %s found (t = %.3f %.3f %.3f m)", filter->name(),
                   mount->frame.c_str(), output.base_frame_id.c_str(), mount->t_base_sensor.x(),
                   mount->t_base_sensor.y(), mount->t_base_sensor.z());
      return true;
    } catch (const tf2::TransformException& e) {
      NODELET_WARN_THROTTLE(5.0, "%s: no TF %s -> %s yet (%s); its messages are dropped",
                            filter->name(), output.base_frame_id.c_str(), mount->frame.c_str(),
                            e.what());
      return false;
    }
  }

  void onImu(const sensor_msgs::ImuConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex);
    if (!mounted(&imu_mount, msg->header.frame_id)) return;
    filter->addImu(ros_conversions::imuFromMsg(*msg, imu_mount.q_base_sensor));
    publishIfNew();
  }

  void onGps(const sensor_msgs::NavSatFixConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex);
    if (!mounted(&gps_mount, msg->header.frame_id)) return;
    filter->setGpsLeverArm(frames::frdFromFlu(gps_mount.t_base_sensor));
    filter->addGps(ros_conversions::gpsFromMsg(*msg, *geodesy));
    publishIfNew();
  }

  void onCompass(const asv_msgs::CompassHeadingConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex);
    if (!mounted(&compass_mount, msg->header.frame_id)) return;
    const Eigen::Vector3d x_axis = compass_mount.q_base_sensor * Eigen::Vector3d::UnitX();
    const double mount_yaw_flu = std::atan2(x_axis.y(), x_axis.x());
    filter->addCompass(ros_conversions::compassFromMsg(
        *msg, mount_yaw_flu, output.magnetic_declination_rad, grid_convergence));
    publishIfNew();
  }

  void onThrust(const asv_msgs::ThrusterCommandConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex);
    filter->addThrust(ros_conversions::thrustFromMsg(*msg, thruster_names));
  }

  void publishIfNew() {
    if (!filter->initialized()) return;
    const NavState state = filter->state();
    if (!(state.stamp > last_published_stamp)) return;
    last_published_stamp = state.stamp;
    nav_msgs::OdometryPtr odom(new nav_msgs::Odometry);
    ros_conversions::fillOdometry(state, output.world_frame_id, output.base_frame_id, odom.get());
    odometry_pub.publish(odom);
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

  void onStatusTimer(const ros::TimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex);
    asv_msgs::EstimatorStatusPtr status(new asv_msgs::EstimatorStatus);
    status->header.stamp = ros::Time::now();
    status->estimator = filter->name();
    status->initialized = filter->initialized();
    for (std::size_t i = 0; i < kSensorCount; ++i) {
      const Sensor sensor = static_cast<Sensor>(i);
      if (sensor == Sensor::kThrusters && thruster_names.empty()) continue;
      const SensorCounters& c = filter->counters(sensor);
      asv_msgs::SensorStatus s;
      s.sensor = sensorName(sensor);
      s.accepted = c.accepted;
      s.rejected_invalid = c.rejected_invalid;
      s.rejected_out_of_order = c.rejected_out_of_order;
      s.rejected_gate = c.rejected_gate;
      s.last_innovation = c.last_innovation;
      s.last_nis = c.last_nis;
      status->sensors.push_back(s);
    }
    status_pub.publish(status);
    diagnostics.update();
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    // Called from diagnostics.update() inside onStatusTimer (mutex held).
    if (!imu_mount.known || !gps_mount.known || !compass_mount.known) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "sensor mounting missing in TF");
    } else if (!filter->initialized()) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "waiting for GPS and compass");
    } else {
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "tracking");
    }
    for (std::size_t i = 0; i < kSensorCount; ++i) {
      const Sensor sensor = static_cast<Sensor>(i);
      const SensorCounters& c = filter->counters(sensor);
      const std::string n = sensorName(sensor);
      stat.add(n + " accepted", c.accepted);
      stat.add(n + " rejected invalid", c.rejected_invalid);
      stat.add(n + " rejected out of order", c.rejected_out_of_order);
      stat.add(n + " rejected gate", c.rejected_gate);
      stat.add(n + " last NIS", c.last_nis);
    }
    stat.add("resets", filter->resets());
  }

  ros::NodeHandle nh, pnh;
  std::string name;
  std::mutex mutex;
  OutputParams output;
  std::vector<std::string> thruster_names;
  std::unique_ptr<GeodeticConverter> geodesy;
  double grid_convergence = 0.0;
  std::unique_ptr<FilterT> filter;
  tf2_ros::Buffer tf_buffer;
  tf2_ros::TransformListener tf_listener;
  tf2_ros::TransformBroadcaster tf_broadcaster;
  diagnostic_updater::Updater diagnostics;
  ros::Publisher odometry_pub, status_pub;
  ros::Subscriber imu_sub, gps_sub, compass_sub, thrust_sub;
  ros::Timer status_timer;
  Mount imu_mount, gps_mount, compass_mount;
  double last_published_stamp = -1.0;
};

template <class FilterT>
FilterRosWrapper<FilterT>::FilterRosWrapper(ros::NodeHandle nh, ros::NodeHandle private_nh,
                                            const std::string& name)
    : impl_(new Impl(nh, private_nh, name)) {}

template <class FilterT>
FilterRosWrapper<FilterT>::~FilterRosWrapper() = default;

}  // namespace asv_estimation
