// Point-to-plane ICP of a sweep against the point map (after Pomerleau et al. 2013, the
// libpointmatcher chain: reading filters, k-d tree matcher, trimmed-distance outlier filter,
// point-to-plane minimiser, counter / differential / bound checkers).
//
// Degeneracy-aware minimisation (the "solution remapping" of Zhang, Kaess and Singh, ICRA 2016):
// each Gauss-Newton step is taken only along the eigenvectors of the normalised point-to-plane
// Hessian whose eigenvalue reaches min_hessian_eigenvalue; along the others (the along-shore
// translation when the laser sees the sloped bank and one wall) the geometry says nothing, so the
// prior is kept there instead of letting ICP slide on noise. Such a registration is accepted as
// partially constrained, with an uninformative covariance along the unconstrained directions.
//
// What the caller knows before the sweep (RegistrationPrior, e.g. the pose source's error model)
// is weighed in once ICP has converged: along each constrained direction the sweep's solution is
// worth its systematic error (the residual RMS over sqrt(eigenvalue)), the two Gaussians are
// multiplied, and the result is the posterior (mean and covariance). Along the unconstrained
// directions the prior is kept. A registration whose solution lies outside the prior's
// chi-square bound (an alias along the bank, a false lock) is refused, not averaged in.
//
// A registration that does not converge, overlaps the map too little, constrains no direction,
// leaves more directions unconstrained than max_unconstrained_directions, is inconsistent with
// the prior or corrects the initial guess by more than the bounds is rejected with the reason;
// the caller keeps its prior.
#pragma once

#include "asv_map_maintenance/params.h"
#include "asv_map_maintenance/point_map.h"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <cstddef>
#include <string>
#include <vector>

namespace asv_map_maintenance {

using Matrix6 = Eigen::Matrix<double, 6, 6>;

/// The prior of a registration: the transform the caller expects and its covariance [m^2, rad^2]
/// of a small left perturbation, ordered (x, y, z, rot_x, rot_y, rot_z) in the map frame,
/// rotations about the covariance reference point (as RegistrationResult::covariance).
struct RegistrationPrior {
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  Matrix6 covariance = Matrix6::Identity();
};

/// Moves a covariance [m^2, rad^2] of a small left perturbation (t, w) from rotations about
/// `from_m` to rotations about `to_m` (the rotation's uncertainty adds translation along the
/// lever arm).
Matrix6 rereference(const Matrix6& covariance, const Eigen::Vector3d& from_m,
                    const Eigen::Vector3d& to_m);
/// The Jacobian J of that move: covariance_to = J covariance_from J^T.
Matrix6 rereferenceJacobian(const Eigen::Vector3d& from_m, const Eigen::Vector3d& to_m);

/// [m] Floor of the systematic error that weighs ICP against the prior (a noise-free synthetic
/// sweep would otherwise carry infinite information).
constexpr double kMinSystematicErrorM = 1.0e-4;

struct RegistrationResult {
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  bool accepted = false;
  std::string reason;  // why it was rejected (empty when accepted)
  /// Rejected only because too little of the reading lies on the map (it looks at unmapped shore):
  /// the one rejection after which the sweep may still extend the map at the prior pose.
  bool unexplored = false;
  /// Transform that maps the reading (as given) onto the map: ICP's solution fused with the
  /// prior; the initial guess when rejected.
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  /// What ICP alone reached before the fusion and the checks (also when rejected).
  Eigen::Isometry3d solution = Eigen::Isometry3d::Identity();
  /// Covariance of `transform` after the fusion (same layout as `covariance`): the prior's along
  /// the unconstrained directions. What the next sweep's prior starts from.
  Matrix6 posterior_covariance = Matrix6::Identity();
  int constrained_directions = 0;     // eigenvectors at or above eigenvalue_floor
  double prior_mahalanobis_sq = 0.0;  // [-] innovation of the solution against the prior
  double prior_gate = 0.0;            // [-] its chi-square bound over constrained_directions
  /// Covariance [m^2, rad^2] of ICP's own measurement (no prior) as a small left perturbation,
  /// ordered (x, y, z, rot_x, rot_y, rot_z) in the map frame, rotations about the covariance
  /// reference point; sigma^2 * H^-1 with sigma^2 from the kept residuals (white-noise model).
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
  int iterations = 0;
  bool converged = false;
  std::size_t reading_points = 0;   // after the density filters
  std::size_t correspondences = 0;  // kept pairs of the last iteration
  double overlap_ratio = 0.0;       // [-] reading points within overlap_distance_m of the map
  double residual_rms_m = 0.0;      // [m] point-to-plane RMS of the kept pairs
  double min_eigenvalue = 0.0;      // [-] smallest eigenvalue of the normalised Hessian
  /// [-] eigenvalues of the normalised Hessian, ascending over the estimated directions (3 when
  /// only the translation is estimated, then the rest 0); rotations scaled by the RMS lever arm,
  /// so each is the mean squared component along the plane normals of a unit displacement.
  Eigen::Matrix<double, 6, 1> eigenvalues = Eigen::Matrix<double, 6, 1>::Zero();
  /// [-] eigenvalue below which a direction is unconstrained: min_hessian_eigenvalue, or the
  /// floor that the residual noise creates through the map normals, (rms / normal_support_m)^2.
  double eigenvalue_floor = 0.0;
  /// Directions (eigenvectors) below eigenvalue_floor, along which the prior was kept.
  int unconstrained_directions = 0;
  double correction_translation_m = 0.0;  // [m] displacement of the reading centroid vs prior
  double correction_rotation_rad = 0.0;   // [rad] rotation vs prior
};

/// Variance [m^2] reported along unconstrained directions, in the scaled variables (rotations
/// times the RMS lever arm): no information (a fusing estimator gives it no weight there). Also
/// used for the rotations when only the translation is estimated.
constexpr double kUnconstrainedVariance = 1.0e6;

class IcpRegistration {
 public:
  IcpRegistration(const ReadingFilterParams& filters, const IcpParams& icp);

  /// Voxel filter then random subsampling (density cap) of the registration input.
  std::vector<Eigen::Vector3f> filterReading(const std::vector<Eigen::Vector3f>& points) const;

  /// Registers `reading` (already density-filtered, or pass filter=true) onto `map` starting at
  /// `initial_guess`, weighed against `prior`. The map's search structure is used as is.
  RegistrationResult registerPoints(const std::vector<Eigen::Vector3f>& reading,
                                    const PointMap& map, const Eigen::Isometry3d& initial_guess,
                                    const RegistrationPrior& prior,
                                    const Eigen::Vector3d& covariance_reference_m,
                                    bool filter = true) const;
  /// The same with a weak prior about the initial guess: the correction bounds as one sigma.
  RegistrationResult registerPoints(const std::vector<Eigen::Vector3f>& reading,
                                    const PointMap& map, const Eigen::Isometry3d& initial_guess,
                                    const Eigen::Vector3d& covariance_reference_m,
                                    bool filter = true) const;
  RegistrationPrior boundsPrior(const Eigen::Isometry3d& transform) const;

  const IcpParams& params() const { return icp_; }

 private:
  ReadingFilterParams filters_;
  IcpParams icp_;
  /// Fuses result->solution with the prior (see the file comment): transform,
  /// posterior_covariance, constrained_directions, prior_mahalanobis_sq, prior_gate.
  void fuseWithPrior(const RegistrationPrior& prior, const Eigen::Vector3d& reference_m,
                     const Eigen::Vector3d& center, const Eigen::Matrix<double, 6, 1>& scale,
                     const Eigen::SelfAdjointEigenSolver<Matrix6>& eig,
                     RegistrationResult* result) const;
};

}  // namespace asv_map_maintenance
