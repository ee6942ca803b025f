// Least-squares line and plane fits (PCA) and a RANSAC plane search, used by the pole experiment
// and by the tests that check assembled geometry.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

namespace asv_laser_assembler {

using Points3d = std::vector<Eigen::Vector3d>;

struct LineFit {
  bool valid = false;  ///< false for fewer than 2 distinct points or non-finite input
  std::size_t num_points = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();    ///< [m]
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  ///< unit, z component >= 0
  double rms_distance = 0.0;                             ///< [m] RMS point-to-line distance
  double inclination = 0.0;  ///< [rad] angle between the line and the vertical (fixed-frame z)
};

struct PlaneFit {
  bool valid = false;  ///< false for fewer than 3 non-collinear points or non-finite input
  std::size_t num_points = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   ///< unit
  double rms_distance = 0.0;                           ///< [m] RMS point-to-plane distance
  /// [rad] angle between the plane and the vertical: 0 for a wall, pi/2 for a floor.
  double tilt_from_vertical = 0.0;
};

LineFit fitLine(const Points3d& points);
PlaneFit fitPlane(const Points3d& points);

struct RansacPlaneOptions {
  double inlier_distance = 0.05;  ///< [m]
  int iterations = 500;
  std::uint32_t seed = 1;  ///< deterministic by default: same cloud, same answer
  /// > 0: after the PCA fit on the inliers, refit once on every point within this distance [m] of
  /// that plane (a tight inlier_distance finds one surface, a wider band then measures it).
  double refit_distance = 0.0;
  /// Candidate planes whose unit normal fails this test are skipped (empty: any normal).
  std::function<bool(const Eigen::Vector3d& normal, const Eigen::Vector3d& point_on_plane)> accept;
};

/// Best-supported plane, refitted (PCA) on its inliers; `inliers` (optional) receives them.
PlaneFit ransacPlane(const Points3d& points, const RansacPlaneOptions& options,
                     Points3d* inliers = nullptr);

}  // namespace asv_laser_assembler
