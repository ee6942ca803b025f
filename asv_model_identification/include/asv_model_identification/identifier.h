// Nonlinear least squares (Ceres) of the Fossen model's prediction error over many short windows:
// each window starts from the measured state, integrates Eq. 1-4 with the measured thrust and is
// compared with the measured down coordinate, roll, pitch and body velocities (nu). Parameters are
// log-parametrised (always positive) and bounded to a factor of the prior; their uncertainty comes
// from the Ceres covariance of the solution scaled by the residual variance.
#pragma once

#include "asv_model_identification/fossen_model.h"
#include "asv_model_identification/recording.h"

#include <asv_estimation/params.h>

#include <array>
#include <string>
#include <vector>

namespace asv_model_identification {

struct IdentificationOptions {
  double window_s = 2.0;             // [s] length of one prediction window
  double window_stride_s = 2.0;      // [s] start-to-start spacing of the windows
  double check_period_s = 0.1;       // [s] spacing of the compared samples inside a window
  double integration_dt_s = 0.01;    // [s] longest RK4 step
  double max_sample_gap_s = 0.1;     // [s] a window may not span a larger gap of the motion data
  double max_prior_factor = 100.0;   // [-] parameters stay within prior / f .. prior * f
  double max_relative_std = 0.2;     // [-] a parameter with a larger sigma/value is undetermined
  double min_thrust_n = 1.0;         // [N] thrusters count as "on" above this command
  int min_windows = 10;              // [-] fewer usable windows is too little data
  int max_iterations = 50;           // [-] per Ceres solve (two solves: reweighting)
  bool fit_equilibrium_down = true;  // also fit the resting down coordinate [m] of the CoG
};

struct IdentificationResult {
  asv_estimation::BoatModelParams model;  // prior with the determined parameters replaced
  ParameterVector fitted = ParameterVector::Zero();              // raw optimum, all parameters
  ParameterVector standard_deviation = ParameterVector::Zero();  // [parameter unit]
  std::array<bool, kParameterCount> determined{};                // false: kept at the prior
  double equilibrium_down_m = 0.0;
  double equilibrium_down_std_m = 0.0;
  int windows = 0;
  int residuals = 0;
  double residual_sigma = 0.0;  // [-] RMS of the normalized residuals after reweighting
  std::array<double, 9>
      channel_rms{};  // [m, rad, rad, m/s x3, rad/s x3] down roll pitch u v w p q r
  bool covariance_ok = false;
  std::string summary;  // multi-line table of the result, for the command and the tests
  std::vector<std::string> undeterminedNames() const;
};

/// Fits the Table 1 parameters of `prior` (mass, thruster geometry, timeout kept) to `data`.
/// Throws IdentificationError for absurd options, empty or too short data, thrusters never on, or
/// a failed solve; undetermined parameters are reported in the result, not thrown.
IdentificationResult identifyModel(const Recording& data,
                                   const asv_estimation::BoatModelParams& prior,
                                   const IdentificationOptions& options);

}  // namespace asv_model_identification
