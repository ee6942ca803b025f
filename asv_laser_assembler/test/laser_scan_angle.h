// Test-only C++ type for pcg_node/LaserScanAngle (liangfok/tilting_lidar_scanner), read from the
// real bag without that package: same fields, same md5 (md5 depends on field types and names,
// not on the package), hand-written serializer.
#pragma once

#include <ros/message_traits.h>
#include <ros/serialization.h>
#include <sensor_msgs/LaserScan.h>

namespace pcg_node {

struct LaserScanAngle {
  sensor_msgs::LaserScan laserScan;
  double stepAngle = 0.0;  // [deg] servo tilt of this scan
};

}  // namespace pcg_node

namespace ros {
namespace message_traits {
template <>
struct MD5Sum<pcg_node::LaserScanAngle> {
  static const char* value() { return "30358f102c455f189e399cac31281d85"; }
  static const char* value(const pcg_node::LaserScanAngle&) { return value(); }
};
template <>
struct DataType<pcg_node::LaserScanAngle> {
  static const char* value() { return "pcg_node/LaserScanAngle"; }
  static const char* value(const pcg_node::LaserScanAngle&) { return value(); }
};
template <>
struct Definition<pcg_node::LaserScanAngle> {
  static const char* value() { return "sensor_msgs/LaserScan laserScan\nfloat64 stepAngle\n"; }
  static const char* value(const pcg_node::LaserScanAngle&) { return value(); }
};
}  // namespace message_traits

namespace serialization {
template <>
struct Serializer<pcg_node::LaserScanAngle> {
  template <typename Stream, typename T>
  inline static void allInOne(Stream& stream, T m) {
    stream.next(m.laserScan);
    stream.next(m.stepAngle);
  }
  ROS_DECLARE_ALLINONE_SERIALIZER
};
}  // namespace serialization
}  // namespace ros
