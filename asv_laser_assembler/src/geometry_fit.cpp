#include "asv_laser_assembler/geometry_fit.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

namespace asv_laser_assembler {

namespace {

bool allFinite(const Points3d& points) {
  return std::all_of(points.begin(), points.end(),
                     [](const Eigen::Vector3d& p) { return p.allFinite(); });
}

// Centroid and scatter matrix; eigenvalues ascending.
void principalAxes(const Points3d& points, Eigen::Vector3d* centroid,
                   Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>* solver) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) sum += p;
  *centroid = sum / static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d d = p - *centroid;
    scatter += d * d.transpose();
  }
  solver->compute(scatter);
}

}  // namespace

LineFit fitLine(const Points3d& points) {
  LineFit fit;
  fit.num_points = points.size();
  if (points.size() < 2 || !allFinite(points)) return fit;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  principalAxes(points, &fit.centroid, &solver);
  if (solver.info() != Eigen::Success || !(solver.eigenvalues()(2) > 0.0)) return fit;
  fit.direction = solver.eigenvectors().col(2).normalized();
  if (fit.direction.z() < 0.0) fit.direction = -fit.direction;
  double sum_sq = 0.0;
  for (const Eigen::Vector3d& p : points) {
    sum_sq += (p - fit.centroid).cross(fit.direction).squaredNorm();
  }
  fit.rms_distance = std::sqrt(sum_sq / static_cast<double>(points.size()));
  fit.inclination = std::acos(std::min(1.0, std::abs(fit.direction.z())));
  fit.valid = true;
  return fit;
}

PlaneFit fitPlane(const Points3d& points) {
  PlaneFit fit;
  fit.num_points = points.size();
  if (points.size() < 3 || !allFinite(points)) return fit;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  principalAxes(points, &fit.centroid, &solver);
  if (solver.info() != Eigen::Success || !(solver.eigenvalues()(1) > 0.0)) return fit;
  fit.normal = solver.eigenvectors().col(0).normalized();
  double sum_sq = 0.0;
  for (const Eigen::Vector3d& p : points) {
    const double d = (p - fit.centroid).dot(fit.normal);
    sum_sq += d * d;
  }
  fit.rms_distance = std::sqrt(sum_sq / static_cast<double>(points.size()));
  fit.tilt_from_vertical = std::asin(std::min(1.0, std::abs(fit.normal.z())));
  fit.valid = true;
  return fit;
}

PlaneFit ransacPlane(const Points3d& points, const RansacPlaneOptions& options, Points3d* inliers) {
  PlaneFit best_fit;
  if (points.size() < 3 || options.iterations < 1 || !(options.inlier_distance > 0.0)) {
    return best_fit;
  }
  std::mt19937 rng(options.seed);
  std::uniform_int_distribution<std::size_t> pick(0, points.size() - 1);
  std::size_t best_count = 0;
  Eigen::Vector3d best_normal = Eigen::Vector3d::UnitZ(), best_point = Eigen::Vector3d::Zero();
  for (int it = 0; it < options.iterations; ++it) {
    const Eigen::Vector3d& a = points[pick(rng)];
    const Eigen::Vector3d& b = points[pick(rng)];
    const Eigen::Vector3d& c = points[pick(rng)];
    Eigen::Vector3d normal = (b - a).cross(c - a);
    const double norm = normal.norm();
    if (!(norm > 1e-9)) continue;
    normal /= norm;
    if (options.accept && !options.accept(normal, a)) continue;
    std::size_t count = 0;
    for (const Eigen::Vector3d& p : points) {
      if (std::abs((p - a).dot(normal)) <= options.inlier_distance) ++count;
    }
    if (count > best_count) {
      best_count = count;
      best_normal = normal;
      best_point = a;
    }
  }
  if (best_count < 3) return best_fit;
  Points3d support;
  support.reserve(best_count);
  for (const Eigen::Vector3d& p : points) {
    if (std::abs((p - best_point).dot(best_normal)) <= options.inlier_distance)
      support.push_back(p);
  }
  best_fit = fitPlane(support);
  if (best_fit.valid && options.refit_distance > 0.0) {
    Points3d band;
    for (const Eigen::Vector3d& p : points) {
      if (std::abs((p - best_fit.centroid).dot(best_fit.normal)) <= options.refit_distance)
        band.push_back(p);
    }
    const PlaneFit refined = fitPlane(band);
    if (refined.valid) {
      best_fit = refined;
      support = std::move(band);
    }
  }
  if (inliers != nullptr) *inliers = std::move(support);
  return best_fit;
}

}  // namespace asv_laser_assembler
