// Reorder buffer, rejection counters, gating and configuration errors.
#include "asv_estimation/ic_filter.h"
#include "asv_estimation/mb3d_filter.h"
#include "asv_estimation/mbcf_filter.h"
#include "asv_estimation/so3.h"
#include "scenario.h"

#include <asv_common/strict_config.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

namespace asv_estimation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// An IC filter initialized at the constant-turn truth with 3 s of data.
struct IcFixture : ::testing::Test {
  test::SensorSimulator sim;
  test::Scenario sc = test::constantTurnScenario(3.0, &sim);
  IcParams params;
  std::unique_ptr<IcFilter> filter;
  void SetUp() override {
    params.frontend.gps_lever_arm_frd = sim.lever_frd;
    filter.reset(new IcFilter(params));
    for (const auto& e : sc.events) test::feed(filter.get(), e);
    ASSERT_TRUE(filter->initialized());
  }
  const SensorCounters& c(Sensor s) const { return filter->counters(s); }
};

TEST_F(IcFixture, RejectsNanAbsurdAndBadCovarianceAsInvalid) {
  const SensorCounters before_imu = c(Sensor::kImu);
  ImuSample imu;
  imu.stamp = 3.5;
  imu.specific_force_frd = Eigen::Vector3d(kNaN, 0.0, -9.8);
  EXPECT_FALSE(filter->addImu(imu));
  imu.specific_force_frd = Eigen::Vector3d(0.0, 0.0, -25.0 * 9.81);  // > 20 g
  EXPECT_FALSE(filter->addImu(imu));
  imu.specific_force_frd = Eigen::Vector3d(0.0, 0.0, -9.81);
  imu.angular_velocity_frd = Eigen::Vector3d(0.0, std::numeric_limits<double>::infinity(), 0.0);
  EXPECT_FALSE(filter->addImu(imu));
  imu.angular_velocity_frd = Eigen::Vector3d(0.0, 0.01, 0.0);
  imu.specific_force_frd = Eigen::Vector3d::Zero();  // an AHRS that leaves the field unset
  EXPECT_FALSE(filter->addImu(imu));
  EXPECT_EQ(c(Sensor::kImu).rejected_invalid, before_imu.rejected_invalid + 4);

  GpsSample gps = sc.events.back().gps;
  gps.stamp = 3.5;
  gps.covariance_ned = Eigen::Matrix3d::Zero();  // covariance <= 0
  EXPECT_FALSE(filter->addGps(gps));
  gps.covariance_ned = Eigen::Matrix3d::Identity();
  gps.has_fix = false;  // NO_FIX
  EXPECT_FALSE(filter->addGps(gps));
  gps.has_fix = true;
  gps.antenna_position_ned.x() = kNaN;
  EXPECT_FALSE(filter->addGps(gps));
  EXPECT_EQ(c(Sensor::kGps).rejected_invalid, 3u);

  CompassSample compass;
  compass.stamp = 3.5;
  compass.heading = kNaN;
  EXPECT_FALSE(filter->addCompass(compass));
  EXPECT_EQ(c(Sensor::kCompass).rejected_invalid, 1u);
  // None of them moved the state.
  EXPECT_TRUE(filter->state().position_ned.allFinite());
}

TEST_F(IcFixture, RejectsDuplicateAndTooOldStamps) {
  const ImuSample last = sc.events.back().imu;  // stamp 3.0, still in the 50 ms buffer
  EXPECT_FALSE(filter->addImu(last));           // duplicate
  EXPECT_EQ(c(Sensor::kImu).rejected_out_of_order, 1u);
  ImuSample old = last;
  old.stamp = 1.0;  // long released
  EXPECT_FALSE(filter->addImu(old));
  EXPECT_EQ(c(Sensor::kImu).rejected_out_of_order, 2u);
  GpsSample gps;
  gps.stamp = 2.0;
  EXPECT_FALSE(filter->addGps(gps));
  EXPECT_EQ(c(Sensor::kGps).rejected_out_of_order, 1u);
}

TEST_F(IcFixture, GatesGpsOutliers) {
  const std::uint64_t accepted = c(Sensor::kGps).accepted;
  const std::uint64_t gated = c(Sensor::kGps).rejected_gate;
  test::ConstantTurn turn;
  GpsSample gps = sim.gps(turn.at(3.03));
  gps.antenna_position_ned += Eigen::Vector3d(30.0, -20.0, 0.0);  // multipath jump
  const Eigen::Vector3d position_before = filter->state().position_ned;
  EXPECT_TRUE(filter->addGps(gps));  // valid message, queued
  filter->flush();
  EXPECT_EQ(c(Sensor::kGps).rejected_gate, gated + 1);
  EXPECT_EQ(c(Sensor::kGps).accepted, accepted);
  EXPECT_GT(c(Sensor::kGps).last_nis, params.frontend.gps_gate_chi2);
  ASSERT_EQ(c(Sensor::kGps).last_innovation.size(), 3u);
  EXPECT_NEAR(c(Sensor::kGps).last_innovation[0], 30.0, 3.0);
  EXPECT_LT((filter->state().position_ned - position_before).norm(), 0.2);  // not fused
}

TEST(Frontend, ReorderBufferMakesShuffledInputIdenticalToSortedInput) {
  test::SensorSimulator sim;
  const test::Scenario sc = test::fossenScenario(10.0, &sim);
  // Shuffle within windows of 4 messages (<= 30 ms < 50 ms buffer): arrival order differs.
  std::vector<test::Event> shuffled = sc.events;
  std::mt19937 rng(7);
  for (std::size_t i = 0; i + 4 < shuffled.size(); i += 4) {
    auto first = shuffled.begin() + static_cast<std::ptrdiff_t>(i);
    std::shuffle(first, first + 4, rng);
  }
  Mb3dParams params;
  params.frontend.gps_lever_arm_frd = sim.lever_frd;
  Mb3dFilter sorted_filter(params), shuffled_filter(params);
  for (const auto& e : sc.events) test::feed(&sorted_filter, e);
  for (const auto& e : shuffled) test::feed(&shuffled_filter, e);
  sorted_filter.flush();
  shuffled_filter.flush();
  // Equal stamps of different sensors are fused in a fixed sensor order: bit-identical result.
  EXPECT_LT((sorted_filter.x() - shuffled_filter.x()).cwiseAbs().maxCoeff(), 1e-9);
  for (std::size_t s = 0; s < kSensorCount; ++s) {
    EXPECT_EQ(shuffled_filter.counters(static_cast<Sensor>(s)).rejected_out_of_order, 0u);
  }
}

TEST(Frontend, MbcfCompassOutlierIsGatedButAPersistentOffsetIsReacquired) {
  test::SensorSimulator sim;
  const test::Scenario sc = test::fossenScenario(5.0, &sim);
  MbcfParams params;
  params.frontend.reorder_buffer_s = 0.0;
  MbcfFilter filter(params);
  for (const auto& e : sc.events) test::feed(&filter, e);
  ASSERT_TRUE(filter.initialized());
  const std::uint64_t gated = filter.counters(Sensor::kCompass).rejected_gate;
  const double true_heading = sc.truth(5.0).euler.z();
  // One wild heading (1 rad off): gated. Then the compass keeps saying 1 rad off (the CF is
  // wrong, e.g. it drifted during an outage): after 10 rejections it is followed again.
  // The compass correction enters the attitude with the IMU steps up to the next compass sample:
  // the IMU keeps coming, reading no rotation (the estimated bias) and the estimated gravity.
  auto stillImu = [&](double stamp) {
    ImuSample imu;
    imu.stamp = stamp;
    imu.angular_velocity_frd = filter.gyroBias();
    imu.specific_force_frd = filter.attitude().conjugate() * Eigen::Vector3d(0.0, 0.0, -9.81);
    filter.addImu(imu);
  };
  double t = 5.0;
  for (int k = 0; k < 12; ++k) {
    t += 0.1;
    CompassSample c;
    c.stamp = t;
    c.heading = wrapAngle(true_heading + 1.0 + 1e-3 * (k % 2));  // alive: readings differ
    c.variance = 4e-4;
    filter.addCompass(c);
    for (int i = 1; i <= 10; ++i) stillImu(t + 0.01 * i);
  }
  EXPECT_EQ(filter.counters(Sensor::kCompass).rejected_gate, gated + 10);
  // The two accepted ones turned the CF towards the compass (k_P k_c / 2 sin(1) 0.1 s each).
  const double yaw = eulerFromRotation(filter.attitude().toRotationMatrix()).z();
  EXPECT_GT(wrapAngle(yaw - true_heading), 0.05);
}

TEST(Frontend, MbcfNeverReacquiresAStuckCompass) {
  test::SensorSimulator sim;
  const test::Scenario sc = test::fossenScenario(5.0, &sim);
  MbcfParams params;
  params.frontend.reorder_buffer_s = 0.0;
  MbcfFilter filter(params);
  for (const auto& e : sc.events) test::feed(&filter, e);
  ASSERT_TRUE(filter.initialized());
  const std::uint64_t gated = filter.counters(Sensor::kCompass).rejected_gate;
  const double true_heading = sc.truth(5.0).euler.z();
  const double yaw_before = eulerFromRotation(filter.attitude().toRotationMatrix()).z();
  // A frozen compass 1 rad off repeats the same reading: gated every time, the CF untouched.
  double t = 5.0;
  for (int k = 0; k < 30; ++k) {
    t += 0.1;
    CompassSample c;
    c.stamp = t;
    c.heading = wrapAngle(true_heading + 1.0);
    c.variance = 4e-4;
    filter.addCompass(c);
  }
  EXPECT_EQ(filter.counters(Sensor::kCompass).rejected_gate, gated + 30);
  const double yaw = eulerFromRotation(filter.attitude().toRotationMatrix()).z();
  EXPECT_LT(std::abs(wrapAngle(yaw - yaw_before)), 1e-3);
}

TEST(Frontend, GpsIsReacquiredAfterARunOfGatedFixes) {
  // After an outage the filter may be far off with a small covariance; a persistent GPS offset
  // is then followed again after kGpsReacquireAfterGated gated fixes instead of being locked out.
  test::SensorSimulator sim;
  const test::Scenario sc = test::fossenScenario(6.0, &sim);
  Mb3dParams params;
  params.frontend.gps_lever_arm_frd = sim.lever_frd;
  params.frontend.reorder_buffer_s = 0.0;
  Mb3dFilter filter(params);
  const Eigen::Vector3d offset(25.0, -10.0, 0.0);  // [m] where the boat really is, seen late
  std::uint64_t gated_before = 0;
  for (const auto& e : sc.events) {
    if (e.sensor == Sensor::kGps && e.stamp > 3.0) {
      if (gated_before == 0) gated_before = filter.counters(Sensor::kGps).rejected_gate + 1;
      GpsSample g = e.gps;
      g.antenna_position_ned += offset;
      filter.addGps(g);
    } else {
      test::feed(&filter, e);
    }
  }
  ASSERT_GT(gated_before, 0u);
  EXPECT_EQ(filter.counters(Sensor::kGps).rejected_gate,
            gated_before - 1 + static_cast<std::uint64_t>(Estimator::kGpsReacquireAfterGated - 1));
  const Eigen::Vector3d error = filter.state().position_ned - (sc.truth(6.0).position_ned + offset);
  EXPECT_LT(error.head<2>().norm(), 1.0);
}

TEST(Frontend, CorruptConfigurationFileIsAClearError) {
  EXPECT_THROW(asv_common::StrictConfig::fromString("model: [1, 2", "corrupt"),
               asv_common::ConfigError);
  EXPECT_THROW(asv_common::StrictConfig::fromFile("/nonexistent/mb3d.yaml"),
               asv_common::ConfigError);
}

TEST(Frontend, ForwardTimeJumpResetsAndReinitializes) {
  test::SensorSimulator sim;
  const test::Scenario sc = test::constantTurnScenario(3.0, &sim);
  IcParams params;
  IcFilter filter(params);
  for (const auto& e : sc.events) test::feed(&filter, e);
  ASSERT_TRUE(filter.initialized());
  // A bag played after a pause: the first measurements of the new timeline are held back until
  // kTimelineConfirmations of them agree, then the filter restarts there.
  ImuSample late = sc.events.back().imu;
  late.stamp += 100.0;
  for (int k = 1; k < Estimator::kTimelineConfirmations; ++k) {
    EXPECT_FALSE(filter.addImu(late));
    late.stamp += 0.01;
  }
  EXPECT_EQ(filter.resets(), 0u);
  EXPECT_TRUE(filter.initialized());
  EXPECT_TRUE(filter.addImu(late));
  EXPECT_EQ(filter.resets(), 1u);
  EXPECT_FALSE(filter.initialized());
  EXPECT_EQ(filter.counters(Sensor::kImu).rejected_out_of_order,
            static_cast<std::uint64_t>(Estimator::kTimelineConfirmations - 1));
}

TEST(Frontend, OneStrayStampHoursAheadIsRejectedAndDoesNotMoveTheTimeline) {
  test::SensorSimulator sim;
  const test::Scenario sc = test::constantTurnScenario(3.0, &sim);
  IcFilter filter{IcParams()};
  for (const auto& e : sc.events) test::feed(&filter, e);
  ASSERT_TRUE(filter.initialized());
  ImuSample stray = sc.events.back().imu;
  stray.stamp += 3.0 * 3600.0;
  EXPECT_FALSE(filter.addImu(stray));
  EXPECT_EQ(filter.counters(Sensor::kImu).rejected_out_of_order, 1u);
  // The next in-timeline sample is fused as if the stray one had never come.
  ImuSample next = sc.events.back().imu;
  next.stamp += 0.01;
  EXPECT_TRUE(filter.addImu(next));
  filter.flush();
  EXPECT_EQ(filter.resets(), 0u);
  EXPECT_NEAR(filter.state().stamp, next.stamp, 1e-12);
}

TEST(Frontend, RejectsThrustOfWrongSizeOrAbsurdValue) {
  Mb3dFilter filter{Mb3dParams()};
  ThrustSample t;
  t.stamp = 1.0;
  t.thrust = {10.0};  // two thrusters configured
  EXPECT_FALSE(filter.addThrust(t));
  t.thrust = {10.0, 1e6};
  EXPECT_FALSE(filter.addThrust(t));
  t.thrust = {10.0, kNaN};
  EXPECT_FALSE(filter.addThrust(t));
  EXPECT_EQ(filter.counters(Sensor::kThrusters).rejected_invalid, 3u);
  t.thrust = {10.0, 10.0};
  EXPECT_TRUE(filter.addThrust(t));
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Config, ShippedFilesLoadCompletely) {
  for (const std::string name : {"ic", "mb3d", "mbcf"}) {
    asv_common::StrictConfig c = asv_common::StrictConfig::fromFile(
        std::string(ASV_ESTIMATION_CONFIG_DIR) + "/" + name + ".yaml");
    if (name == "ic") {
      const IcParams p = loadIcParams(c);
      EXPECT_DOUBLE_EQ(p.gyro_noise_density, 0.002);
      EXPECT_NEAR(p.frontend.gps_lever_arm_frd.z(), -0.5, 1e-12);  // 0.5 m up (FLU) = -0.5 FRD
    } else if (name == "mb3d") {
      const Mb3dParams p = loadMb3dParams(c);
      // Table 1 of the paper.
      EXPECT_DOUBLE_EQ(p.model.mass_kg, 155.0);
      EXPECT_DOUBLE_EQ(p.model.damping(1), 1000.0);
      EXPECT_DOUBLE_EQ(p.model.inertia_kgm2.z(), 190.0);
      EXPECT_DOUBLE_EQ(p.model.restoring_z, 600.0);
      ASSERT_EQ(p.model.thrusters.size(), 2u);
      EXPECT_NEAR(p.model.thrusters[0].position_frd.y(), -0.5, 1e-12);  // port = -y in FRD
      EXPECT_TRUE(p.damping_error.enabled);
      EXPECT_DOUBLE_EQ(p.damping_error.initial_std_kgps.y(), 500.0);
      EXPECT_TRUE(p.gps_offset.enabled);
      EXPECT_DOUBLE_EQ(p.gps_offset.time_constant_s, 300.0);
    } else {
      const MbcfParams p = loadMbcfParams(c);
      EXPECT_DOUBLE_EQ(p.k_p, 1.0);
      EXPECT_DOUBLE_EQ(p.damping_error.random_walk_kgps_per_sqrt_s.x(), 0.2);
      EXPECT_DOUBLE_EQ(p.gps_offset.horizontal_std_m, 1.5);
    }
    const OutputParams out = loadOutputParams(c);
    EXPECT_EQ(out.world_frame_id, "map");
    EXPECT_EQ(out.publish_tf, name == "mbcf");  // one TF publisher when run side by side
    EXPECT_NO_THROW(c.finish()) << name;
  }
}

TEST(Config, MissingUnknownAndOutOfRangeKeysAreNamed) {
  std::string text = readFile(std::string(ASV_ESTIMATION_CONFIG_DIR) + "/mb3d.yaml");
  ASSERT_FALSE(text.empty());
  auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t pos = text.find(from);
    ASSERT_NE(pos, std::string::npos) << from;
    text.replace(pos, from.size(), to);
  };
  replace("mass_kg: 155.0", "mass_kgg: 155.0");                       // typo: unknown + missing
  replace("integration_dt_s: 0.01", "integration_dt_s: 5.0");         // absurd step
  replace("min_damping_fraction: 0.1", "min_damping_fraction: 1.5");  // above 1
  replace("  time_constant_s: 300.0", "  correlation_s: 300.0");      // gps_offset typo
  asv_common::StrictConfig c = asv_common::StrictConfig::fromString(text, "mb3d-test");
  loadMb3dParams(c);
  try {
    c.finish();
    FAIL() << "finish() accepted a broken configuration";
  } catch (const asv_common::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("model.mass_kg"), std::string::npos) << what;
    EXPECT_NE(what.find("model.mass_kgg"), std::string::npos) << what;
    EXPECT_NE(what.find("model.integration_dt_s"), std::string::npos) << what;
    EXPECT_NE(what.find("damping_error.min_damping_fraction"), std::string::npos) << what;
    EXPECT_NE(what.find("gps_offset.time_constant_s"), std::string::npos) << what;
    EXPECT_NE(what.find("gps_offset.correlation_s"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace asv_estimation
