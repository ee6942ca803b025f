#include "asv_estimation/ros/estimator_adapter.h"

#include <asv_common/strict_config.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "asv_estimation/frames.h"
#include "asv_estimation/ic_filter.h"
#include "asv_estimation/mb3d_filter.h"
#include "asv_estimation/mbcf_filter.h"
#include "ros_conversions.h"

namespace asv_estimation {

namespace {

std::vector<std::string> namesOf(const std::vector<ThrusterGeometry>& thrusters) {
  std::vector<std::string> names;
  for (const auto& t : thrusters) names.push_back(t.name);
  return names;
}

}  // namespace

EstimatorAdapter::EstimatorAdapter(const std::string& kind, const std::string& config_file,
                                   MountLookup lookup, const ConfigOverrides& overrides)
    : lookup_(std::move(lookup)) {
  asv_common::StrictConfig config = asv_common::StrictConfig::fromFile(config_file);
  if (kind == "ic") {
    const IcParams params = loadIcParams(config);
    output_ = loadOutputParams(config);
    config.finish();  // throws naming every missing, unknown or out-of-range key
    filter_.reset(new IcFilter(params));
  } else if (kind == "mb3d") {
    Mb3dParams params = loadMb3dParams(config);
    output_ = loadOutputParams(config);
    config.finish();
    if (overrides.no_thrust_commands) params.model.thrust_commands = false;
    if (params.model.thrust_commands) thruster_names_ = namesOf(params.model.thrusters);
    filter_.reset(new Mb3dFilter(params));
  } else if (kind == "mbcf") {
    MbcfParams params = loadMbcfParams(config);
    output_ = loadOutputParams(config);
    config.finish();
    if (overrides.no_thrust_commands) params.model.thrust_commands = false;
    if (params.model.thrust_commands) thruster_names_ = namesOf(params.model.thrusters);
    filter_.reset(new MbcfFilter(params));
  } else {
    throw std::runtime_error("unknown estimator '" + kind + "' (expected ic | mb3d | mbcf)");
  }
  if (overrides.datum_given) {
    output_.datum_latitude_deg = overrides.datum_latitude_deg;
    output_.datum_longitude_deg = overrides.datum_longitude_deg;
    output_.datum_height_m = overrides.datum_height_m;
  }
  geodesy_.reset(
      new GeodeticConverter(GeodeticConverter::frameFromName(output_.world_frame_type),
                            GeodeticDatum{output_.datum_latitude_deg, output_.datum_longitude_deg,
                                          output_.datum_height_m}));
  grid_convergence_ =
      geodesy_->gridConvergence(output_.datum_latitude_deg, output_.datum_longitude_deg);
  imu_mount_.frame = "imu_link";
  gps_mount_.frame = "gps_antenna";
  compass_mount_.frame = "compass_link";
}

EstimatorAdapter::~EstimatorAdapter() = default;

bool EstimatorAdapter::mount(Mount* m, const std::string& message_frame) {
  if (m->known) return true;
  if (!message_frame.empty()) {
    // tf2 rejects the leading slash some drivers still write ("/gps").
    m->frame = message_frame[0] == '/' ? message_frame.substr(1) : message_frame;
  }
  if (lookup_ && lookup_(output_.base_frame_id, m->frame, &m->q_base_sensor, &m->t_base_sensor,
                         &last_mount_error_)) {
    m->q_base_sensor.normalize();
    m->known = true;
    return true;
  }
  ++unmounted_drops_;
  return false;
}

bool EstimatorAdapter::mounted() const {
  return imu_mount_.known && gps_mount_.known && compass_mount_.known;
}

bool EstimatorAdapter::onImu(const sensor_msgs::Imu& msg) {
  if (!mount(&imu_mount_, msg.header.frame_id)) return false;
  filter_->addImu(ros_conversions::imuFromMsg(msg, imu_mount_.q_base_sensor));
  return true;
}

std::string EstimatorAdapter::imuRefusal() const {
  if (filter_->imuRefusal().empty()) return "";
  return filter_->imuRefusal() + " (TF " + output_.base_frame_id + " -> " + imu_mount_.frame + ")";
}

bool EstimatorAdapter::onGps(const sensor_msgs::NavSatFix& msg) {
  if (!mount(&gps_mount_, msg.header.frame_id)) return false;
  filter_->setGpsLeverArm(frames::frdFromFlu(gps_mount_.t_base_sensor));
  GpsSample fix = ros_conversions::gpsFromMsg(msg, *geodesy_);
  const double from_datum_m = geodesy_->distanceFromDatum(msg.latitude, msg.longitude);
  if (from_datum_m > output_.max_datum_distance_m) {
    // Valid WGS84, but outside the local frame's reach (a datum left at another site): the
    // model filters would chase a water surface kilometres below the plane.
    ++fixes_beyond_datum_;
    farthest_fix_from_datum_m_ = std::max(farthest_fix_from_datum_m_, from_datum_m);
    fix.antenna_position_ned.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  filter_->addGps(fix);  // a refused fix is counted invalid by the filter
  return true;
}

bool EstimatorAdapter::onCompass(const asv_msgs::CompassHeading& msg) {
  if (!mount(&compass_mount_, msg.header.frame_id)) return false;
  const Eigen::Vector3d x_axis = compass_mount_.q_base_sensor * Eigen::Vector3d::UnitX();
  const double mount_yaw_flu = std::atan2(x_axis.y(), x_axis.x());
  filter_->addCompass(ros_conversions::compassFromMsg(
      msg, mount_yaw_flu, output_.magnetic_declination_rad, grid_convergence_));
  return true;
}

bool EstimatorAdapter::onThrust(const asv_msgs::ThrusterCommand& msg) {
  if (thruster_names_.empty()) return true;  // IC uses no thrust
  filter_->addThrust(ros_conversions::thrustFromMsg(msg, thruster_names_));
  return true;
}

bool EstimatorAdapter::onMapFix(const nav_msgs::Odometry& msg) {
  auto bare = [](const std::string& frame) {
    return !frame.empty() && frame[0] == '/' ? frame.substr(1) : frame;
  };
  if (bare(msg.header.frame_id) != output_.world_frame_id ||
      bare(msg.child_frame_id) != output_.base_frame_id)
    return false;
  MapFixSample fix;
  fix.stamp = msg.header.stamp.toSec();
  const auto& p = msg.pose.pose.position;
  fix.position_ned = frames::nedFromEnu(Eigen::Vector3d(p.x, p.y, p.z));
  Eigen::Matrix3d covariance_enu;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) covariance_enu(r, c) = msg.pose.covariance[6 * r + c];
  fix.covariance_ned = frames::nedCovarianceFromEnu(covariance_enu);
  filter_->addMapFix(fix);
  return true;
}

bool EstimatorAdapter::anchorMapToEstimateOf(const Estimator& map_builder) {
  if (!map_builder.initialized() || !filter_->initialized()) return false;
  return filter_->anchorMapToCurrentEstimate(map_builder.state().position_ned -
                                             filter_->state().position_ned);
}

bool EstimatorAdapter::mapOffsetEnu(Eigen::Vector3d* offset_enu) const {
  const NavState st = filter_->state();
  *offset_enu =
      st.map_offset_known ? frames::enuFromNed(st.map_offset_ned) : Eigen::Vector3d::Zero();
  return st.map_offset_known;
}

void EstimatorAdapter::setMapOffsetPrior(const Eigen::Vector3d& offset_enu,
                                         const Eigen::Matrix3d& covariance_enu) {
  filter_->setMapOffsetPrior(frames::nedFromEnu(offset_enu),
                             frames::nedCovarianceFromEnu(covariance_enu));
}

void EstimatorAdapter::flush() {
  filter_->flush();
}

nav_msgs::OdometryPtr EstimatorAdapter::takeOdometry() {
  if (!filter_->initialized()) return nullptr;
  const NavState state = filter_->state();
  if (!(state.stamp > last_taken_stamp_)) return nullptr;
  last_taken_stamp_ = state.stamp;
  nav_msgs::OdometryPtr odom(new nav_msgs::Odometry);
  ros_conversions::fillOdometry(state, output_.world_frame_id, output_.base_frame_id, odom.get());
  return odom;
}

asv_msgs::EstimatorStatusPtr EstimatorAdapter::status(const ros::Time& stamp) const {
  asv_msgs::EstimatorStatusPtr status(new asv_msgs::EstimatorStatus);
  status->header.stamp = stamp;
  status->estimator = filter_->name();
  status->initialized = filter_->initialized();
  status->resets = filter_->resets();
  status->divergences = filter_->divergences();
  if (!filter_->imuRefusal().empty()) status->imu_refused = imuRefusal();
  if (!filter_->divergenceLog().empty())
    status->last_divergence = filter_->divergenceLog().back().reason;
  for (std::size_t i = 0; i < kSensorCount; ++i) {
    const Sensor sensor = static_cast<Sensor>(i);
    if (sensor == Sensor::kThrusters && !usesThrusters()) continue;
    if (sensor == Sensor::kMapFix && !usesMapFixes()) continue;
    const SensorCounters& c = filter_->counters(sensor);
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
  return status;
}

bool EstimatorAdapter::worldPosition(const sensor_msgs::NavSatFix& msg,
                                     Eigen::Vector3d* enu) const {
  return geodesy_->toWorld(msg.latitude, msg.longitude, msg.altitude, enu);
}

}  // namespace asv_estimation
