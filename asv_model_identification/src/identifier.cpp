#include "asv_model_identification/identifier.h"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <sstream>

namespace asv_model_identification {
namespace {

constexpr int kChannels = 9;
// State indices of the compared channels: down, roll, pitch, u, v, w, p, q, r. North, east and
// yaw do not act on the dynamics, so they carry no information about the parameters.
constexpr int kChannelState[kChannels] = {2, 3, 4, 6, 7, 8, 9, 10, 11};
// Noise floors [m, rad, rad, m/s x3, rad/s x3] of the channel weights: a channel that never
// moves must not get an unbounded weight.
constexpr double kChannelFloor[kChannels] = {1e-4, 1e-5, 1e-5, 1e-4, 1e-4, 1e-4, 1e-5, 1e-5, 1e-5};

struct IntegrationStep {
  double h = 0.0;                   // [s]
  Vector6d tau = Vector6d::Zero();  // held over the step
};

struct Window {
  State12 initial = State12::Zero();
  std::vector<IntegrationStep> steps;
  std::vector<int> check_after_step;  // the k-th check follows this step index
  std::vector<State12> measured;
};

/// Prediction error of one window: integrate Eq. 1-4 from the measured initial state with the
/// measured thrust, compare at the check samples. Weights are shared and updated between solves.
struct WindowResidual {
  WindowResidual(const Window* window, const std::array<double, kChannels>* weights, double mass_kg)
      : window_(window), weights_(weights), mass_kg_(mass_kg) {}

  template <typename T>
  bool operator()(const T* log_parameters, const T* equilibrium_down_m, T* residuals) const {
    T p[kParameterCount];
    for (int i = 0; i < kParameterCount; ++i) p[i] = exp(log_parameters[i]);
    T x[12];
    for (int i = 0; i < 12; ++i) x[i] = T(window_->initial(i));
    std::size_t check = 0;
    for (std::size_t s = 0; s < window_->steps.size(); ++s) {
      const IntegrationStep& step = window_->steps[s];
      rk4Step(step.tau.data(), p, mass_kg_, equilibrium_down_m[0], step.h, x);
      while (check < window_->check_after_step.size() &&
             window_->check_after_step[check] == static_cast<int>(s)) {
        const State12& z = window_->measured[check];
        for (int c = 0; c < kChannels; ++c) {
          residuals[kChannels * check + c] =
              T((*weights_)[c]) * (x[kChannelState[c]] - T(z(kChannelState[c])));
        }
        ++check;
      }
    }
    return true;
  }

 private:
  const Window* window_;
  const std::array<double, kChannels>* weights_;
  double mass_kg_;
};

void checkOptions(const IdentificationOptions& o, const asv_estimation::BoatModelParams& prior) {
  std::ostringstream err;
  if (!(o.window_s >= 0.2 && o.window_s <= 30.0)) err << " window_s must be in [0.2, 30] s;";
  if (!(o.window_stride_s >= 0.05 && o.window_stride_s <= 600.0))
    err << " window_stride_s must be in [0.05, 600] s;";
  if (!(o.check_period_s >= 0.005 && o.check_period_s <= o.window_s))
    err << " check_period_s must be in [0.005 s, window_s];";
  if (!(o.integration_dt_s >= 1e-4 && o.integration_dt_s <= 0.1))
    err << " integration_dt_s must be in [1e-4, 0.1] s;";
  if (!(o.max_sample_gap_s > 0.0 && o.max_sample_gap_s <= o.window_s))
    err << " max_sample_gap_s must be in (0, window_s];";
  if (!(o.max_prior_factor > 1.0 && o.max_prior_factor <= 1e6))
    err << " max_prior_factor must be in (1, 1e6];";
  if (!(o.max_relative_std > 0.0 && o.max_relative_std < 10.0))
    err << " max_relative_std must be in (0, 10);";
  if (!(o.min_thrust_n >= 0.0) || o.min_windows < 1 || o.max_iterations < 1)
    err << " min_thrust_n >= 0, min_windows >= 1 and max_iterations >= 1 are required;";
  if (!(prior.mass_kg > 0.0 && std::isfinite(prior.mass_kg))) err << " the mass must be > 0;";
  const ParameterVector p = parametersOf(prior);
  if (!p.allFinite() || !(p.array() > 0.0).all())
    err << " every prior Table 1 parameter must be finite and > 0 (log-parametrisation);";
  if (!(prior.command_timeout_s > 0.0)) err << " command_timeout_s must be > 0;";
  if (!err.str().empty()) throw IdentificationError("identification options:" + err.str());
}

std::vector<Window> buildWindows(const Recording& data, const IdentificationOptions& o,
                                 double command_timeout_s) {
  const std::vector<MotionSample>& m = data.motion();
  std::vector<Window> windows;
  const int checks = std::max(1, static_cast<int>(std::lround(o.window_s / o.check_period_s)));
  std::size_t start = 0;
  while (start < m.size()) {
    const double t0 = m[start].stamp;
    Window w;
    w.initial = m[start].state;
    std::size_t j = start;
    double t_prev = t0;
    bool ok = true;
    for (int k = 1; k <= checks && ok; ++k) {
      const double target = t0 + k * o.check_period_s;
      // Walk forward to the sample nearest the target, refusing gaps in the data.
      while (j + 1 < m.size() && m[j + 1].stamp <= target + 1e-9) {
        if (m[j + 1].stamp - m[j].stamp > o.max_sample_gap_s) {
          ok = false;
          break;
        }
        ++j;
      }
      if (!ok) break;
      std::size_t nearest = j;
      if (j + 1 < m.size() && std::abs(m[j + 1].stamp - target) < std::abs(m[j].stamp - target)) {
        if (m[j + 1].stamp - m[j].stamp > o.max_sample_gap_s) {
          ok = false;
          break;
        }
        nearest = j + 1;
      }
      if (std::abs(m[nearest].stamp - target) > 0.5 * o.check_period_s ||
          m[nearest].stamp <= t_prev) {
        ok = false;
        break;
      }
      const double t_check = m[nearest].stamp;
      const int n =
          std::max(1, static_cast<int>(std::ceil((t_check - t_prev) / o.integration_dt_s - 1e-9)));
      const double h = (t_check - t_prev) / n;
      for (int s = 0; s < n; ++s) {
        IntegrationStep step;
        step.h = h;
        step.tau = data.wrenchAt(t_prev + s * h, command_timeout_s);
        w.steps.push_back(step);
      }
      w.check_after_step.push_back(static_cast<int>(w.steps.size()) - 1);
      w.measured.push_back(m[nearest].state);
      t_prev = t_check;
      j = nearest;
    }
    if (ok && static_cast<int>(w.measured.size()) == checks) windows.push_back(std::move(w));
    // Next window start: the first sample at or after t0 + stride.
    const double next_t = t0 + o.window_stride_s;
    std::size_t next = start + 1;
    while (next < m.size() && m[next].stamp < next_t - 1e-9) ++next;
    start = next;
  }
  return windows;
}

std::array<double, kChannels> channelSpread(const std::vector<Window>& windows) {
  std::array<double, kChannels> sum{}, sum2{};
  double n = 0.0;
  for (const Window& w : windows) {
    for (const State12& z : w.measured) {
      for (int c = 0; c < kChannels; ++c) {
        sum[c] += z(kChannelState[c]);
        sum2[c] += z(kChannelState[c]) * z(kChannelState[c]);
      }
      n += 1.0;
    }
  }
  std::array<double, kChannels> spread{};
  for (int c = 0; c < kChannels; ++c) {
    const double mean = sum[c] / n;
    spread[c] = std::sqrt(std::max(0.0, sum2[c] / n - mean * mean));
  }
  return spread;
}

}  // namespace

std::vector<std::string> IdentificationResult::undeterminedNames() const {
  std::vector<std::string> names;
  for (int i = 0; i < kParameterCount; ++i) {
    if (!determined[i]) names.push_back(parameterName(i));
  }
  return names;
}

IdentificationResult identifyModel(const Recording& data,
                                   const asv_estimation::BoatModelParams& prior,
                                   const IdentificationOptions& options) {
  checkOptions(options, prior);
  if (data.motion().size() < 2) {
    throw IdentificationError("no usable motion samples (" + std::to_string(data.rejectedMotion()) +
                              " rejected)");
  }
  if (data.wrenches().empty()) {
    throw IdentificationError(
        "no thruster commands: tau_m is unknown, so no parameter can be scaled");
  }
  double max_thrust = 0.0;
  for (const WrenchSample& w : data.wrenches())
    max_thrust = std::max(max_thrust, w.max_abs_thrust_n);
  if (max_thrust < options.min_thrust_n) {
    throw IdentificationError(
        "thrusters never on (largest command " + std::to_string(max_thrust) +
        " N): without a known force the damping, inertia and restoring parameters cannot be "
        "determined");
  }
  const std::vector<Window> windows = buildWindows(data, options, prior.command_timeout_s);
  if (static_cast<int>(windows.size()) < options.min_windows) {
    throw IdentificationError("too little data: " + std::to_string(windows.size()) +
                              " usable windows of " + std::to_string(options.window_s) +
                              " s, at least " + std::to_string(options.min_windows) + " needed");
  }

  const ParameterVector prior_p = parametersOf(prior);
  std::array<double, kParameterCount> log_p;
  for (int i = 0; i < kParameterCount; ++i) log_p[i] = std::log(prior_p(i));
  double equilibrium_down = prior.equilibrium_down_m;

  std::array<double, kChannels> weights;
  const std::array<double, kChannels> spread = channelSpread(windows);
  for (int c = 0; c < kChannels; ++c) weights[c] = 1.0 / std::max(kChannelFloor[c], spread[c]);

  const int checks = static_cast<int>(windows.front().measured.size());
  const int residuals_per_window = kChannels * checks;
  ceres::Problem problem;
  for (const Window& w : windows) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<WindowResidual, ceres::DYNAMIC, kParameterCount, 1>(
            new WindowResidual(&w, &weights, prior.mass_kg), residuals_per_window),
        nullptr, log_p.data(), &equilibrium_down);
  }
  const double log_bound = std::log(options.max_prior_factor);
  for (int i = 0; i < kParameterCount; ++i) {
    problem.SetParameterLowerBound(log_p.data(), i, log_p[i] - log_bound);
    problem.SetParameterUpperBound(log_p.data(), i, log_p[i] + log_bound);
  }
  if (!options.fit_equilibrium_down) problem.SetParameterBlockConstant(&equilibrium_down);

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.num_threads = 1;
  solver_options.function_tolerance = 1e-10;
  solver_options.parameter_tolerance = 1e-10;
  solver_options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  IdentificationResult result;
  // Two solves: the second weights every channel by its own residual RMS, so that the normalized
  // residuals have a common variance and the scaled covariance means what it says.
  for (int pass = 0; pass < 2; ++pass) {
    ceres::Solve(solver_options, &problem, &summary);
    if (!summary.IsSolutionUsable()) {
      throw IdentificationError("Ceres failed: " + summary.message);
    }
    std::vector<double> r;
    double cost = 0.0;
    problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, &r, nullptr, nullptr);
    std::array<double, kChannels> sum2{};
    for (std::size_t k = 0; k < r.size(); ++k) sum2[k % kChannels] += r[k] * r[k];
    const double per_channel = static_cast<double>(r.size() / kChannels);
    for (int c = 0; c < kChannels; ++c) {
      const double rms = std::sqrt(sum2[c] / per_channel) / weights[c];
      result.channel_rms[c] = rms;
      if (pass == 0) weights[c] = 1.0 / std::max(1e-3 * kChannelFloor[c], rms);
    }
  }

  const int n_residuals = static_cast<int>(windows.size()) * residuals_per_window;
  const int n_parameters = kParameterCount + (options.fit_equilibrium_down ? 1 : 0);
  const double variance = 2.0 * summary.final_cost / std::max(1, n_residuals - n_parameters);
  result.windows = static_cast<int>(windows.size());
  result.residuals = n_residuals;
  result.residual_sigma = std::sqrt(variance);

  ceres::Covariance::Options cov_options;
  cov_options.algorithm_type = ceres::DENSE_SVD;
  cov_options.null_space_rank = -1;  // pseudo-inverse: unobservable directions show up as huge
  cov_options.min_reciprocal_condition_number = 1e-14;
  cov_options.num_threads = 1;
  ceres::Covariance covariance(cov_options);
  std::vector<std::pair<const double*, const double*>> blocks;
  blocks.emplace_back(log_p.data(), log_p.data());
  if (options.fit_equilibrium_down) blocks.emplace_back(&equilibrium_down, &equilibrium_down);
  Eigen::Matrix<double, kParameterCount, kParameterCount, Eigen::RowMajor> log_cov;
  log_cov.setConstant(std::numeric_limits<double>::infinity());
  double eq_var = options.fit_equilibrium_down ? std::numeric_limits<double>::infinity() : 0.0;
  result.covariance_ok = covariance.Compute(blocks, &problem);
  if (result.covariance_ok) {
    covariance.GetCovarianceBlock(log_p.data(), log_p.data(), log_cov.data());
    if (options.fit_equilibrium_down) {
      covariance.GetCovarianceBlock(&equilibrium_down, &equilibrium_down, &eq_var);
    }
  }

  // Parameters in (near) null directions of J^T J: the pseudo-inverse of the Ceres covariance
  // would give them a zero variance, so they are found from the eigenvectors instead.
  std::array<bool, kParameterCount> in_null_space{};
  {
    ceres::CRSMatrix jacobian;
    double cost = 0.0;
    problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, &jacobian);
    const int cols = jacobian.num_cols;
    Eigen::MatrixXd jtj = Eigen::MatrixXd::Zero(cols, cols);
    for (int row = 0; row < jacobian.num_rows; ++row) {
      for (int a = jacobian.rows[row]; a < jacobian.rows[row + 1]; ++a) {
        for (int b = jacobian.rows[row]; b < jacobian.rows[row + 1]; ++b) {
          jtj(jacobian.cols[a], jacobian.cols[b]) += jacobian.values[a] * jacobian.values[b];
        }
      }
    }
    const int n = std::min(cols, static_cast<int>(kParameterCount));
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(jtj.topLeftCorner(n, n));
    const double lambda_max = std::max(eigen.eigenvalues().maxCoeff(), 0.0);
    for (int k = 0; k < n; ++k) {
      if (eigen.eigenvalues()(k) > 1e-10 * lambda_max && lambda_max > 0.0) continue;
      for (int i = 0; i < n; ++i) {
        if (std::abs(eigen.eigenvectors()(i, k)) > 0.1) in_null_space[i] = true;
      }
    }
    if (lambda_max <= 0.0) in_null_space.fill(true);
  }

  ParameterVector fitted;
  for (int i = 0; i < kParameterCount; ++i) fitted(i) = std::exp(log_p[i]);
  result.fitted = fitted;
  ParameterVector chosen = prior_p;
  for (int i = 0; i < kParameterCount; ++i) {
    const double log_std = in_null_space[i] ? std::numeric_limits<double>::infinity()
                                            : std::sqrt(std::max(0.0, variance * log_cov(i, i)));
    result.standard_deviation(i) = fitted(i) * log_std;
    const bool at_bound = std::abs(std::abs(log_p[i] - std::log(prior_p(i))) - log_bound) < 1e-6;
    result.determined[i] =
        std::isfinite(log_std) && log_std < options.max_relative_std && !at_bound;
    if (result.determined[i]) chosen(i) = fitted(i);
  }
  result.equilibrium_down_m = equilibrium_down;
  result.equilibrium_down_std_m = std::sqrt(std::max(0.0, variance * eq_var));
  result.model = withParameters(prior, chosen);
  if (options.fit_equilibrium_down && result.equilibrium_down_std_m < 0.05) {
    result.model.equilibrium_down_m = equilibrium_down;
  }

  std::ostringstream table;
  char line[200];
  std::snprintf(line, sizeof(line), "%-8s %12s %12s %12s  %-11s %s\n", "param", "prior", "fitted",
                "sigma", "unit", "status");
  table << line;
  for (int i = 0; i < kParameterCount; ++i) {
    std::snprintf(line, sizeof(line), "%-8s %12.4g %12.4g %12.3g  %-11s %s\n", parameterName(i),
                  prior_p(i), fitted(i), result.standard_deviation(i), parameterUnit(i),
                  result.determined[i] ? "determined" : "NOT DETERMINED by this data (prior kept)");
    table << line;
  }
  std::snprintf(line, sizeof(line),
                "equilibrium_down %.4f m +- %.4f m; %d windows, %d residuals, normalized sigma "
                "%.3f\n",
                equilibrium_down, result.equilibrium_down_std_m, result.windows, result.residuals,
                result.residual_sigma);
  table << line << summary.BriefReport() << "\n";
  std::snprintf(line, sizeof(line),
                "residual RMS: down %.2g m, roll %.2g rad, pitch %.2g rad, u %.2g v %.2g w %.2g "
                "m/s, p %.2g q %.2g r %.2g rad/s\n",
                result.channel_rms[0], result.channel_rms[1], result.channel_rms[2],
                result.channel_rms[3], result.channel_rms[4], result.channel_rms[5],
                result.channel_rms[6], result.channel_rms[7], result.channel_rms[8]);
  table << line;
  if (!result.covariance_ok) table << "covariance could not be computed: no parameter is trusted\n";
  result.summary = table.str();
  if (result.undeterminedNames().size() == static_cast<std::size_t>(kParameterCount)) {
    throw IdentificationError("too little excitation: no parameter is determined by this data\n" +
                              result.summary);
  }
  return result;
}

}  // namespace asv_model_identification
