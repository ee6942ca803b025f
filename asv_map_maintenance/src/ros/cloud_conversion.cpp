#include "asv_map_maintenance/ros/cloud_conversion.h"

#include <cstring>
#include <utility>

namespace asv_map_maintenance {

namespace {
const sensor_msgs::PointField* findField(const sensor_msgs::PointCloud2& cloud,
                                         const std::string& name) {
  for (const auto& f : cloud.fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}
}  // namespace

bool sweepFromCloud(const sensor_msgs::PointCloud2& cloud, Sweep* sweep, std::string* error) {
  if (cloud.is_bigendian) {
    *error = "big-endian clouds are not supported";
    return false;
  }
  const std::size_t n = static_cast<std::size_t>(cloud.width) * cloud.height;
  if (cloud.point_step == 0 || cloud.row_step < cloud.width * cloud.point_step ||
      cloud.data.size() < static_cast<std::size_t>(cloud.row_step) * cloud.height) {
    *error = "cloud data size does not match width/height/point_step/row_step";
    return false;
  }
  const char* required[] = {"x", "y", "z", "origin_x", "origin_y", "origin_z"};
  const sensor_msgs::PointField* f[7] = {};
  for (int i = 0; i < 6; ++i) {
    f[i] = findField(cloud, required[i]);
    if (!f[i]) {
      *error = std::string("cloud has no field '") + required[i] + "'";
      return false;
    }
  }
  f[6] = findField(cloud, "t_offset");
  for (int i = 0; i < 7; ++i) {
    if (!f[i]) continue;
    if (f[i]->datatype != sensor_msgs::PointField::FLOAT32 || f[i]->offset + 4 > cloud.point_step) {
      *error = "field '" + f[i]->name + "' must be FLOAT32 inside point_step";
      return false;
    }
  }
  sweep->stamp_s = cloud.header.stamp.toSec();
  sweep->points.resize(n);
  sweep->origins.resize(n);
  sweep->time_offsets_s.resize(f[6] ? n : 0);
  std::size_t k = 0;
  for (std::uint32_t row = 0; row < cloud.height; ++row) {
    for (std::uint32_t col = 0; col < cloud.width; ++col, ++k) {
      const std::uint8_t* p = &cloud.data[row * cloud.row_step + col * cloud.point_step];
      float v[7] = {0.f, 0.f, 0.f, 0.f, 0.f, 0.f, 0.f};
      for (int i = 0; i < 7; ++i) {
        if (f[i]) std::memcpy(&v[i], p + f[i]->offset, 4);
      }
      sweep->points[k] = Eigen::Vector3f(v[0], v[1], v[2]);
      sweep->origins[k] = Eigen::Vector3f(v[3], v[4], v[5]);
      if (f[6]) sweep->time_offsets_s[k] = v[6];
    }
  }
  return true;
}

bool addNoReturnFromCloud(const sensor_msgs::PointCloud2& cloud, Sweep* sweep, std::string* error) {
  Sweep rays;
  if (!sweepFromCloud(cloud, &rays, error)) return false;
  if (rays.stamp_s != sweep->stamp_s) {
    *error = "no-return cloud stamped " + std::to_string(rays.stamp_s) + ", sweep " +
             std::to_string(sweep->stamp_s);
    return false;
  }
  sweep->no_return_ends = std::move(rays.points);
  sweep->no_return_origins = std::move(rays.origins);
  return true;
}

sensor_msgs::PointCloud2Ptr cloudFromMap(const PointMap& map,
                                         const std::vector<std::size_t>* subset,
                                         const std::string& frame_id) {
  sensor_msgs::PointCloud2Ptr cloud(new sensor_msgs::PointCloud2);
  cloud->header.frame_id = frame_id;
  const char* names[] = {"x",        "y",        "z",         "normal_x",
                         "normal_y", "normal_z", "p_dynamic", "observations"};
  for (int i = 0; i < 8; ++i) {
    sensor_msgs::PointField field;
    field.name = names[i];
    field.offset = static_cast<std::uint32_t>(4 * i);
    field.datatype = i < 7 ? sensor_msgs::PointField::FLOAT32 : sensor_msgs::PointField::UINT32;
    field.count = 1;
    cloud->fields.push_back(field);
  }
  const std::size_t n = subset ? subset->size() : map.size();
  cloud->height = 1;
  cloud->width = static_cast<std::uint32_t>(n);
  cloud->point_step = 32;
  cloud->row_step = cloud->point_step * cloud->width;
  cloud->is_bigendian = false;
  cloud->is_dense = true;
  cloud->data.resize(static_cast<std::size_t>(cloud->row_step));
  std::uint8_t* out = cloud->data.data();
  for (std::size_t k = 0; k < n; ++k, out += 32) {
    const std::size_t i = subset ? (*subset)[k] : k;
    std::memcpy(out, map.positions()[i].data(), 12);
    std::memcpy(out + 12, map.normals()[i].data(), 12);
    std::memcpy(out + 24, &map.pDynamic()[i], 4);
    std::memcpy(out + 28, &map.observations()[i], 4);
  }
  return cloud;
}

nav_msgs::Odometry registrationOdometry(const SweepOutcome& out, const ros::Time& stamp,
                                        const std::string& map_frame,
                                        const std::string& base_frame) {
  nav_msgs::Odometry odom;
  odom.header.stamp = stamp;
  odom.header.frame_id = map_frame;
  odom.child_frame_id = base_frame;
  // Written out rather than tf2::toMsg: Debian's tf2_eigen flips the quaternion to w >= 0 and
  // Noetic's does not; the fed filters must get the same bytes on both.
  const Eigen::Vector3d p = out.corrected_pose.translation();
  const Eigen::Quaterniond q(out.corrected_pose.linear());
  odom.pose.pose.position.x = p.x();
  odom.pose.pose.position.y = p.y();
  odom.pose.pose.position.z = p.z();
  odom.pose.pose.orientation.x = q.x();
  odom.pose.pose.orientation.y = q.y();
  odom.pose.pose.orientation.z = q.z();
  odom.pose.pose.orientation.w = q.w();
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) odom.pose.covariance[6 * r + c] = out.registration.covariance(r, c);
  odom.twist.covariance[0] = -1.0;  // no twist estimate
  return odom;
}

}  // namespace asv_map_maintenance
