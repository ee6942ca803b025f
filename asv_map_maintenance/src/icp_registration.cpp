#include "asv_map_maintenance/icp_registration.h"

#include "asv_map_maintenance/point_filters.h"
#include "parallel.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace asv_map_maintenance {

namespace {

// A reading point and its map neighbour (the neighbour's position and normal are kept per
// reading point, see registerPoints).
struct Pair {
  float distance_sq;     // [m^2] Euclidean, used by the trimmed filter
  std::int32_t reading;  // index into the reading
};

// Concatenates anything streamable (gcc 9's rvalue operator<< returns a plain ostream&).
template <typename... Args>
std::string concat(const Args&... args) {
  std::ostringstream out;
  (void)std::initializer_list<int>{(out << args, 0)...};
  return out.str();
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Sums over the kept pairs are taken in fixed blocks, each on one thread, and the blocks' sums
// are added in order: the same bits for any thread count.
constexpr std::size_t kPairSumBlock = 1024;

// The sum over blocks b of add_block(begin_b, end_b, &partial_b), from `zero`: each block
// on one thread, the blocks' partial sums added in order.
template <typename Sum, typename AddBlock>
Sum sumInBlocks(std::size_t count, int workers, const Sum& zero, const AddBlock& add_block) {
  const std::size_t blocks = (count + kPairSumBlock - 1) / kPairSumBlock;
  std::vector<Sum> partial(blocks, zero);
  parallelFor(static_cast<std::int64_t>(blocks), 1, workers,
              [&](std::int64_t first, std::int64_t last, int) {
                for (std::int64_t b = first; b < last; ++b) {
                  const std::size_t begin = static_cast<std::size_t>(b) * kPairSumBlock;
                  add_block(begin, std::min(count, begin + kPairSumBlock), &partial[b]);
                }
              });
  Sum total = zero;
  for (const Sum& block : partial) total += block;
  return total;
}

// The point-to-plane normal equations of pairs [begin, end) about `center`.
struct NormalEquations {
  double upper[6][6] = {};  // [r][c], r <= c: sum of J J^T (rotation first, then translation)
  double gradient[6] = {};  // sum of J e
  double sse = 0.0;         // [m^2] sum of squared residuals
  double spread = 0.0;      // [m^2] sum of squared lever arms about `center`

  NormalEquations& operator+=(const NormalEquations& o) {
    for (int c = 0; c < 6; ++c) {
      for (int r = 0; r <= c; ++r) upper[r][c] += o.upper[r][c];
      gradient[c] += o.gradient[c];
    }
    sse += o.sse;
    spread += o.spread;
    return *this;
  }
};

// `target_m` and `target_normal` hold each reading point's map neighbour (gathered by the
// parallel search), so the loop reads no map memory.
void accumulateBlock(const std::vector<Eigen::Vector3f>& moved,
                     const std::vector<Eigen::Vector3f>& target_m,
                     const std::vector<Eigen::Vector3f>& target_normal,
                     const std::vector<Pair>& pairs, std::size_t begin, std::size_t end,
                     const Eigen::Vector3d& center, NormalEquations* out) {
  for (std::size_t k = begin; k < end; ++k) {
    const std::int32_t i = pairs[k].reading;
    const Eigen::Vector3d p = moved[i].cast<double>();
    const Eigen::Vector3d q = target_m[i].cast<double>();
    const Eigen::Vector3d n = target_normal[i].cast<double>();
    const double e = (p - q).dot(n);
    const Eigen::Vector3d arm = p - center;
    const Eigen::Vector3d w = arm.cross(n);
    const double J[6] = {w.x(), w.y(), w.z(), n.x(), n.y(), n.z()};
    for (int c = 0; c < 6; ++c) {
      for (int r = 0; r <= c; ++r) out->upper[r][c] += J[c] * J[r];
      out->gradient[c] += J[c] * e;
    }
    out->sse += e * e;
    out->spread += arm.squaredNorm();
  }
}

// Normal equations of the point-to-plane error about `center` over the first `count` pairs;
// returns the sum of squared residuals [m^2].
double accumulate(const std::vector<Eigen::Vector3f>& moved,
                  const std::vector<Eigen::Vector3f>& target_m,
                  const std::vector<Eigen::Vector3f>& target_normal, const std::vector<Pair>& pairs,
                  std::size_t count, const Eigen::Vector3d& center, int workers,
                  Eigen::Matrix<double, 6, 6>* H, Eigen::Matrix<double, 6, 1>* g,
                  double* spread_sq) {
  const NormalEquations total = sumInBlocks(
      count, workers, NormalEquations(),
      [&](std::size_t begin, std::size_t end, NormalEquations* block) {
        accumulateBlock(moved, target_m, target_normal, pairs, begin, end, center, block);
      });
  for (int c = 0; c < 6; ++c) {
    for (int r = 0; r <= c; ++r) (*H)(r, c) = (*H)(c, r) = total.upper[r][c];
    (*g)(c) = total.gradient[c];
  }
  if (spread_sq) *spread_sq = count > 0 ? total.spread / static_cast<double>(count) : 0.0;
  return total.sse;
}

// Mean of the moved reading points of the first `count` pairs (blocks as accumulate()).
Eigen::Vector3d pairCentroid(const std::vector<Eigen::Vector3f>& moved,
                             const std::vector<Pair>& pairs, std::size_t count, int workers) {
  const Eigen::Vector3d sum =
      sumInBlocks(count, workers, Eigen::Vector3d::Zero().eval(),
                  [&](std::size_t begin, std::size_t end, Eigen::Vector3d* block) {
                    for (std::size_t k = begin; k < end; ++k)
                      *block += moved[pairs[k].reading].cast<double>();
                  });
  return sum / static_cast<double>(std::max<std::size_t>(1, count));
}

// Swaps the (translation, rotation) blocks of a 6-vector ordering.
Eigen::Matrix<double, 6, 6> swapBlocks() {
  Eigen::Matrix<double, 6, 6> s = Eigen::Matrix<double, 6, 6>::Zero();
  s.block<3, 3>(0, 3).setIdentity();
  s.block<3, 3>(3, 0).setIdentity();
  return s;
}

// (a, b) -> (b, a) of a 6-vector's 3-blocks: the pose graph's (t, w) <-> this file's (w, t).
Eigen::Matrix<double, 6, 1> swapped(const Eigen::Matrix<double, 6, 1>& v) {
  Eigen::Matrix<double, 6, 1> out;
  out << v.tail<3>(), v.head<3>();
  return out;
}

// The left perturbation (w [rad], t [m] at `center`) that takes `from` to `to`.
Eigen::Matrix<double, 6, 1> perturbation(const Eigen::Isometry3d& to, const Eigen::Isometry3d& from,
                                         const Eigen::Vector3d& center) {
  return swapped(correctionVector(to * from.inverse(), center));
}

// The transform `base` moved by the left perturbation x = (w, t at `center`).
Eigen::Isometry3d perturbed(const Eigen::Isometry3d& base, const Eigen::Matrix<double, 6, 1>& x,
                            const Eigen::Vector3d& center) {
  return correctionTransform(swapped(x), center) * base;
}

// Chi-square quantile with `dof` degrees of freedom at the one-sided normal quantile z
// (Wilson-Hilferty; within 3 % of the exact bound for z around 3).
double chiSquareBound(int dof, double z) {
  const double k = static_cast<double>(dof);
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z * std::sqrt(a), 3);
}

// A covariance of the scaled variables (rot * lever, t) about `center` as (t, w) about
// `reference_m`. A pure translation (rotation not estimated) is the same at every point: no shift.
Eigen::Matrix<double, 6, 6> fromScaled(const Eigen::Matrix<double, 6, 6>& cov_scaled,
                                       const Eigen::Matrix<double, 6, 1>& scale,
                                       const Eigen::Vector3d& center,
                                       const Eigen::Vector3d& reference_m, bool rotate) {
  const Eigen::Matrix<double, 6, 6> cov_center =
      scale.asDiagonal().inverse() * cov_scaled * scale.asDiagonal().inverse();
  const Eigen::Matrix<double, 6, 6> cov_t_w = swapBlocks() * cov_center * swapBlocks().transpose();
  return rotate ? rereference(cov_t_w, center, reference_m) : cov_t_w;
}

}  // namespace

Matrix6 rereferenceJacobian(const Eigen::Vector3d& from_m, const Eigen::Vector3d& to_m) {
  Matrix6 J = Matrix6::Identity();
  J.block<3, 3>(0, 3) = -skew(to_m - from_m);  // t_to = t_from + w x (to - from)
  return J;
}

Matrix6 rereference(const Matrix6& covariance, const Eigen::Vector3d& from_m,
                    const Eigen::Vector3d& to_m) {
  const Matrix6 J = rereferenceJacobian(from_m, to_m);
  return J * covariance * J.transpose();
}

IcpRegistration::IcpRegistration(const ReadingFilterParams& filters, const IcpParams& icp)
    : filters_(filters), icp_(icp) {}

std::vector<Eigen::Vector3f> IcpRegistration::filterReading(
    const std::vector<Eigen::Vector3f>& points) const {
  return randomSubsample(voxelFilter(points, filters_.voxel_size_m),
                         static_cast<std::size_t>(filters_.max_points), filters_.random_seed);
}

RegistrationPrior IcpRegistration::boundsPrior(const Eigen::Isometry3d& transform) const {
  // The bounds as one sigma, capped so that an unbounded config still gives a proper Gaussian.
  const double t = std::min(icp_.max_translation_correction_m, 1.0e4);
  const double r = std::min(icp_.max_rotation_correction_rad, 10.0);
  RegistrationPrior prior;
  prior.transform = transform;
  prior.covariance.setZero();
  prior.covariance.diagonal() << t * t, t * t, t * t, r * r, r * r, r * r;
  return prior;
}

RegistrationResult IcpRegistration::registerPoints(const std::vector<Eigen::Vector3f>& reading,
                                                   const PointMap& map,
                                                   const Eigen::Isometry3d& initial_guess,
                                                   const Eigen::Vector3d& covariance_reference_m,
                                                   bool filter) const {
  return registerPoints(reading, map, initial_guess, boundsPrior(initial_guess),
                        covariance_reference_m, filter);
}

RegistrationResult IcpRegistration::registerPoints(const std::vector<Eigen::Vector3f>& reading_in,
                                                   const PointMap& map,
                                                   const Eigen::Isometry3d& initial_guess,
                                                   const RegistrationPrior& prior,
                                                   const Eigen::Vector3d& covariance_reference_m,
                                                   bool filter) const {
  RegistrationResult result;
  result.transform = initial_guess;
  const std::vector<Eigen::Vector3f> reading = filter ? filterReading(reading_in) : reading_in;
  result.reading_points = reading.size();
  for (const auto& p : reading) {
    if (!p.allFinite()) {
      result.reason = "reading contains non-finite points";
      return result;
    }
  }
  if (reading.size() < static_cast<std::size_t>(icp_.min_correspondences)) {
    result.reason = "reading has " + std::to_string(reading.size()) + " points, fewer than " +
                    std::to_string(icp_.min_correspondences);
    return result;
  }
  if (map.indexedCount() == 0) {
    result.reason = "map has no indexed points";
    return result;
  }
  if (!initial_guess.matrix().allFinite()) {
    result.reason = "initial guess is not finite";
    return result;
  }
  if (!prior.transform.matrix().allFinite() || !prior.covariance.allFinite() ||
      prior.covariance.llt().info() != Eigen::Success) {
    result.reason = "prior is not finite or its covariance not positive definite";
    return result;
  }

  const KdTree& tree = map.index();
  const auto& normals = map.normals();
  // Coarse-to-fine matching: the full distance takes out the metre-level prior error, then the
  // fine one keeps pairs that cannot belong to another surface (a moved boat, foliage).
  float max_d2 =
      static_cast<float>(icp_.max_correspondence_distance_m * icp_.max_correspondence_distance_m);
  const float coarse_d2 = max_d2;
  const float fine_d2 =
      static_cast<float>(icp_.fine_correspondence_distance_m * icp_.fine_correspondence_distance_m);
  std::vector<Eigen::Vector3f> moved(reading.size());
  std::vector<Pair> pairs;
  pairs.reserve(reading.size());
  std::vector<KdTree::NearestHint> hints(reading.size());      // the previous nearest neighbours
  std::vector<float> nearest_d2(reading.size());               // [m^2] to it
  std::vector<Eigen::Vector3f> target_m(reading.size());       // [m] its position
  std::vector<Eigen::Vector3f> target_normal(reading.size());  // its normal
  const int workers = workerThreads(icp_.threads);
  Eigen::Isometry3d T = initial_guess;
  Eigen::Matrix<double, 6, 6> H;
  Eigen::Matrix<double, 6, 1> g;

  // Finds the pairs at T, trims them and returns how many are kept (sorted prefix of `pairs`).
  // Coarse stage: every stride-th reading point until the increments fall below ten times the
  // convergence thresholds, then all points. The final answer is the full-set minimum.
  std::size_t stride =
      icp_.coarse_sampling_ratio < 1.0
          ? static_cast<std::size_t>(std::max(1.0, std::round(1.0 / icp_.coarse_sampling_ratio)))
          : 1;
  const auto match = [&](std::size_t* overlapping) {
    const Eigen::Matrix3f R = T.linear().cast<float>();
    const Eigen::Vector3f t = T.translation().cast<float>();
    const float overlap_d2 = static_cast<float>(icp_.overlap_distance_m * icp_.overlap_distance_m);
    const float search_d2 = std::max(max_d2, overlap_d2);
    // The searches (most of the cost) in parallel, each point's answer in its own slot; the pairs
    // are then gathered in reading order, so any thread count gives the same pairs.
    const std::int64_t n_searched =
        static_cast<std::int64_t>((reading.size() + stride - 1) / stride);
    parallelFor(n_searched, 512, workers, [&](std::int64_t begin, std::int64_t end, int) {
      KdTree::NearestHint previous;  // the answer of the chunk's previous query
      for (std::int64_t s = begin; s < end; ++s) {
        const std::size_t i = static_cast<std::size_t>(s) * stride;
        moved[i] = R * reading[i] + t;
        // A point without an answer of its own yet (the first iteration, or skipped by the
        // coarse stage) starts from its predecessor's: reading points come in scan order, so it
        // is close. The hint only bounds the search; the answer does not depend on it.
        if (hints[i].cell < 0) hints[i] = previous;
        const int leaf = tree.nearestLeaf(moved[i], search_d2, &hints[i], &nearest_d2[i]);
        previous = hints[i];
        // The neighbour's map entries are fetched here, in parallel (they are scattered over
        // the map): the gathering below and accumulate() then read only per-reading arrays.
        if (leaf >= 0) {
          target_m[i] = tree.leafPoint(leaf);
          target_normal[i] = normals[tree.originalIndex(leaf)];
        }
      }
    });
    pairs.clear();
    std::size_t overlap = 0;
    for (std::size_t i = 0; i < reading.size(); i += stride) {
      if (hints[i].point < 0) continue;  // no map point within the search distance
      const float d2 = nearest_d2[i];
      if (d2 <= overlap_d2) ++overlap;
      if (d2 > max_d2 || !target_normal[i].allFinite()) continue;
      pairs.push_back(Pair{d2, static_cast<std::int32_t>(i)});
    }
    if (overlapping) *overlapping = overlap;
    const std::size_t keep = static_cast<std::size_t>(
        std::ceil(icp_.trim_keep_ratio * static_cast<double>(pairs.size())));
    if (keep < pairs.size()) {
      std::nth_element(pairs.begin(), pairs.begin() + keep, pairs.end(),
                       [](const Pair& a, const Pair& b) { return a.distance_sq < b.distance_sq; });
    }
    return std::min(keep, pairs.size());
  };
  const auto keptCentroid = [&](std::size_t kept) {
    return pairCentroid(moved, pairs, kept, workers);
  };

  // Normalised system and its eigen-decomposition (rotations scaled by the RMS lever arm about
  // `center`, so that all six variables are displacements [m] and the Hessian is per pair). With
  // estimate_rotation false only the translation block is kept: the rotation directions then have
  // eigenvalue 0, get no step and are not counted as unconstrained geometry.
  const bool rotate = icp_.estimate_rotation;
  const int fixed_directions = rotate ? 0 : 3;
  Eigen::Matrix<double, 6, 1> scale;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig;
  const double min_eig = icp_.min_hessian_eigenvalue;
  // Surface noise sigma (the residual RMS) tilts a PCA normal fitted over neighbours spread over
  // normal_support_m by ~sigma / support, which alone gives in-plane eigenvalues of about its
  // square: a direction below that floor is not constrained by geometry, only by noise.
  const auto noiseFloor = [&](double residual_rms_m) {
    const double tilt = residual_rms_m / icp_.normal_support_m;
    return std::max(min_eig, tilt * tilt);
  };
  const auto normalise = [&](std::size_t kept, double spread_sq) {
    const double lever = std::sqrt(std::max(spread_sq, 1e-12));
    scale << lever, lever, lever, 1, 1, 1;
    Eigen::Matrix<double, 6, 6> H_norm =
        (scale.asDiagonal().inverse() * H * scale.asDiagonal().inverse()) /
        static_cast<double>(std::max<std::size_t>(1, kept));
    if (!rotate) {
      const Eigen::Matrix3d H_tt = H_norm.bottomRightCorner<3, 3>();
      H_norm.setZero();
      H_norm.bottomRightCorner<3, 3>() = H_tt;
    }
    eig.compute(H_norm);
  };

  for (int it = 0; it < icp_.max_iterations; ++it) {
    const std::size_t kept = match(nullptr);
    result.iterations = it + 1;
    if (kept < static_cast<std::size_t>(icp_.min_correspondences)) {
      result.unexplored = true;
      result.reason = "too little overlap: " + std::to_string(kept) + " correspondences within " +
                      std::to_string(icp_.max_correspondence_distance_m) + " m at iteration " +
                      std::to_string(it + 1);
      return result;
    }
    const Eigen::Vector3d center = keptCentroid(kept);
    double spread_sq = 0.0;
    const double sse = accumulate(moved, target_m, target_normal, pairs, kept, center, workers, &H,
                                  &g, &spread_sq);
    normalise(kept, spread_sq);
    // Gauss-Newton step restricted to the eigenvectors the geometry constrains: y = D x,
    // H_n y = -D^-1 g / N. What the prior knows is weighed in once ICP has converged
    // (fuseWithPrior), so the iteration itself is plain ICP on the constrained subspace.
    const Eigen::Matrix<double, 6, 1> g_norm =
        scale.asDiagonal().inverse() * g / static_cast<double>(kept);
    double explained = 0.0;  // [m^2] per pair, predicted decrease of the mean squared residual
    for (int i = 0; i < 6; ++i) {
      const double lambda = eig.eigenvalues()(i);
      if (lambda >= min_eig && lambda > 0.0) {
        explained += std::pow(eig.eigenvectors().col(i).dot(g_norm), 2) / lambda;
      }
    }
    const double residual_rms =
        std::sqrt(std::max(0.0, sse / static_cast<double>(kept) - explained));
    // While the prior error is being taken out the residual measures it, not the noise: the
    // floor applies from the fine stage on.
    const bool fine_stage = fine_d2 < coarse_d2 && max_d2 <= fine_d2;
    const double step_min_eig = fine_stage ? noiseFloor(residual_rms) : min_eig;
    Eigen::Matrix<double, 6, 1> y = Eigen::Matrix<double, 6, 1>::Zero();
    double step_in_sigmas = 0.0;  // largest step along a direction over the sweep's error there
    for (int i = 0; i < 6; ++i) {
      const double lambda = eig.eigenvalues()(i);
      if (!(lambda >= step_min_eig) || lambda <= 0.0) continue;
      const Eigen::Matrix<double, 6, 1> v = eig.eigenvectors().col(i);
      y -= v * (v.dot(g_norm) / lambda);
      const double sigma = std::max(residual_rms, kMinSystematicErrorM) / std::sqrt(lambda);
      step_in_sigmas = std::max(step_in_sigmas, std::abs(v.dot(g_norm) / lambda) / sigma);
    }
    const Eigen::Matrix<double, 6, 1> x = scale.asDiagonal().inverse() * y;
    if (!x.allFinite()) {
      result.reason = "point-to-plane system is singular (degenerate geometry)";
      return result;
    }
    T = perturbed(T, x, center);
    const Eigen::Vector3d dt = x.tail<3>();
    const double angle = x.head<3>().norm();
    const double coarse = stride > 1 ? 10.0 : 1.0;
    // A stage also ends when the steps are a small fraction of what the sweep can claim: a
    // creep along a weak direction as the pairs change, or a trimmed pair set flipping between
    // two neighbouring solutions (a limit cycle), would otherwise never meet the thresholds.
    if ((dt.norm() < coarse * icp_.min_translation_increment_m &&
         angle < coarse * icp_.min_rotation_increment_rad) ||
        step_in_sigmas < icp_.min_increment_sigma_fraction) {
      if (stride > 1) {
        stride = 1;
        continue;
      }
      if (max_d2 > fine_d2) {
        max_d2 = fine_d2;
        continue;
      }
      result.converged = true;
      break;
    }
  }
  stride = 1;
  result.transform = T;
  result.solution = T;

  // Final evaluation at the converged transform: overlap, residuals, Hessian.
  std::size_t overlapping = 0;
  const std::size_t kept = match(&overlapping);
  result.correspondences = kept;
  result.overlap_ratio = static_cast<double>(overlapping) / static_cast<double>(reading.size());
  const Eigen::Vector3d center = keptCentroid(kept);
  double spread_sq = 0.0;
  const double sse = kept > 0 ? accumulate(moved, target_m, target_normal, pairs, kept, center,
                                           workers, &H, &g, &spread_sq)
                              : 0;
  result.residual_rms_m = kept > 0 ? std::sqrt(sse / static_cast<double>(kept)) : 0.0;
  normalise(kept, spread_sq);
  // Ascending over the estimated directions (translation-only: the three translation ones first).
  result.eigenvalues.setZero();
  result.eigenvalues.head(6 - fixed_directions) = eig.eigenvalues().tail(6 - fixed_directions);
  result.min_eigenvalue = result.eigenvalues(0);
  result.eigenvalue_floor = noiseFloor(result.residual_rms_m);
  std::ostringstream weak;  // the unconstrained directions, for the log
  for (int i = fixed_directions; i < 6; ++i) {
    if (eig.eigenvalues()(i) >= result.eigenvalue_floor) continue;
    ++result.unconstrained_directions;
    weak << (result.unconstrained_directions > 1 ? ", " : "") << "("
         << eig.eigenvectors().col(i).transpose() << ") eigenvalue " << eig.eigenvalues()(i);
  }

  fuseWithPrior(prior, covariance_reference_m, center, scale, eig, &result);
  T = result.transform;

  // Correction relative to the initial guess, measured at the reading centroid.
  Eigen::Vector3d reading_centroid = Eigen::Vector3d::Zero();
  for (const auto& p : reading) reading_centroid += p.cast<double>();
  reading_centroid /= static_cast<double>(reading.size());
  result.correction_translation_m =
      (T * reading_centroid - initial_guess * reading_centroid).norm();
  result.correction_rotation_rad =
      Eigen::AngleAxisd(T.linear() * initial_guess.linear().transpose()).angle();

  // Covariance: sigma^2 H^-1 on the constrained eigenvectors, no information on the others;
  // then [omega, t] about `center` -> [t, omega] about the reference point.
  if (kept > 6) {
    const double sigma2 = sse / static_cast<double>(kept - 6);
    Eigen::Matrix<double, 6, 6> cov_scaled = Eigen::Matrix<double, 6, 6>::Zero();
    for (int i = 0; i < 6; ++i) {
      const double lambda = eig.eigenvalues()(i);
      const double variance = lambda >= result.eigenvalue_floor && lambda > 0.0
                                  ? sigma2 / (lambda * static_cast<double>(kept))
                                  : kUnconstrainedVariance;
      cov_scaled += variance * eig.eigenvectors().col(i) * eig.eigenvectors().col(i).transpose();
    }
    result.covariance = fromScaled(cov_scaled, scale, center, covariance_reference_m, rotate);
  }

  // Every failed check is named (a sweep that slid off a small overlap is also unconverged).
  std::vector<std::string> failed;
  if (!result.converged) {
    failed.push_back(concat("did not converge within ", icp_.max_iterations, " iterations"));
  }
  if (result.overlap_ratio < icp_.min_overlap_ratio) {
    failed.push_back(concat("too little overlap: ", result.overlap_ratio, " of the reading within ",
                            icp_.overlap_distance_m, " m of the map (minimum ",
                            icp_.min_overlap_ratio, ")"));
  }
  if (kept < static_cast<std::size_t>(icp_.min_correspondences)) {
    failed.push_back(concat("too little overlap: ", kept, " correspondences"));
  }
  if (result.unconstrained_directions > icp_.max_unconstrained_directions) {
    failed.push_back(concat("degenerate geometry: ", result.unconstrained_directions,
                            " directions with a normalised Hessian eigenvalue below ",
                            result.eigenvalue_floor, " (at most ",
                            icp_.max_unconstrained_directions,
                            " allowed; directions in [rot*lever, ", "trans]: ", weak.str(), ")"));
  }
  if (result.constrained_directions == 0) {
    failed.push_back(concat("degenerate geometry: no direction constrained (every normalised ",
                            "Hessian eigenvalue below ", result.eigenvalue_floor, ")"));
  } else if (result.prior_mahalanobis_sq > result.prior_gate) {
    failed.push_back(concat("inconsistent with the prior: the sweep's solution lies ",
                            std::sqrt(result.prior_mahalanobis_sq), " sigma from it over ",
                            result.constrained_directions, " constrained directions (bound ",
                            std::sqrt(result.prior_gate), ")"));
  }
  if (result.correction_translation_m > icp_.max_translation_correction_m) {
    failed.push_back(concat("correction of ", result.correction_translation_m,
                            " m exceeds the bound of ", icp_.max_translation_correction_m, " m"));
  }
  if (result.correction_rotation_rad > icp_.max_rotation_correction_rad) {
    failed.push_back(concat("correction of ", result.correction_rotation_rad,
                            " rad exceeds the bound of ", icp_.max_rotation_correction_rad,
                            " rad"));
  }
  if (!result.covariance.allFinite()) failed.push_back(concat("covariance is not finite"));
  std::ostringstream why;
  bool only_overlap = !failed.empty();
  for (std::size_t i = 0; i < failed.size(); ++i) {
    why << (i ? "; " : "") << failed[i];
    only_overlap = only_overlap && failed[i].rfind("too little overlap", 0) == 0;
  }
  result.unexplored = only_overlap;
  result.reason = why.str();
  result.accepted = result.reason.empty();
  if (!result.accepted) result.transform = initial_guess;
  return result;
}

void IcpRegistration::fuseWithPrior(const RegistrationPrior& prior,
                                    const Eigen::Vector3d& reference_m,
                                    const Eigen::Vector3d& center,
                                    const Eigen::Matrix<double, 6, 1>& scale,
                                    const Eigen::SelfAdjointEigenSolver<Matrix6>& eig,
                                    RegistrationResult* result) const {
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  // ICP's information in the scaled variables: along each constrained eigenvector the sweep's
  // systematic error (the residual RMS; a sweep's distortion is correlated, it does not average
  // down over its pairs) moves the solution by rms / sqrt(lambda - floor) [m]. The floor is the
  // part of the eigenvalue that noisy normals create without geometry behind it, so a direction
  // just above it (the slope of a bank, its gentle curvature) is worth little against the prior.
  const double rms = std::max(result->residual_rms_m, kMinSystematicErrorM);
  Matrix6 icp_information = Matrix6::Zero();
  for (int i = 0; i < 6; ++i) {
    const double lambda = eig.eigenvalues()(i);
    if (!(lambda >= result->eigenvalue_floor) || lambda <= 0.0) continue;
    const double geometric = lambda - result->eigenvalue_floor;
    icp_information += (geometric / (rms * rms)) * eig.eigenvectors().col(i) *
                       eig.eigenvectors().col(i).transpose();
    ++result->constrained_directions;
  }
  // The prior in the same variables: (t, w) about the reference -> (w * lever, t) about center.
  const Matrix6 prior_center =
      swapBlocks() * rereference(prior.covariance, reference_m, center) * swapBlocks().transpose();
  const Matrix6 prior_scaled = scale.asDiagonal() * prior_center * scale.asDiagonal();
  const Matrix6 prior_information = prior_scaled.ldlt().solve(Matrix6::Identity());
  const Vector6 x_icp = perturbation(result->solution, prior.transform, center);
  const Vector6 y_icp = scale.asDiagonal() * x_icp;
  // Product of the two Gaussians (the prior's mean is 0): posterior mean and information; the
  // minimum of the joint cost is the innovation's Mahalanobis^2, y^T (R + P)^-1 y.
  const Matrix6 information = icp_information + prior_information;
  const Eigen::LDLT<Matrix6> posterior(information);
  const Vector6 b = icp_information * y_icp;
  const Vector6 y_post = posterior.solve(b);
  result->prior_mahalanobis_sq = std::max(0.0, y_icp.dot(b) - b.dot(y_post));
  result->prior_gate = result->constrained_directions > 0
                           ? chiSquareBound(result->constrained_directions, icp_.prior_gate_z)
                           : 0.0;
  result->transform = perturbed(prior.transform, scale.asDiagonal().inverse() * y_post, center);
  result->posterior_covariance = fromScaled(posterior.solve(Matrix6::Identity()), scale, center,
                                            reference_m, icp_.estimate_rotation);
  if (!result->transform.matrix().allFinite() || !result->posterior_covariance.allFinite()) {
    result->transform = result->solution;
    result->posterior_covariance.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
}

}  // namespace asv_map_maintenance
