// Reader of plain-text point clouds (the libpointmatcher example scans: "x,y,z[,nx,ny,nz]" with a
// header line, or whitespace-separated "x y z" without one).
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace asv_map_maintenance {

struct TextCloud {
  std::vector<Eigen::Vector3f> points;   // [m]
  std::vector<Eigen::Vector3f> normals;  // unit; empty when the file has none
};

/// Throws std::runtime_error naming the file and line on a missing file, a malformed or
/// non-finite line, or an empty cloud.
TextCloud loadTextCloud(const std::string& path);

}  // namespace asv_map_maintenance
