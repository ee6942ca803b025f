#include "asv_map_anchoring/anchor_smoother.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "asv_map_anchoring/gauss_markov.h"

namespace asv_map_anchoring {

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// ---- Factors (linear; automatic differentiation keeps them short and exact).

// GPS fix z at time t attached to state k: p_k + (o(t) - o(t_k)) + g_k = z.
struct GpsFactor {
  Vec3 target;   // [m] z - (o(t) - o(t_k))
  Vec3 inv_std;  // [1/m]
  template <typename T>
  bool operator()(const T* p, const T* g, T* r) const {
    for (int i = 0; i < 3; ++i) r[i] = (p[i] + g[i] - T(target[i])) * T(inv_std[i]);
    return true;
  }
};

// Relative motion of the estimator between consecutive states.
struct OdometryFactor {
  Vec3 delta;  // [m] o(t_{k+1}) - o(t_k)
  Vec3 inv_std;
  template <typename T>
  bool operator()(const T* p0, const T* p1, T* r) const {
    for (int i = 0; i < 3; ++i) r[i] = (p1[i] - p0[i] - T(delta[i])) * T(inv_std[i]);
    return true;
  }
};

// Exact discretisation of the Gauss-Markov offset: g_{k+1} = phi g_k + w.
struct GaussMarkovFactor {
  double phi;
  Vec3 inv_sqrt_q;  // [1/m] 1 / sqrt(sigma^2 (1 - phi^2)) per axis
  template <typename T>
  bool operator()(const T* g0, const T* g1, T* r) const {
    for (int i = 0; i < 3; ++i) r[i] = (g1[i] - T(phi) * g0[i]) * T(inv_sqrt_q[i]);
    return true;
  }
};

// Gaussian prior x ~ N(mean, Sigma) with W = L^-1, Sigma = L L^T.
struct PriorFactor {
  Vec3 mean;
  Mat3 whitening;
  template <typename T>
  bool operator()(const T* x, T* r) const {
    for (int i = 0; i < 3; ++i) {
      r[i] = T(0);
      for (int j = 0; j < 3; ++j) r[i] += T(whitening(i, j)) * (x[j] - T(mean[j]));
    }
    return true;
  }
};

// Registration r (map coordinates) at time t attached to state k: p_k + (o(t) - o(t_k)) + a = r.
struct RegistrationFactor {
  Vec3 target;  // [m] r - (o(t) - o(t_k))
  Mat3 whitening;
  template <typename T>
  bool operator()(const T* p, const T* a, T* r) const {
    T e[3];
    for (int i = 0; i < 3; ++i) e[i] = p[i] + a[i] - T(target[i]);
    for (int i = 0; i < 3; ++i) {
      r[i] = T(0);
      for (int j = 0; j < 3; ++j) r[i] += T(whitening(i, j)) * e[j];
    }
    return true;
  }
};

// The map started in this session inherits the offset of its first sweep: a = g_k + noise.
struct MapStartFactor {
  Vec3 inv_std;  // [1/m]
  template <typename T>
  bool operator()(const T* a, const T* g, T* r) const {
    for (int i = 0; i < 3; ++i) r[i] = (a[i] - g[i]) * T(inv_std[i]);
    return true;
  }
};

bool finite(const Vec3& v) {
  return v.allFinite();
}

// W with W Sigma W^T = I, or false when Sigma is not a finite symmetric positive-definite matrix.
bool whiteningOf(const Mat3& covariance, Mat3* whitening) {
  if (!covariance.allFinite()) return false;
  if ((covariance - covariance.transpose()).cwiseAbs().maxCoeff() >
      1e-9 * std::max(1.0, covariance.cwiseAbs().maxCoeff()))
    return false;
  Eigen::LLT<Mat3> llt(covariance);
  if (llt.info() != Eigen::Success) return false;
  const Mat3 l = llt.matrixL();
  if (l.diagonal().minCoeff() <= 0.0) return false;
  *whitening = l.triangularView<Eigen::Lower>().solve(Mat3::Identity());
  return true;
}

// Eigenvalues raised to at least min_std^2 (the floor applies along every direction).
Mat3 flooredCovariance(const Mat3& covariance, double min_std_m) {
  Eigen::SelfAdjointEigenSolver<Mat3> es(covariance);
  const Vec3 eig = es.eigenvalues().cwiseMax(min_std_m * min_std_m);
  return es.eigenvectors() * eig.asDiagonal() * es.eigenvectors().transpose();
}

class EstimatorTrack {
 public:
  explicit EstimatorTrack(const std::vector<TimedPosition>& samples) : s_(samples) {}
  double front() const { return s_.front().t; }
  double back() const { return s_.back().t; }
  bool covers(double t) const { return t >= front() && t <= back(); }
  Vec3 at(double t) const {
    auto hi = std::upper_bound(s_.begin(), s_.end(), t,
                               [](double v, const TimedPosition& s) { return v < s.t; });
    if (hi == s_.begin()) return s_.front().position;
    if (hi == s_.end()) return s_.back().position;
    auto lo = hi - 1;
    const double w = (t - lo->t) / (hi->t - lo->t);
    return (1.0 - w) * lo->position + w * hi->position;
  }

 private:
  const std::vector<TimedPosition>& s_;
};

void checkEstimator(const std::vector<TimedPosition>& est, double max_gap_s) {
  if (est.size() < 2)
    throw InputError("estimator trajectory: needs at least two samples, got " +
                     std::to_string(est.size()));
  for (std::size_t i = 0; i < est.size(); ++i) {
    if (!std::isfinite(est[i].t) || !finite(est[i].position))
      throw InputError("estimator trajectory: non-finite sample at index " + std::to_string(i));
    if (i > 0 && !(est[i].t > est[i - 1].t))
      throw InputError("estimator trajectory: stamps not strictly increasing at index " +
                       std::to_string(i) + " (t = " + std::to_string(est[i].t) + " s)");
    if (i > 0 && est[i].t - est[i - 1].t > max_gap_s)
      throw InputError("estimator trajectory: gap of " + std::to_string(est[i].t - est[i - 1].t) +
                       " s at t = " + std::to_string(est[i - 1].t) +
                       " s exceeds odometry max_gap_s = " + std::to_string(max_gap_s) +
                       " s; split the session there");
  }
}

template <typename Factor>
struct Placed {
  Factor factor;
  const double* x0;
  const double* x1;  // nullptr for unary factors
};

template <typename Factor>
void accumulate(const std::vector<Placed<Factor>>& placed, const std::vector<Vec3>& inv_scale_m,
                ResidualStats* stats, double robust_threshold, int* beyond_threshold) {
  double sum_sq = 0.0, sum_sq_m = 0.0;
  stats->count = static_cast<int>(placed.size());
  for (std::size_t i = 0; i < placed.size(); ++i) {
    double r[3];
    placed[i].factor(placed[i].x0, placed[i].x1, r);
    const Vec3 rw(r[0], r[1], r[2]);
    sum_sq += rw.squaredNorm();
    sum_sq_m += rw.cwiseQuotient(inv_scale_m[i]).squaredNorm();
    stats->max_whitened = std::max(stats->max_whitened, rw.norm());
    if (beyond_threshold && rw.norm() > robust_threshold) ++*beyond_threshold;
  }
  if (!placed.empty()) {
    stats->rms_whitened = std::sqrt(sum_sq / (3.0 * placed.size()));
    stats->rms_m = std::sqrt(sum_sq_m / placed.size());
  }
}

}  // namespace

SmootherResult smoothSession(const SessionInput& in, const SmootherParams& prm) {
  validate(prm);
  checkEstimator(in.estimator, prm.odometry_max_gap_s);
  const EstimatorTrack track(in.estimator);
  const double dt = prm.grid_step_s;
  const double t0 = track.front();
  const int n = static_cast<int>(std::floor((track.back() - t0) / dt)) + 1;
  if (n < 2)
    throw InputError("estimator trajectory spans " + std::to_string(track.back() - t0) +
                     " s, less than one grid step of " + std::to_string(dt) + " s");
  auto gridTime = [&](int k) { return t0 + k * dt; };
  auto nearestState = [&](double t) {
    return std::min(n - 1, std::max(0, static_cast<int>(std::lround((t - t0) / dt))));
  };
  const double t_last_state = gridTime(n - 1);
  auto inSession = [&](double t) { return track.covers(t) && t <= t_last_state + 0.5 * dt; };

  SmootherResult result;
  result.states.resize(n);
  std::vector<Vec3> grid_odometry(n);
  for (int k = 0; k < n; ++k) {
    result.states[k].t = gridTime(k);
    grid_odometry[k] = track.at(gridTime(k));
  }

  // ---- Measurements (rejected ones are counted, never used).
  struct AttachedFix {
    int k;
    Vec3 target;
  };
  std::vector<AttachedFix> fixes;
  double last_t = -std::numeric_limits<double>::infinity();
  for (const TimedPosition& z : in.gps) {
    if (!std::isfinite(z.t) || !finite(z.position)) {
      ++result.input.gps_rejected_non_finite;
      continue;
    }
    if (!(z.t > last_t)) {
      ++result.input.gps_rejected_order;
      continue;
    }
    last_t = z.t;
    if (!inSession(z.t)) {
      ++result.input.gps_rejected_outside_session;
      continue;
    }
    const int k = nearestState(z.t);
    fixes.push_back({k, z.position - (track.at(z.t) - grid_odometry[k])});
    ++result.states[k].gps_fixes;
  }
  result.input.gps_used = static_cast<int>(fixes.size());
  if (fixes.empty())
    throw InputError("no usable GPS fix inside the estimator's time span [" + std::to_string(t0) +
                     ", " + std::to_string(track.back()) + "] s");

  struct AttachedRegistration {
    int k;
    Vec3 target;
    Mat3 whitening;
  };
  std::vector<AttachedRegistration> registrations;
  last_t = -std::numeric_limits<double>::infinity();
  for (const Registration& r : in.registrations) {
    if (!std::isfinite(r.t) || !finite(r.position_map)) {
      ++result.input.registrations_rejected_non_finite;
      continue;
    }
    Mat3 whitening;
    if (!whiteningOf(r.covariance, &whitening)) {
      ++result.input.registrations_rejected_covariance;
      continue;
    }
    if (!(r.t > last_t)) {
      ++result.input.registrations_rejected_order;
      continue;
    }
    last_t = r.t;
    if (!inSession(r.t)) {
      ++result.input.registrations_rejected_outside_session;
      continue;
    }
    whiteningOf(flooredCovariance(r.covariance, prm.registration_min_std_m), &whitening);
    const int k = nearestState(r.t);
    registrations.push_back({k, r.position_map - (track.at(r.t) - grid_odometry[k]), whitening});
    ++result.states[k].registrations;
  }
  result.input.registrations_used = static_cast<int>(registrations.size());
  result.anchor_observed = !registrations.empty();

  Vec3 anchor_prior_mean = Vec3::Zero();
  Mat3 anchor_prior_cov = Vec3(prm.offset_horizontal_std_m * prm.offset_horizontal_std_m,
                               prm.offset_horizontal_std_m * prm.offset_horizontal_std_m,
                               prm.offset_vertical_std_m * prm.offset_vertical_std_m)
                              .asDiagonal();
  if (in.anchor_prior.available) {
    anchor_prior_mean = in.anchor_prior.mean;
    anchor_prior_cov = in.anchor_prior.covariance;
  }
  Mat3 anchor_whitening;
  if (!finite(anchor_prior_mean) || !whiteningOf(anchor_prior_cov, &anchor_whitening))
    throw InputError(
        "anchor prior: mean must be finite and covariance symmetric positive definite");
  const bool map_started_here = !std::isnan(in.map_start_time_s);
  int map_start_state = -1;
  if (map_started_here) {
    if (in.anchor_prior.available)
      throw InputError(
          "map_start_time_s given together with an anchor prior: a session that started the map "
          "has no earlier anchor");
    if (!std::isfinite(in.map_start_time_s) || !inSession(in.map_start_time_s))
      throw InputError("map_start_time_s = " + std::to_string(in.map_start_time_s) +
                       " s is outside the session [" + std::to_string(t0) + ", " +
                       std::to_string(track.back()) + "] s");
    map_start_state = nearestState(in.map_start_time_s);
  }

  // ---- Unknowns, initialised at the estimator's motion shifted onto the mean GPS fix.
  std::vector<double> p(3 * n), g(3 * n, 0.0);
  double anchor[3] = {anchor_prior_mean.x(), anchor_prior_mean.y(), anchor_prior_mean.z()};
  Vec3 shift = Vec3::Zero();
  for (const AttachedFix& f : fixes) shift += f.target - grid_odometry[f.k];
  shift /= static_cast<double>(fixes.size());
  for (int k = 0; k < n; ++k) {
    Eigen::Map<Vec3> pk(&p[3 * k]);
    pk = grid_odometry[k] + shift;
  }

  const Vec3 gps_inv_std(1.0 / prm.gps_white_horizontal_std_m, 1.0 / prm.gps_white_horizontal_std_m,
                         1.0 / prm.gps_white_vertical_std_m);
  const Vec3 odo_inv_std(1.0 / prm.odometry_horizontal_std_per_step_m,
                         1.0 / prm.odometry_horizontal_std_per_step_m,
                         1.0 / prm.odometry_vertical_std_per_step_m);
  const GaussMarkovStep gm_h =
      gaussMarkovStep(dt, prm.offset_time_constant_s, prm.offset_horizontal_std_m);
  const GaussMarkovStep gm_v =
      gaussMarkovStep(dt, prm.offset_time_constant_s, prm.offset_vertical_std_m);
  const Vec3 gm_inv_sqrt_q(1.0 / std::sqrt(gm_h.process_variance),
                           1.0 / std::sqrt(gm_h.process_variance),
                           1.0 / std::sqrt(gm_v.process_variance));
  const Vec3 offset_std(prm.offset_horizontal_std_m, prm.offset_horizontal_std_m,
                        prm.offset_vertical_std_m);

  // Two passes: the convex Huber solve, then the same without the fixes whose residual at that
  // solution is beyond the outlier gate (multipath bursts pull even a Huber loss by its
  // threshold per fix). The second pass starts from the first's solution.
  std::vector<char> fix_used(fixes.size(), 1);
  std::unique_ptr<ceres::Problem> problem;
  std::vector<Placed<GpsFactor>> gps_placed;
  std::vector<Placed<OdometryFactor>> odo_placed;
  std::vector<Placed<GaussMarkovFactor>> gm_placed;
  std::vector<Placed<RegistrationFactor>> reg_placed;
  for (int pass = 0; pass < 2; ++pass) {
    problem.reset(new ceres::Problem);
    gps_placed.clear();
    odo_placed.clear();
    gm_placed.clear();
    reg_placed.clear();
    for (std::size_t i = 0; i < fixes.size(); ++i) {
      if (!fix_used[i]) continue;
      GpsFactor factor{fixes[i].target, gps_inv_std};
      double* pk = &p[3 * fixes[i].k];
      double* gk = &g[3 * fixes[i].k];
      problem->AddResidualBlock(
          new ceres::AutoDiffCostFunction<GpsFactor, 3, 3, 3>(new GpsFactor(factor)),
          new ceres::HuberLoss(prm.gps_robust_loss_scale), pk, gk);
      gps_placed.push_back({factor, pk, gk});
    }
    for (int k = 0; k + 1 < n; ++k) {
      OdometryFactor odo{grid_odometry[k + 1] - grid_odometry[k], odo_inv_std};
      problem->AddResidualBlock(
          new ceres::AutoDiffCostFunction<OdometryFactor, 3, 3, 3>(new OdometryFactor(odo)),
          nullptr, &p[3 * k], &p[3 * k + 3]);
      odo_placed.push_back({odo, &p[3 * k], &p[3 * k + 3]});
      GaussMarkovFactor gm{gm_h.phi, gm_inv_sqrt_q};
      problem->AddResidualBlock(
          new ceres::AutoDiffCostFunction<GaussMarkovFactor, 3, 3, 3>(new GaussMarkovFactor(gm)),
          nullptr, &g[3 * k], &g[3 * k + 3]);
      gm_placed.push_back({gm, &g[3 * k], &g[3 * k + 3]});
    }
    // Stationary prior on the first offset: the session starts with a receiver already offset.
    const PriorFactor g0_prior{Vec3::Zero(), offset_std.cwiseInverse().asDiagonal()};
    problem->AddResidualBlock(
        new ceres::AutoDiffCostFunction<PriorFactor, 3, 3>(new PriorFactor(g0_prior)), nullptr,
        &g[0]);
    if (map_started_here) {
      problem->AddResidualBlock(new ceres::AutoDiffCostFunction<MapStartFactor, 3, 3, 3>(
                                    new MapStartFactor{Vec3::Constant(1.0 / prm.map_start_std_m)}),
                                nullptr, anchor, &g[3 * map_start_state]);
    } else {
      problem->AddResidualBlock(new ceres::AutoDiffCostFunction<PriorFactor, 3, 3>(
                                    new PriorFactor{anchor_prior_mean, anchor_whitening}),
                                nullptr, anchor);
    }
    for (const AttachedRegistration& r : registrations) {
      RegistrationFactor factor{r.target, r.whitening};
      double* pk = &p[3 * r.k];
      problem->AddResidualBlock(new ceres::AutoDiffCostFunction<RegistrationFactor, 3, 3, 3>(
                                    new RegistrationFactor(factor)),
                                nullptr, pk, anchor);
      reg_placed.push_back({factor, pk, anchor});
    }

    ceres::Solver::Options options;
    options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    if (options.sparse_linear_algebra_library_type == ceres::NO_SPARSE)
      options.linear_solver_type = ceres::DENSE_QR;  // a Ceres built without sparse support
    options.max_num_iterations = prm.solver_max_iterations;
    options.function_tolerance = 1e-12;
    options.gradient_tolerance = 1e-12;
    options.parameter_tolerance = 1e-12;
    options.num_threads = 1;
    options.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(options, problem.get(), &summary);
    result.solver_iterations += static_cast<int>(summary.iterations.size());
    result.converged = summary.termination_type == ceres::CONVERGENCE;
    result.solver_report = summary.BriefReport();
    if (!summary.IsSolutionUsable())
      throw std::runtime_error("anchor smoother: Ceres found no usable solution: " +
                               summary.BriefReport());
    if (pass == 1) break;
    int gated = 0;
    for (std::size_t i = 0; i < fixes.size(); ++i) {
      double r[3];
      gps_placed[i].factor(gps_placed[i].x0, gps_placed[i].x1, r);
      if (Vec3(r[0], r[1], r[2]).norm() > prm.gps_outlier_gate) {
        fix_used[i] = 0;
        --result.states[fixes[i].k].gps_fixes;
        ++gated;
      }
    }
    result.input.gps_rejected_outlier = gated;
    result.input.gps_used -= gated;
    if (gated == 0) break;
  }

  // ---- Marginal covariances of a, every p_k and g_k.
  ceres::Covariance::Options cov_options;
  cov_options.num_threads = 1;
  ceres::Covariance covariance(cov_options);
  std::vector<std::pair<const double*, const double*>> blocks;
  blocks.reserve(2 * n + 1);
  blocks.emplace_back(anchor, anchor);
  for (int k = 0; k < n; ++k) {
    blocks.emplace_back(&p[3 * k], &p[3 * k]);
    blocks.emplace_back(&g[3 * k], &g[3 * k]);
  }
  if (!covariance.Compute(blocks, problem.get()))
    throw std::runtime_error(
        "anchor smoother: Ceres could not compute the covariance (rank-deficient problem)");
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> block;
  covariance.GetCovarianceBlock(anchor, anchor, block.data());
  result.anchor = Vec3(anchor[0], anchor[1], anchor[2]);
  result.anchor_covariance = 0.5 * (block + block.transpose());
  for (int k = 0; k < n; ++k) {
    GridState& s = result.states[k];
    s.position = Eigen::Map<const Vec3>(&p[3 * k]);
    s.offset = Eigen::Map<const Vec3>(&g[3 * k]);
    covariance.GetCovarianceBlock(&p[3 * k], &p[3 * k], block.data());
    s.position_std = block.diagonal().cwiseMax(0.0).cwiseSqrt();
    covariance.GetCovarianceBlock(&g[3 * k], &g[3 * k], block.data());
    s.offset_std = block.diagonal().cwiseMax(0.0).cwiseSqrt();
  }

  // ---- Residual statistics at the solution.
  std::vector<Vec3> scale(gps_placed.size(), gps_inv_std);
  accumulate(gps_placed, scale, &result.gps, prm.gps_robust_loss_scale, &result.gps_downweighted);
  scale.assign(odo_placed.size(), odo_inv_std);
  accumulate(odo_placed, scale, &result.odometry, 0.0, nullptr);
  scale.assign(gm_placed.size(), gm_inv_sqrt_q);
  accumulate(gm_placed, scale, &result.gauss_markov, 0.0, nullptr);
  scale.assign(reg_placed.size(), Vec3::Ones());
  accumulate(reg_placed, scale, &result.registration, 0.0, nullptr);
  // A full whitening has no per-axis scale: the metre RMS is computed from the raw residual.
  double reg_sq_m = 0.0;
  for (const AttachedRegistration& r : registrations)
    reg_sq_m += (Eigen::Map<const Vec3>(&p[3 * r.k]) + result.anchor - r.target).squaredNorm();
  if (!registrations.empty())
    result.registration.rms_m = std::sqrt(reg_sq_m / registrations.size());
  return result;
}

}  // namespace asv_map_anchoring
