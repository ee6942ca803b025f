#include "bag_writer.h"

#include <asv_msgs/CompassHeading.h>
#include <asv_msgs/EncoderAngle.h>
#include <asv_msgs/ThrusterCommand.h>
#include <geometry_msgs/PointStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <rosbag/bag.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/NavSatFix.h>
#include <tf2_msgs/TFMessage.h>
#include <unistd.h>

#include <boost/make_shared.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "asv_simulation/simulator.h"

namespace asv_simulation {
namespace {

ros::Time toRosTime(std::int64_t epoch_s, double seconds) {
  const double whole = std::floor(seconds);
  std::int64_t sec = epoch_s + static_cast<std::int64_t>(whole);
  std::int64_t nsec = std::llround((seconds - whole) * 1e9);
  if (nsec >= 1000000000) {
    ++sec;
    nsec -= 1000000000;
  }
  return ros::Time(static_cast<std::uint32_t>(sec), static_cast<std::uint32_t>(nsec));
}

geometry_msgs::Quaternion toMsg(const Eigen::Quaterniond& q) {
  geometry_msgs::Quaternion m;
  m.w = q.w();
  m.x = q.x();
  m.y = q.y();
  m.z = q.z();
  return m;
}

geometry_msgs::Vector3 toVectorMsg(const Eigen::Vector3d& v) {
  geometry_msgs::Vector3 m;
  m.x = v.x();
  m.y = v.y();
  m.z = v.z();
  return m;
}

}  // namespace

BagSink::BagSink(rosbag::Bag* bag, std::int64_t start_epoch_unix_s)
    : bag_(bag), epoch_s_(start_epoch_unix_s) {}

template <typename Message>
void BagSink::write(const std::string& topic, const SampleTime& time, const Message& message) {
  // A message arrives when measured, but never before the time its own stamp claims.
  bag_->write(topic, toRosTime(epoch_s_, std::max(time.true_time_s, time.stamp_s)), message);
  ++messages_;
}

void BagSink::onStaticTransforms(double true_time_s,
                                 const std::vector<StaticTransform>& transforms) {
  tf2_msgs::TFMessage message;
  const ros::Time stamp = toRosTime(epoch_s_, true_time_s);
  for (const StaticTransform& t : transforms) {
    geometry_msgs::TransformStamped ts;
    ts.header.stamp = stamp;
    ts.header.frame_id = t.parent_frame;
    ts.child_frame_id = t.child_frame;
    ts.transform.translation = toVectorMsg(t.translation_m);
    ts.transform.rotation = toMsg(t.rotation);
    message.transforms.push_back(ts);
  }
  // /tf_static is latched; rosbag play re-latches topics whose connection header says so.
  auto header = boost::make_shared<ros::M_string>();
  (*header)["callerid"] = "/simulate_mission";
  (*header)["latching"] = "1";
  (*header)["topic"] = "/tf_static";
  (*header)["type"] = ros::message_traits::datatype<tf2_msgs::TFMessage>();
  (*header)["md5sum"] = ros::message_traits::md5sum<tf2_msgs::TFMessage>();
  (*header)["message_definition"] = ros::message_traits::definition<tf2_msgs::TFMessage>();
  bag_->write("/tf_static", stamp, message, header);
  ++messages_;
}

void BagSink::onImu(const ImuSample& s) {
  sensor_msgs::Imu m;
  m.header.stamp = toRosTime(epoch_s_, s.time.stamp_s);
  m.header.frame_id = "imu_link";
  m.orientation_covariance[0] = -1.0;  // no orientation estimate (docs/conventions.md)
  m.angular_velocity = toVectorMsg(s.angular_velocity_radps);
  m.linear_acceleration = toVectorMsg(s.specific_force_mps2);
  for (int i = 0; i < 3; ++i) {
    m.angular_velocity_covariance[4 * i] = s.gyro_variance_radps2;
    m.linear_acceleration_covariance[4 * i] = s.accel_variance_mps2;
  }
  write("/imu/data", s.time, m);
}

void BagSink::onCompass(const CompassSample& s) {
  asv_msgs::CompassHeading m;
  m.header.stamp = toRosTime(epoch_s_, s.time.stamp_s);
  m.header.frame_id = "compass_link";
  m.heading = s.heading_rad;
  m.variance = s.variance_rad2;
  m.true_north = s.true_north;
  write("/compass/heading", s.time, m);
}

void BagSink::onGps(const GpsSample& s) {
  sensor_msgs::NavSatFix m;
  m.header.stamp = toRosTime(epoch_s_, s.time.stamp_s);
  m.header.frame_id = "gps_antenna";
  m.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  m.status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
  m.latitude = s.latitude_deg;
  m.longitude = s.longitude_deg;
  m.altitude = s.altitude_m;
  for (int i = 0; i < 3; ++i) m.position_covariance[4 * i] = s.position_variance_enu_m2(i);
  m.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
  write("/gps/fix", s.time, m);
}

void BagSink::onThrusterCommand(const ThrusterCommandSample& s) {
  asv_msgs::ThrusterCommand m;
  m.header.stamp = toRosTime(epoch_s_, s.time.stamp_s);
  m.header.frame_id = "base_link";
  m.names = s.names;
  m.thrust = s.thrust_n;
  write("/thrusters/command", s.time, m);
}

void BagSink::onPrism(const PrismSample& s) {
  geometry_msgs::PointStamped m;
  m.header.stamp = toRosTime(epoch_s_, s.time.stamp_s);
  m.header.frame_id = "map";
  m.point.x = s.position_map_m.x();
  m.point.y = s.position_map_m.y();
  m.point.z = s.position_map_m.z();
  write("/ground_truth/prism", s.time, m);
}

void BagSink::onGroundTruth(const GroundTruthSample& s) {
  nav_msgs::Odometry m;
  m.header.stamp = toRosTime(epoch_s_, s.time.stamp_s);
  m.header.frame_id = "map";
  m.child_frame_id = "base_link";
  m.pose.pose.position.x = s.position_map_m.x();
  m.pose.pose.position.y = s.position_map_m.y();
  m.pose.pose.position.z = s.position_map_m.z();
  m.pose.pose.orientation = toMsg(s.orientation_map_base);
  m.twist.twist.linear = toVectorMsg(s.linear_velocity_base_mps);
  m.twist.twist.angular = toVectorMsg(s.angular_velocity_base_radps);
  write("/ground_truth/odometry", s.time, m);
}

void BagSink::onLaserScan(const LaserScanSample& s) {
  sensor_msgs::LaserScan m;
  m.header.stamp = toRosTime(epoch_s_, s.time.stamp_s);
  m.header.frame_id = "laser";
  m.angle_min = static_cast<float>(s.angle_min_rad);
  m.angle_increment = static_cast<float>(s.angle_increment_rad);
  m.angle_max =
      static_cast<float>(s.angle_min_rad + s.angle_increment_rad * (s.ranges_m.size() - 1));
  m.time_increment = static_cast<float>(s.time_increment_s);
  m.scan_time = static_cast<float>(s.scan_time_s);
  m.range_min = static_cast<float>(s.range_min_m);
  m.range_max = static_cast<float>(s.range_max_m);
  m.ranges = s.ranges_m;
  m.intensities = s.intensities;
  // The scan is complete only after its last beam.
  SampleTime arrival = s.time;
  arrival.true_time_s += s.time_increment_s * s.ranges_m.size();
  arrival.stamp_s = s.time.stamp_s;
  write("/laser/scan", arrival, m);
}

void BagSink::onEncoder(const EncoderSample& s) {
  asv_msgs::EncoderAngle m;
  m.header.stamp = toRosTime(epoch_s_, s.time.stamp_s);
  m.header.frame_id = "laser_mount";
  m.angle = s.angle_rad;
  write("/laser/encoder", s.time, m);
}

MissionSummary writeMissionBag(const Scenario& scenario, double duration_s,
                               const std::string& output_path) {
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) {
    throw std::runtime_error("writeMissionBag: duration must be a positive number of seconds");
  }
  const std::string temporary_path = output_path + ".tmp." + std::to_string(::getpid());
  MissionSummary summary;
  try {
    rosbag::Bag bag;
    bag.open(temporary_path, rosbag::bagmode::Write);
    BagSink sink(&bag, scenario.start_epoch_unix_s);
    Simulator simulator(scenario);
    simulator.run(duration_s, &sink);
    bag.close();
    summary.duration_s = simulator.time();
    summary.messages = sink.messages();
    summary.true_distance_m = simulator.trueDistance();
    summary.mean_gps_error_m = simulator.meanGpsHorizontalError();
  } catch (const std::exception& e) {
    std::remove(temporary_path.c_str());
    throw std::runtime_error("writing " + output_path + " failed: " + e.what());
  }
  if (std::rename(temporary_path.c_str(), output_path.c_str()) != 0) {
    std::remove(temporary_path.c_str());
    throw std::runtime_error("cannot rename " + temporary_path + " to " + output_path);
  }
  return summary;
}

}  // namespace asv_simulation
