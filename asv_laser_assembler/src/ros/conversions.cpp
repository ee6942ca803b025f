#include "asv_laser_assembler/ros/conversions.h"

#include <cmath>
#include <cstring>

namespace asv_laser_assembler {

ScanView toScanView(const sensor_msgs::LaserScan& scan) {
  ScanView v;
  v.stamp = scan.header.stamp.toSec();
  v.angle_min = scan.angle_min;
  v.angle_increment = scan.angle_increment;
  v.time_increment = scan.time_increment;
  v.range_min = scan.range_min;
  v.range_max = scan.range_max;
  v.has_extent = true;
  v.angle_max = scan.angle_max;
  v.scan_time = scan.scan_time;
  v.ranges = scan.ranges.data();
  v.num_ranges = scan.ranges.size();
  v.intensities = scan.intensities.data();
  v.num_intensities = scan.intensities.size();
  return v;
}

namespace {

sensor_msgs::PointCloud2Ptr cloudOf(const std::vector<SweepPoint>& points, double stamp,
                                    const std::string& frame_id) {
  sensor_msgs::PointCloud2Ptr cloud(new sensor_msgs::PointCloud2);
  cloud->header.stamp = ros::Time(stamp);
  cloud->header.frame_id = frame_id;
  cloud->height = 1;
  cloud->width = static_cast<uint32_t>(points.size());
  const char* names[] = {"x",        "y",        "z",        "intensity",
                         "t_offset", "origin_x", "origin_y", "origin_z"};
  for (uint32_t i = 0; i < 8; ++i) {
    sensor_msgs::PointField field;
    field.name = names[i];
    field.offset = i * 4;
    field.datatype = sensor_msgs::PointField::FLOAT32;
    field.count = 1;
    cloud->fields.push_back(field);
  }
  cloud->is_bigendian = false;
  cloud->point_step = sizeof(SweepPoint);
  cloud->row_step = cloud->point_step * cloud->width;
  cloud->is_dense = true;  // only finite points are assembled
  cloud->data.resize(cloud->row_step);
  if (!points.empty()) std::memcpy(cloud->data.data(), points.data(), cloud->data.size());
  return cloud;
}

}  // namespace

sensor_msgs::PointCloud2Ptr toPointCloud2(const Sweep& sweep, const std::string& frame_id) {
  return cloudOf(sweep.points, sweep.start_time, frame_id);
}

sensor_msgs::PointCloud2Ptr noReturnToPointCloud2(const Sweep& sweep, const std::string& frame_id) {
  return cloudOf(sweep.no_return, sweep.start_time, frame_id);
}

Eigen::Isometry3d toIsometry(const geometry_msgs::Transform& transform) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() =
      Eigen::Vector3d(transform.translation.x, transform.translation.y, transform.translation.z);
  t.linear() = Eigen::Quaterniond(transform.rotation.w, transform.rotation.x, transform.rotation.y,
                                  transform.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return t;
}

Eigen::Quaterniond yawOnly(const Eigen::Quaterniond& q) {
  const double yaw = std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                                1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
}

}  // namespace asv_laser_assembler
