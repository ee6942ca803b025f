// Identification on data generated with asv_estimation's own MB3D model (Mb3dFilter::derivative,
// fine Euler steps) and on analytic surge data; error handling of the core.
#include "asv_model_identification/identifier.h"

#include <asv_estimation/boat_model.h>
#include <asv_estimation/mb3d_filter.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

namespace asv_model_identification {
namespace {

using asv_estimation::BoatModelParams;
using asv_estimation::Mb3dFilter;

ParameterVector trueParameters() {
  ParameterVector p;
  p << 110.0, 700.0, 650.0, 3.0, 2.5, 160.0, 7.0, 2.8, 140.0, 750.0, 85.0, 55.0;
  return p;
}

/// Four thrusters (two main, a bow thruster below the CoG, a vertical one off the centre line)
/// so that every degree of freedom gets a known force or moment.
BoatModelParams fullyActuated(const ParameterVector& p) {
  BoatModelParams m = withParameters(BoatModelParams(), p);
  asv_estimation::ThrusterGeometry bow, vertical;
  bow.name = "bow";
  bow.position_frd = Eigen::Vector3d(1.0, 0.0, 0.3);
  bow.direction_frd = Eigen::Vector3d::UnitY();
  vertical.name = "vertical";
  vertical.position_frd = Eigen::Vector3d(-0.6, 0.4, 0.0);
  vertical.direction_frd = Eigen::Vector3d::UnitZ();
  m.thrusters.push_back(bow);
  m.thrusters.push_back(vertical);
  return m;
}

/// 100 Hz samples of the MB3D model under random 10 Hz commands (Euler, 0.1 ms steps).
Recording simulate(const BoatModelParams& truth, double duration_s, double thrust_scale_n,
                   unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Recording r;
  Mb3dFilter::StateVector x = Mb3dFilter::StateVector::Zero();
  Vector6d tau = Vector6d::Zero();
  const int substeps = 100;
  const double dt = 0.01 / substeps;
  for (int k = 0; k <= static_cast<int>(duration_s * 100.0); ++k) {
    const double t = k * 0.01;
    if (k % 10 == 0) {
      std::vector<double> thrust;
      double largest = 0.0;
      for (std::size_t i = 0; i < truth.thrusters.size(); ++i) {
        thrust.push_back(thrust_scale_n * (i < 2 ? 0.6 + 0.4 * uniform(rng) : 0.5 * uniform(rng)));
        largest = std::max(largest, std::abs(thrust.back()));
      }
      tau = asv_estimation::thrusterWrench(truth.thrusters, thrust);
      WrenchSample w;
      w.stamp = t;
      w.wrench = tau;
      w.max_abs_thrust_n = largest;
      r.addWrench(w);
    }
    MotionSample s;
    s.stamp = t;
    s.state = x.head<12>();
    r.addMotion(s);
    for (int j = 0; j < substeps; ++j) x += dt * Mb3dFilter::derivative(x, tau, truth);
  }
  return r;
}

IdentificationOptions fastOptions() {
  IdentificationOptions o;
  o.window_s = 2.0;
  o.window_stride_s = 2.0;
  return o;
}

TEST(Identifier, FullyActuatedBoatRecoversAllTwelveParameters) {
  const BoatModelParams truth = fullyActuated(trueParameters());
  const Recording data = simulate(truth, 60.0, 40.0, 3);
  BoatModelParams prior = truth;
  prior = withParameters(prior, parametersOf(BoatModelParams()));  // start from Table 1
  const IdentificationResult result = identifyModel(data, prior, fastOptions());
  std::printf("%s", result.summary.c_str());
  for (int i = 0; i < kParameterCount; ++i) {
    const double truth_i = trueParameters()(i);
    std::printf("%-8s true %9.4g fitted %9.4g (%+.2f %%) sigma %.3g\n", parameterName(i), truth_i,
                result.fitted(i), 100.0 * (result.fitted(i) / truth_i - 1.0),
                result.standard_deviation(i));
    EXPECT_TRUE(result.determined[i]) << parameterName(i);
    EXPECT_NEAR(result.fitted(i), truth_i, 0.02 * truth_i) << parameterName(i);
    EXPECT_LT(result.standard_deviation(i), 0.05 * truth_i) << parameterName(i);
  }
  EXPECT_TRUE(parametersOf(result.model).isApprox(result.fitted, 1e-12));
}

/// Surge only: u(t) of m u' = T - D_x u, exact between command switches.
Recording analyticSurge(double d_x, double mass, double duration_s, bool with_nan) {
  Recording r;
  double u = 0.0, thrust = 0.0;
  for (int k = 0; k <= static_cast<int>(duration_s * 100.0); ++k) {
    const double t = k * 0.01;
    // Commands repeat at 10 Hz (a silent command link times out in the model after 1 s).
    if (k % 10 == 0) {
      thrust = (k / 500) % 2 == 0 ? 80.0 : 0.0;
      WrenchSample w;
      w.stamp = t;
      w.wrench(0) = thrust;
      w.max_abs_thrust_n = thrust / 2.0;
      r.addWrench(w);
    }
    MotionSample s;
    s.stamp = t;
    s.state(6) = u;
    if (with_nan && k % 97 == 0) s.state(6) = std::nan("");
    r.addMotion(s);
    const double steady = thrust / d_x;
    u = steady + (u - steady) * std::exp(-d_x * 0.01 / mass);
  }
  return r;
}

TEST(Identifier, SurgeOnlyDataDeterminesOnlyDxAndKeepsThePriorElsewhere) {
  const Recording data = analyticSurge(123.0, 155.0, 60.0, true);
  EXPECT_GT(data.rejectedMotion(), 50u);
  const BoatModelParams prior;
  const IdentificationResult result = identifyModel(data, prior, fastOptions());
  std::printf("%s", result.summary.c_str());
  EXPECT_TRUE(result.determined[kDx]);
  EXPECT_NEAR(result.fitted(kDx), 123.0, 0.123);
  for (int i = kDy; i < kParameterCount; ++i) {
    EXPECT_FALSE(result.determined[i]) << parameterName(i);
    EXPECT_DOUBLE_EQ(parametersOf(result.model)(i), parametersOf(prior)(i)) << parameterName(i);
  }
  EXPECT_EQ(result.undeterminedNames().size(), static_cast<std::size_t>(kParameterCount - 1));
}

std::string errorOf(const Recording& data, const BoatModelParams& prior,
                    const IdentificationOptions& options) {
  try {
    identifyModel(data, prior, options);
  } catch (const IdentificationError& e) {
    return e.what();
  }
  return "";
}

TEST(Identifier, ClearErrorsForUselessDataAndAbsurdInput) {
  const BoatModelParams prior;
  // Thrusters never on.
  Recording idle = analyticSurge(100.0, 155.0, 30.0, false);
  Recording no_thrust;
  for (const MotionSample& s : idle.motion()) no_thrust.addMotion(s);
  EXPECT_NE(errorOf(no_thrust, prior, fastOptions()).find("no thruster commands"),
            std::string::npos);
  WrenchSample zero;
  zero.stamp = 0.0;
  no_thrust.addWrench(zero);
  EXPECT_NE(errorOf(no_thrust, prior, fastOptions()).find("thrusters never on"), std::string::npos);
  // Too short.
  const Recording short_data = analyticSurge(100.0, 155.0, 6.0, false);
  EXPECT_NE(errorOf(short_data, prior, fastOptions()).find("too little data"), std::string::npos);
  // Empty.
  EXPECT_NE(errorOf(Recording(), prior, fastOptions()).find("no usable motion"), std::string::npos);
  // Absurd options and priors name what is wrong.
  IdentificationOptions bad = fastOptions();
  bad.window_s = std::nan("");
  EXPECT_NE(errorOf(idle, prior, bad).find("window_s"), std::string::npos);
  bad = fastOptions();
  bad.integration_dt_s = -0.01;
  EXPECT_NE(errorOf(idle, prior, bad).find("integration_dt_s"), std::string::npos);
  BoatModelParams zero_prior = prior;
  zero_prior.restoring_roll = 0.0;
  EXPECT_NE(errorOf(idle, zero_prior, fastOptions()).find("prior"), std::string::npos);
  // Motion that never changes: nothing can be determined.
  Recording still;
  for (const MotionSample& s : idle.motion()) {
    MotionSample z = s;
    z.state.setZero();
    still.addMotion(z);
  }
  WrenchSample weak;
  weak.stamp = 0.0;
  weak.max_abs_thrust_n = 5.0;  // "on", but the wrench is zero (geometry cancels)
  still.addWrench(weak);
  EXPECT_NE(errorOf(still, prior, fastOptions()).find("too little excitation"), std::string::npos);
}

}  // namespace
}  // namespace asv_model_identification
