// The corrections of one session's sweep poses, optimised together (issue 16, item 4).
//
// Each sweep was assembled with the pose source's poses (GPS-based: metre-level errors that drift
// slowly). Its correction C_i is a small rigid motion of the whole sweep in the map frame, written
// about the sweep's base position p_i as c_i = (t_i [m], w_i [rad]):
//   C_i(x) = R(w_i) (x - p_i) + p_i + t_i.
// Factors, each linear in the c_i for small rotations (corrections stay within ICP's bounds,
// 0.35 rad at most and a few milliradians in practice), so one sparse Cholesky solve is the
// optimum; no iterations, no initial guess:
//   - the pose source: c_i ~ N(0, source sigmas) (its absolute error, the GPS's);
//   - the walk: consecutive corrections differ by a random walk (the pose source's error drifts,
//     its relative motion over a few seconds is good): t_j = t_i + w_i x (p_j - p_i) + n_t,
//     w_j = w_i + n_w with variances walk^2 * dt;
//   - a registration to a map that stays fixed (an earlier session's): c_i = measured;
//   - a registration of sweep j to sweep i (both as assembled): C_j = C_i o T_ij, i.e.
//     t_j = t_i + w_i x (p_j - p_i) + t_T, w_j = w_i + w_T.
// A registration's covariance is ICP's (no information along the directions the geometry leaves
// free) plus a floor (ICP's own says millimetres; a sweep's distortion is centimetres). After a
// solve, registrations whose Mahalanobis residual exceeds the chi-square bound are dropped one at
// a time (worst first) and the graph solved again: a registration is right or refused.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <vector>

namespace asv_map_maintenance {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// The error model of the pose source the sweeps were assembled with (GPS-based): an absolute
/// error that drifts as a random walk. The prior of every registration and the graph's factors.
struct PoseSourceParams {
  double translation_sigma_m = 2.0;             // [m] absolute error against the map
  double rotation_sigma_rad = 0.05;             // [rad]
  double walk_translation_m_per_sqrt_s = 0.1;   // [m/sqrt(s)] drift of that error
  double walk_rotation_rad_per_sqrt_s = 0.002;  // [rad/sqrt(s)]
};

struct PoseGraphParams {
  bool enabled = false;  // off until the seeds table shows it improves the map
  PoseSourceParams source;
  double registration_floor_m = 0.05;     // [m] added to a registration's std
  double registration_floor_rad = 0.002;  // [rad]
  int sweep_neighbours = 2;               // [-] each sweep is registered to this many before it
  double outlier_chi2 = 22.46;            // [-] Mahalanobis^2 bound, 6 dof (p = 0.999)
};

/// A registration: the correction c of `node` measured (absolute, `from` < 0) or the relative
/// motion T from node `from` to `node` (C_node = C_from o T, T about p_node).
struct GraphRegistration {
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  int from = -1;
  int node = 0;
  Vector6d measured = Vector6d::Zero();        // (t [m], w [rad]) about p_node
  Matrix6d covariance = Matrix6d::Identity();  // [m^2, rad^2], floor not yet added
};

struct GraphNode {
  double stamp_s = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // p_i: base_link in map, as assembled
};

struct PoseGraphSolution {
  bool solved = false;  // false: the system was singular or non-finite (corrections all zero)
  std::vector<Vector6d, Eigen::aligned_allocator<Vector6d>> corrections;
  std::vector<bool> registration_kept;  // per registration: false = dropped as an outlier
  std::size_t dropped = 0;
};

/// Solves the graph (nodes in time order). Throws std::invalid_argument for registrations that
/// name nodes outside the graph or point back in time, and for non-finite inputs.
PoseGraphSolution solvePoseGraph(const std::vector<GraphNode>& nodes,
                                 const std::vector<GraphRegistration>& registrations,
                                 const PoseGraphParams& params);

/// The correction as a transform of the map frame (and back): about `about_m`.
Eigen::Isometry3d correctionTransform(const Vector6d& c, const Eigen::Vector3d& about_m);
Vector6d correctionVector(const Eigen::Isometry3d& T, const Eigen::Vector3d& about_m);

}  // namespace asv_map_maintenance
