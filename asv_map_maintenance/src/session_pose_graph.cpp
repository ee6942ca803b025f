#include "asv_map_maintenance/session_pose_graph.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace asv_map_maintenance {

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// One linear factor: residual = sum_k A_k c_{node_k} - z, weight W (inverse covariance).
struct Factor {
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  int nodes[2] = {-1, -1};
  Matrix6d A[2];
  Vector6d z = Vector6d::Zero();
  Matrix6d W = Matrix6d::Identity();
  int registration = -1;  // index into the registrations, -1 for prior and walk factors
};
using Factors = std::vector<Factor, Eigen::aligned_allocator<Factor>>;

// C_j = C_i o T (T about p_j): t_j - t_i - w_i x (p_j - p_i) = t_T, w_j - w_i = w_T.
Factor relativeFactor(int i, int j, const GraphNode& a, const GraphNode& b) {
  Factor f;
  f.nodes[0] = i;
  f.nodes[1] = j;
  f.A[0] = -Matrix6d::Identity();
  f.A[0].block<3, 3>(0, 3) = skew(b.position_m - a.position_m);  // -(w x d) = d x w
  f.A[1] = Matrix6d::Identity();
  return f;
}

// Inverse of an SPD covariance; false when it is not one.
bool information(const Matrix6d& covariance, Matrix6d* W) {
  if (!covariance.allFinite()) return false;
  Eigen::SelfAdjointEigenSolver<Matrix6d> eig(0.5 * (covariance + covariance.transpose()));
  if (eig.info() != Eigen::Success || !(eig.eigenvalues().minCoeff() > 0.0)) return false;
  *W = eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() *
       eig.eigenvectors().transpose();
  return true;
}

Matrix6d diagonal(double translation_var, double rotation_var) {
  Vector6d d;
  d << Eigen::Vector3d::Constant(translation_var), Eigen::Vector3d::Constant(rotation_var);
  return d.asDiagonal();
}

bool solveFactors(const Factors& factors, const std::vector<bool>& active, std::size_t nodes,
                  std::vector<Vector6d, Eigen::aligned_allocator<Vector6d>>* x) {
  const int n = static_cast<int>(6 * nodes);
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  for (std::size_t k = 0; k < factors.size(); ++k) {
    if (!active[k]) continue;
    const Factor& f = factors[k];
    for (int u = 0; u < 2; ++u) {
      if (f.nodes[u] < 0) continue;
      const Matrix6d AtW = f.A[u].transpose() * f.W;
      b.segment<6>(6 * f.nodes[u]) += AtW * f.z;
      for (int v = 0; v < 2; ++v) {
        if (f.nodes[v] < 0) continue;
        const Matrix6d block = AtW * f.A[v];
        for (int r = 0; r < 6; ++r)
          for (int c = 0; c < 6; ++c)
            triplets.emplace_back(6 * f.nodes[u] + r, 6 * f.nodes[v] + c, block(r, c));
      }
    }
  }
  Eigen::SparseMatrix<double> H(n, n);
  H.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(H);
  if (solver.info() != Eigen::Success) return false;
  const Eigen::VectorXd solution = solver.solve(b);
  if (solver.info() != Eigen::Success || !solution.allFinite()) return false;
  x->resize(nodes);
  for (std::size_t i = 0; i < nodes; ++i) (*x)[i] = solution.segment<6>(6 * i);
  return true;
}

double mahalanobis2(const Factor& f,
                    const std::vector<Vector6d, Eigen::aligned_allocator<Vector6d>>& x) {
  Vector6d r = -f.z;
  for (int u = 0; u < 2; ++u) {
    if (f.nodes[u] >= 0) r += f.A[u] * x[f.nodes[u]];
  }
  return r.dot(f.W * r);
}

}  // namespace

Eigen::Isometry3d correctionTransform(const Vector6d& c, const Eigen::Vector3d& about_m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d w = c.tail<3>();
  const double angle = w.norm();
  if (angle > 0.0) T.linear() = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
  T.translation() = about_m + c.head<3>() - T.linear() * about_m;
  return T;
}

Vector6d correctionVector(const Eigen::Isometry3d& T, const Eigen::Vector3d& about_m) {
  const Eigen::AngleAxisd aa(T.linear());
  Vector6d c;
  c.head<3>() = T * about_m - about_m;
  c.tail<3>() = aa.angle() * aa.axis();
  return c;
}

PoseGraphSolution solvePoseGraph(const std::vector<GraphNode>& nodes,
                                 const std::vector<GraphRegistration>& registrations,
                                 const PoseGraphParams& params) {
  PoseGraphSolution out;
  out.registration_kept.assign(registrations.size(), false);
  out.corrections.assign(nodes.size(), Vector6d::Zero());
  if (nodes.empty()) return out;
  Factors factors;
  const Matrix6d source_W = diagonal(1.0 / std::pow(params.source.translation_sigma_m, 2),
                                     1.0 / std::pow(params.source.rotation_sigma_rad, 2));
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (!nodes[i].position_m.allFinite() || !std::isfinite(nodes[i].stamp_s))
      throw std::invalid_argument("pose graph: node " + std::to_string(i) + " is not finite");
    Factor prior;
    prior.nodes[0] = static_cast<int>(i);
    prior.A[0] = Matrix6d::Identity();
    prior.W = source_W;
    factors.push_back(prior);
    if (i == 0) continue;
    const double dt = nodes[i].stamp_s - nodes[i - 1].stamp_s;
    if (!(dt > 0.0)) throw std::invalid_argument("pose graph: nodes not in time order");
    Factor walk =
        relativeFactor(static_cast<int>(i - 1), static_cast<int>(i), nodes[i - 1], nodes[i]);
    // A floor of a millimetre / 10 urad keeps sweeps close in time from being welded together.
    walk.W = diagonal(1.0 / (std::pow(params.source.walk_translation_m_per_sqrt_s, 2) * dt + 1e-6),
                      1.0 / (std::pow(params.source.walk_rotation_rad_per_sqrt_s, 2) * dt + 1e-10));
    factors.push_back(walk);
  }
  const Matrix6d floor = diagonal(std::pow(params.registration_floor_m, 2),
                                  std::pow(params.registration_floor_rad, 2));
  for (std::size_t k = 0; k < registrations.size(); ++k) {
    const GraphRegistration& g = registrations[k];
    const int n = static_cast<int>(nodes.size());
    if (g.node < 0 || g.node >= n || g.from >= g.node || g.from >= n)
      throw std::invalid_argument("pose graph: registration " + std::to_string(k) +
                                  " names nodes outside the graph or backwards in time");
    if (!g.measured.allFinite())
      throw std::invalid_argument("pose graph: registration " + std::to_string(k) +
                                  " is not finite");
    Factor f;
    if (g.from < 0) {
      f.nodes[0] = g.node;
      f.A[0] = Matrix6d::Identity();
    } else {
      f = relativeFactor(g.from, g.node, nodes[g.from], nodes[g.node]);
    }
    f.z = g.measured;
    f.registration = static_cast<int>(k);
    if (!information(g.covariance + floor, &f.W)) continue;  // never kept
    out.registration_kept[k] = true;
    factors.push_back(f);
  }
  std::vector<bool> active(factors.size(), true);
  for (;;) {
    if (!solveFactors(factors, active, nodes.size(), &out.corrections)) {
      out.corrections.assign(nodes.size(), Vector6d::Zero());
      return out;
    }
    int worst = -1;
    double worst_d2 = params.outlier_chi2;
    for (std::size_t k = 0; k < factors.size(); ++k) {
      if (!active[k] || factors[k].registration < 0) continue;
      const double d2 = mahalanobis2(factors[k], out.corrections);
      if (d2 > worst_d2) {
        worst_d2 = d2;
        worst = static_cast<int>(k);
      }
    }
    if (worst < 0) break;
    active[worst] = false;
    out.registration_kept[factors[worst].registration] = false;
    ++out.dropped;
  }
  out.solved = true;
  return out;
}

}  // namespace asv_map_maintenance
