// Each filter tracks a synthetic trajectory with known truth; P stays symmetric positive definite
// over thousands of noisy steps.
#include "asv_estimation/ic_filter.h"
#include "asv_estimation/mb3d_filter.h"
#include "asv_estimation/mbcf_filter.h"
#include "scenario.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <utility>

namespace asv_estimation {
namespace {

using test::RunStats;
using test::Scenario;
using test::SensorSimulator;

void print(const char* name, const RunStats& st) {
  std::printf(
      "[%s] samples %d: position RMS %.3f m (raw GPS %.3f m), velocity RMS %.3f m/s, tilt RMS "
      "%.2f deg, yaw RMS %.2f deg, position NEES %.2f, covariance failures %d\n",
      name, st.samples, st.position_rms, st.gps_rms, st.velocity_rms, st.tilt_rms * 180.0 / M_PI,
      st.yaw_rms * 180.0 / M_PI, st.position_nees, st.covariance_failures);
}

constexpr double kDeg = M_PI / 180.0;

// Bounds: the filters must beat the raw GPS (0.5 m horizontal / 1 m vertical noise, ~1.2 m RMS
// 3-D) in position, know the velocity to a fraction of the 1 m/s speed, keep the tilt well under
// the 5 deg rocking amplitude and the yaw near the 0.02 rad compass noise. The values measured
// are printed; the bounds leave about a factor 2 of margin over them.

TEST(IcFilter, TracksConstantTurnWithRocking) {
  SensorSimulator sim;
  const Scenario sc = test::constantTurnScenario(60.0, &sim);
  IcParams params;
  params.frontend.gps_lever_arm_frd = sim.lever_frd;
  IcFilter filter(params);
  const RunStats st =
      test::run(&filter, sc, 20.0, [](const IcFilter& f) { return f.covariance(); });
  print("ic", st);
  EXPECT_GT(st.samples, 3900);
  EXPECT_EQ(st.covariance_failures, 0);
  EXPECT_LT(st.position_rms, 0.5 * st.gps_rms);
  // IC velocity rests on the GPS (the IMU only interpolates): with 0.5 m GPS noise the filter's
  // own velocity standard deviation is ~0.12 m/s per horizontal axis (measured 0.18 m/s 3-D RMS).
  EXPECT_LT(st.velocity_rms, 0.3);
  EXPECT_LT(st.tilt_rms, 1.0 * kDeg);
  EXPECT_LT(st.yaw_rms, 1.5 * kDeg);
  // Consistency: the mean position NEES of a 3-dof error is 3 for a consistent filter.
  EXPECT_GT(st.position_nees, 1.0);
  EXPECT_LT(st.position_nees, 6.0);
  // The z gyro bias is observable through the compass, x and y through gravity.
  EXPECT_LT((filter.nominal().gyro_bias - sim.gyro_bias).norm(), 0.004);
}

TEST(Mb3dFilter, TracksFossenTruthWithWaves) {
  SensorSimulator sim;
  const Scenario sc = test::fossenScenario(60.0, &sim);
  Mb3dParams params;
  params.frontend.gps_lever_arm_frd = sim.lever_frd;
  Mb3dFilter filter(params);
  const RunStats st =
      test::run(&filter, sc, 20.0, [](const Mb3dFilter& f) { return f.covariance(); });
  print("mb3d", st);
  EXPECT_GT(st.samples, 3900);
  EXPECT_EQ(st.covariance_failures, 0);
  EXPECT_LT(st.position_rms, 0.5 * st.gps_rms);
  EXPECT_LT(st.velocity_rms, 0.1);
  // No gravity reference (accelerometers unused, as in the paper): roll and pitch follow from
  // the gyro and the restoring model; the wave torques the model does not know (1-1.5 N m,
  // ~3 deg rocking) are covered by the torque noise density (measured 0.4 deg).
  EXPECT_LT(st.tilt_rms, 1.0 * kDeg);
  EXPECT_LT(st.yaw_rms, 1.5 * kDeg);
  EXPECT_LT((filter.x().segment<3>(Mb3dFilter::kBias) - sim.gyro_bias).norm(), 0.005);
  EXPECT_LT(st.position_nees, 6.0);  // not over-confident (the model noise makes it cautious)
}

TEST(MbcfFilter, TracksFossenTruthWithWaves) {
  SensorSimulator sim;
  const Scenario sc = test::fossenScenario(60.0, &sim);
  MbcfParams params;
  params.frontend.gps_lever_arm_frd = sim.lever_frd;
  MbcfFilter filter(params);
  const RunStats st =
      test::run(&filter, sc, 20.0, [](const MbcfFilter& f) { return f.covariance(); });
  print("mbcf", st);
  EXPECT_GT(st.samples, 3900);
  EXPECT_EQ(st.covariance_failures, 0);
  EXPECT_LT(st.position_rms, 0.5 * st.gps_rms);
  EXPECT_LT(st.velocity_rms, 0.1);
  EXPECT_LT(st.tilt_rms, 1.5 * kDeg);
  EXPECT_LT(st.yaw_rms, 1.5 * kDeg);
  EXPECT_LT(st.position_nees, 6.0);
}

// A steady 25 N push (wind on the hull and a little current) that Table 1's model does not know:
// the environmental-force state finds it from the GPS track. Without it the model's velocity is
// biased by ~F / D and the position lags the GPS, while the covariance claims otherwise (NEES).
TEST(AllFilters, EnvironmentForceStateFindsASteadyPushAndKeepsTheFilterConsistent) {
  const Eigen::Vector2d push_ned(20.0, -15.0);  // [N]
  struct Outcome {
    RunStats mb3d, mbcf;
    Eigen::Vector2d mb3d_force, mbcf_force;
  };
  auto runBoth = [&](bool enabled) {
    SensorSimulator sim;
    const Scenario sc =
        test::fossenScenario(240.0, &sim, test::ThrustProfile::kSlowTurns, push_ned);
    // The other model-error states are off in both runs: this test isolates b_e against the
    // paper's model (the truth has Table 1's damping and a GPS without offset).
    Mb3dParams mb3d;
    mb3d.frontend.gps_lever_arm_frd = sim.lever_frd;
    mb3d.environment_force.enabled = enabled;
    mb3d.damping_error.enabled = false;
    mb3d.gps_offset.enabled = false;
    MbcfParams mbcf;
    mbcf.frontend.gps_lever_arm_frd = sim.lever_frd;
    mbcf.environment_force.enabled = enabled;
    mbcf.damping_error.enabled = false;
    mbcf.gps_offset.enabled = false;
    Mb3dFilter f3(mb3d);
    MbcfFilter fc(mbcf);
    Outcome o;
    // The SPD check covers the states in use (the blocks of the switched-off states are zero).
    o.mb3d = test::run(&f3, sc, 120.0, [](const Mb3dFilter& f) {
      return Eigen::Matrix<double, Mb3dFilter::kDampingError, Mb3dFilter::kDampingError>(
          f.covariance().topLeftCorner<Mb3dFilter::kDampingError, Mb3dFilter::kDampingError>());
    });
    o.mbcf = test::run(&fc, sc, 120.0, [](const MbcfFilter& f) {
      return Eigen::Matrix<double, MbcfFilter::kDampingError, MbcfFilter::kDampingError>(
          f.covariance().topLeftCorner<MbcfFilter::kDampingError, MbcfFilter::kDampingError>());
    });
    print(enabled ? "mb3d, force state" : "mb3d, paper model", o.mb3d);
    print(enabled ? "mbcf, force state" : "mbcf, paper model", o.mbcf);
    o.mb3d_force = f3.x().segment<2>(Mb3dFilter::kEnvForce);
    o.mbcf_force = fc.y().segment<2>(MbcfFilter::kEnvForce);
    return o;
  };
  const Outcome with = runBoth(true), without = runBoth(false);
  std::printf("estimated push: mb3d (%.1f, %.1f) N, mbcf (%.1f, %.1f) N, true (%.1f, %.1f) N\n",
              with.mb3d_force.x(), with.mb3d_force.y(), with.mbcf_force.x(), with.mbcf_force.y(),
              push_ned.x(), push_ned.y());
  EXPECT_LT((with.mb3d_force - push_ned).norm(), 3.0);
  EXPECT_LT((with.mbcf_force - push_ned).norm(), 3.0);
  EXPECT_EQ(without.mb3d_force.norm(), 0.0);  // disabled: the paper's model, the force stays zero
  EXPECT_EQ(without.mbcf_force.norm(), 0.0);
  EXPECT_EQ(with.mb3d.covariance_failures, 0);  // (disabled, P's force block is zero by design)
  EXPECT_EQ(with.mbcf.covariance_failures, 0);
  for (const auto& pair :
       {std::make_pair(with.mb3d, without.mb3d), std::make_pair(with.mbcf, without.mbcf)}) {
    EXPECT_LT(pair.first.position_rms, 0.6 * pair.second.position_rms);
    EXPECT_LT(pair.first.velocity_rms, 0.75 * pair.second.velocity_rms);
    EXPECT_LT(pair.first.position_nees, 3.0);   // 3 dof: consistent
    EXPECT_GT(pair.second.position_nees, 6.0);  // the biased model is over-confident
  }
}

/// Largest horizontal Mahalanobis distance and error [m] of the position in [from, to) with the
/// GPS removed over that window, and the total surge/sway damping D + dD [kg/s] at `from`.
struct OutageOutcome {
  double mahalanobis_max = 0.0, error_max_m = 0.0;
  Eigen::Vector2d damping_at_outage_kgps = Eigen::Vector2d::Zero();
};

template <class Filter>
OutageOutcome runWithGpsOutage(Filter* filter, const Scenario& sc, double from, double to,
                               const std::function<Eigen::Vector2d(const Filter&)>& damping_of) {
  OutageOutcome o;
  bool damping_taken = false;
  for (const test::Event& e : sc.events) {
    if (e.sensor == Sensor::kGps && e.stamp >= from && e.stamp < to) continue;
    test::feed(filter, e);
    if (e.sensor != Sensor::kImu || !filter->initialized()) continue;
    const NavState est = filter->state();
    if (!damping_taken && est.stamp >= from) {
      o.damping_at_outage_kgps = damping_of(*filter);
      damping_taken = true;
    }
    if (est.stamp < from || est.stamp >= to) continue;
    const Eigen::Vector3d error_ned = est.position_ned - sc.truth(est.stamp).position_ned;
    const Eigen::Vector2d dp(error_ned.x(), error_ned.y());
    const Eigen::Matrix2d p = est.pose_covariance.topLeftCorner<2, 2>();
    o.mahalanobis_max = std::max(o.mahalanobis_max, std::sqrt(dp.dot(p.inverse() * dp)));
    o.error_max_m = std::max(o.error_max_m, dp.norm());
  }
  return o;
}

// A lighter hull than Table 1's (D_x 60 instead of 80 kg/s, D_y 300 instead of 1000 kg/s) in a
// steady 18 N push, slow turns; GPS removed for 60 s after 180 s. With the damping-error states
// the filters learn D from the GPS track (within 10 / 150 kg/s) and their covariance covers the
// dead-reckoning error of the outage (horizontal Mahalanobis distance <= 3); with D fixed at
// Table 1 the world-frame force absorbs the hull's error on each heading, which is wrong on the
// next one: the outage error is more than 3x larger.
TEST(AllFilters, DampingErrorStatesLearnALighterHullAndCoverAGpsOutage) {
  const Eigen::Vector2d push_ned(15.0, -10.0);          // [N]
  const Eigen::Vector2d true_damping(60.0, 300.0);      // [kg/s] surge, sway
  const double outage_from = 180.0, outage_to = 240.0;  // [s]
  SensorSimulator sim;
  const Scenario sc = test::fossenScenario(outage_to, &sim, test::ThrustProfile::kSlowTurns,
                                           push_ned, true_damping);
  std::map<std::string, double> error_on_m;
  for (bool enabled : {true, false}) {
    Mb3dParams mb3d;
    mb3d.frontend.gps_lever_arm_frd = sim.lever_frd;
    mb3d.damping_error.enabled = enabled;
    MbcfParams mbcf;
    mbcf.frontend.gps_lever_arm_frd = sim.lever_frd;
    mbcf.damping_error.enabled = enabled;
    Mb3dFilter f3(mb3d);
    MbcfFilter fc(mbcf);
    const OutageOutcome o3 =
        runWithGpsOutage<Mb3dFilter>(&f3, sc, outage_from, outage_to, [&mb3d](const Mb3dFilter& f) {
          return Eigen::Vector2d(mb3d.model.damping.head<2>() +
                                 f.x().segment<2>(Mb3dFilter::kDampingError));
        });
    const OutageOutcome oc =
        runWithGpsOutage<MbcfFilter>(&fc, sc, outage_from, outage_to, [&mbcf](const MbcfFilter& f) {
          return Eigen::Vector2d(mbcf.model.damping.head<2>() +
                                 f.y().segment<2>(MbcfFilter::kDampingError));
        });
    for (const auto& named : {std::make_pair("mb3d", o3), std::make_pair("mbcf", oc)}) {
      const OutageOutcome& o = named.second;
      std::printf(
          "[%s, damping error %s] D at the outage (%.1f, %.1f) kg/s (true %.0f, %.0f); 60 s "
          "outage: max error %.2f m, max Mahalanobis %.2f\n",
          named.first, enabled ? "on" : "off", o.damping_at_outage_kgps.x(),
          o.damping_at_outage_kgps.y(), true_damping.x(), true_damping.y(), o.error_max_m,
          o.mahalanobis_max);
      if (enabled) {
        EXPECT_NEAR(o.damping_at_outage_kgps.x(), true_damping.x(), 10.0);
        EXPECT_NEAR(o.damping_at_outage_kgps.y(), true_damping.y(), 150.0);
        EXPECT_LE(o.mahalanobis_max, 3.0);
        error_on_m[named.first] = o.error_max_m;
      } else {
        // Disabled: the states stay exactly zero.
        EXPECT_EQ(o.damping_at_outage_kgps.x(), mb3d.model.damping(0));
        EXPECT_EQ(o.damping_at_outage_kgps.y(), mb3d.model.damping(1));
        EXPECT_GT(o.error_max_m, 3.0 * error_on_m.at(named.first));
      }
    }
  }
}

TEST(MbcfFilter, ThrustCompensationImprovesTiltUnderAcceleration) {
  // Thrust steps 0 <-> 2 x 60 N every 6 s: surge accelerations up to 0.77 m/s^2 would tilt the
  // uncompensated gravity direction by up to 4.5 deg.
  SensorSimulator sim;
  const Scenario sc = test::fossenScenario(40.0, &sim, test::ThrustProfile::kSurgeSteps);
  MbcfParams params;
  params.frontend.gps_lever_arm_frd = sim.lever_frd;
  MbcfFilter compensated(params);
  const RunStats with =
      test::run(&compensated, sc, 5.0, [](const MbcfFilter& f) { return f.covariance(); });
  MbcfParams no_model = params;
  no_model.compensate_model_acceleration = false;
  MbcfFilter uncompensated(no_model);
  const RunStats without =
      test::run(&uncompensated, sc, 5.0, [](const MbcfFilter& f) { return f.covariance(); });
  std::printf("[mbcf] tilt RMS with thrust compensation %.3f deg, without %.3f deg\n",
              with.tilt_rms / kDeg, without.tilt_rms / kDeg);
  EXPECT_LT(with.tilt_rms, without.tilt_rms);
}

// A 0.15 m/s^2 lateral accelerometer bias looks to the CF exactly like a 0.9 deg roll (both are
// fixed in the body). The restoring moments hold the hull level on average, which lets the filter
// learn the bias; without that (the paper's CF) the tilt keeps the bias as a constant error.
TEST(MbcfFilter, LearnsAHorizontalAccelerometerBiasFromTheLevelHull) {
  SensorSimulator sim;
  sim.accel_bias = Eigen::Vector3d(-0.08, 0.15, 0.02);  // [m/s^2] FRD
  const Scenario sc = test::fossenScenario(300.0, &sim);
  MbcfParams params;
  params.frontend.gps_lever_arm_frd = sim.lever_frd;
  MbcfFilter learning(params);
  const RunStats with =
      test::run(&learning, sc, 150.0, [](const MbcfFilter& f) { return f.covariance(); });
  MbcfParams paper = params;
  paper.accel_bias_time_constant_s = 0.0;
  MbcfFilter fixed(paper);
  const RunStats without =
      test::run(&fixed, sc, 150.0, [](const MbcfFilter& f) { return f.covariance(); });
  const Eigen::Vector3d learnt = learning.accelBias();
  std::printf(
      "[mbcf] tilt RMS after 150 s: bias learnt %.3f deg, paper CF %.3f deg; learnt bias (%.3f, "
      "%.3f, %.3f) m/s^2, true (%.3f, %.3f)\n",
      with.tilt_rms / kDeg, without.tilt_rms / kDeg, learnt.x(), learnt.y(), learnt.z(),
      sim.accel_bias.x(), sim.accel_bias.y());
  // 0.17 m/s^2 horizontal is atan(0.17 / 9.81) = 1.0 deg of tilt.
  EXPECT_GT(without.tilt_rms, 0.8 * kDeg);
  EXPECT_LT(with.tilt_rms, 0.4 * kDeg);
  EXPECT_LT((learnt.head<2>() - sim.accel_bias.head<2>()).norm(), 0.03);
  EXPECT_EQ(learnt.z(), 0.0);  // z does not tilt the gravity direction: not learnt
  EXPECT_EQ(fixed.accelBias().norm(), 0.0);
}

TEST(AllFilters, CovarianceStaysSymmetricPositiveDefiniteOverTenMinutes) {
  // 60000 noisy IMU steps (plus 6000 compass, 3000 GPS and 6000 thrust updates) per filter.
  SensorSimulator sim_turn, sim_model;
  const Scenario turn = test::constantTurnScenario(600.0, &sim_turn);
  const Scenario model = test::fossenScenario(600.0, &sim_model);
  IcParams ic_params;
  ic_params.frontend.gps_lever_arm_frd = sim_turn.lever_frd;
  IcFilter ic(ic_params);
  const RunStats ic_st =
      test::run(&ic, turn, 500.0, [](const IcFilter& f) { return f.covariance(); });
  Mb3dParams mb3d_params;
  mb3d_params.frontend.gps_lever_arm_frd = sim_model.lever_frd;
  Mb3dFilter mb3d(mb3d_params);
  const RunStats mb3d_st =
      test::run(&mb3d, model, 500.0, [](const Mb3dFilter& f) { return f.covariance(); });
  MbcfParams mbcf_params;
  mbcf_params.frontend.gps_lever_arm_frd = sim_model.lever_frd;
  MbcfFilter mbcf(mbcf_params);
  const RunStats mbcf_st =
      test::run(&mbcf, model, 500.0, [](const MbcfFilter& f) { return f.covariance(); });
  print("ic 600 s", ic_st);
  print("mb3d 600 s", mb3d_st);
  print("mbcf 600 s", mbcf_st);
  for (const RunStats* st : {&ic_st, &mb3d_st, &mbcf_st}) {
    EXPECT_EQ(st->covariance_failures, 0);
    EXPECT_GT(st->samples, 9900);
    // Still tracking at the end (no slow divergence): the same bounds as the 60 s runs.
    EXPECT_LT(st->position_rms, 0.5 * st->gps_rms);
  }
}

// The held-input uncertainty of an IMU gap follows the IMU's own rate: at 10 Hz (a ship's AHRS)
// the regular interval is no gap, while a real dropout at 100 Hz is one.
TEST(IcFilter, ImuGapsAreJudgedAgainstTheImusOwnRate) {
  const auto attitudeVarianceGrowth = [](double rate_hz, double gap_s) {
    IcFilter filter{IcParams()};
    // Biases known (their uncertainty would integrate into the attitude like a gap).
    IcFilter::Covariance p0 = IcFilter::Covariance::Identity() * 1e-4;
    p0.bottomRightCorner<6, 6>() *= 1e-8;
    filter.initialize(0.0, IcNominalState(), p0);
    ImuSample imu;
    imu.specific_force_frd = Eigen::Vector3d(0.0, 0.0, -9.81);
    const double dt = 1.0 / rate_hz;
    double t = 0.0;
    for (int k = 0; k <= static_cast<int>(std::lround(10.0 * rate_hz)); ++k) {  // 10 s
      imu.stamp = t;
      filter.processImu(imu);
      t += dt;
    }
    const double before = filter.covariance()(IcFilter::kTheta, IcFilter::kTheta);
    imu.stamp = t - dt + gap_s;
    filter.processImu(imu);
    return std::make_pair(before - 1e-4,
                          filter.covariance()(IcFilter::kTheta, IcFilter::kTheta) - before);
  };
  const double white_10s = std::pow(IcParams().gyro_noise_density, 2) * 10.0;  // [rad^2]
  for (const double rate_hz : {10.0, 100.0, 400.0}) {
    const auto growth = attitudeVarianceGrowth(rate_hz, 1.0);
    std::printf(
        "[ic gaps] %.0f Hz: roll variance +%.3g rad^2 over 10 s (white noise %.3g), "
        "+%.3g over a 1 s gap\n",
        rate_hz, growth.first, white_10s, growth.second);
    // Regular samples: the gyro's white noise only (the old fixed 0.05 s made it 2.5e-3 at 10 Hz).
    EXPECT_LT(growth.first, 2.0 * white_10s + 1e-9) << rate_hz << " Hz";
    // A 1 s dropout: the held input's uncertainty over (1 s - 2.5 intervals)^2.
    const double stale_s = 1.0 - IcFilter::kImuStaleAfterIntervals / rate_hz;
    EXPECT_NEAR(growth.second,
                std::pow(IcFilter::kHeldGyroStdRadps * stale_s, 2) +
                    std::pow(IcParams().gyro_noise_density, 2) * 1.0,
                0.2 * std::pow(IcFilter::kHeldGyroStdRadps * stale_s, 2))
        << rate_hz << " Hz";
  }
}

TEST(Mb3dModel, SteadyStatesMatchAnalyticSolution) {
  // Constant equal thrust T per thruster: u_ss = 2T / D_x. Differential +-T: the moment
  // 2 * 0.5 m * T gives r_ss = T / D_psi (C(nu) couples sway; small here). No GPS needed.
  Mb3dParams params;
  Mb3dFilter filter(params);
  Mb3dFilter::StateVector x = Mb3dFilter::StateVector::Zero();
  filter.initialize(0.0, x, Mb3dFilter::Covariance::Identity());
  ThrustSample cmd;
  cmd.stamp = 0.0;
  cmd.thrust = {40.0, 40.0};
  filter.processThrust(cmd);
  for (int k = 1; k <= 60; ++k) {  // re-command every second (command timeout 1 s)
    cmd.stamp = k;
    filter.processThrust(cmd);
  }
  EXPECT_NEAR(filter.x()(Mb3dFilter::kLinVel), 80.0 / 80.0, 1e-6);
  EXPECT_NEAR(filter.x()(Mb3dFilter::kAngVel + 2), 0.0, 1e-12);
  Mb3dFilter turning(params);
  turning.initialize(0.0, x, Mb3dFilter::Covariance::Identity());
  cmd.thrust = {10.0, -10.0};
  for (int k = 0; k <= 30; ++k) {
    cmd.stamp = k;
    turning.processThrust(cmd);
  }
  EXPECT_NEAR(turning.x()(Mb3dFilter::kAngVel + 2), 10.0 / 200.0, 1e-6);  // to starboard (+r)
  EXPECT_NEAR(turning.x()(Mb3dFilter::kLinVel), 0.0, 1e-9);
}

}  // namespace
}  // namespace asv_estimation
