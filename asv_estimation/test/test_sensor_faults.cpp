// Sensor faults on the simulated windy mission (asv_simulation's library in memory, the scenario
// of test_regression_sim with the laser off), through EstimatorAdapter with the shipped configs,
// for the three filters. Each fault is injected by editing the simulated sample streams:
//   - GPS outage of 60 s,
//   - IMU dropout of 2 s,
//   - compass stuck at its last reading for 60 s,
// and judged against /ground_truth/odometry with the bounds stated at each test. The faults sit
// around the first turn of the mission (about 60 deg to port at t = 55-65 s), where they hurt.
#include <asv_msgs/CompassHeading.h>
#include <asv_msgs/ThrusterCommand.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "asv_estimation/ros/estimator_adapter.h"
#include "asv_simulation/samples.h"
#include "asv_simulation/scenario.h"
#include "asv_simulation/simulator.h"

namespace asv_estimation {
namespace {

namespace sim = asv_simulation;

constexpr double kDurationS = 200.0;  // [s] simulated mission
constexpr double kRadToDeg = 180.0 / M_PI;

// Fault windows [s of simulated time].
constexpr double kGpsOutageStartS = 60.0, kGpsOutageEndS = 120.0;
constexpr double kImuDropoutStartS = 56.0, kImuDropoutEndS = 58.0;
constexpr double kCompassStuckStartS = 45.0, kCompassStuckEndS = 105.0;

/// A simulated message as it reaches the estimator (arrival = max(true time, stamp), as in the
/// bag writer), with the true time of the measurement for the fault windows.
struct Message {
  Sensor sensor = Sensor::kImu;
  double arrival_s = 0.0, true_time_s = 0.0;
  sensor_msgs::Imu imu;
  sensor_msgs::NavSatFix gps;
  asv_msgs::CompassHeading compass;
  asv_msgs::ThrusterCommand thrust;
};

struct Mission {
  double epoch_s = 0.0;  // [s] Unix time of simulated t = 0
  std::vector<Message> messages;
  std::vector<sim::StaticTransform> mounts;
  std::vector<sim::GroundTruthSample> truth;  // in stamp order
};

ros::Time stampOf(double epoch_s, double t) {
  ros::Time s;
  s.fromSec(epoch_s + t);
  return s;
}

geometry_msgs::Vector3 vectorMsg(const Eigen::Vector3d& v) {
  geometry_msgs::Vector3 m;
  m.x = v.x();
  m.y = v.y();
  m.z = v.z();
  return m;
}

const Mission& mission() {
  static const Mission m = [] {
    sim::Scenario scenario =
        sim::loadScenarioFile(std::string(ASV_SCENARIO_DIR) + "/windy_waves.yaml");
    scenario.laser.enabled = false;  // the estimators use no laser
    sim::RecordingSink sink;
    sim::Simulator simulator(scenario);
    simulator.run(kDurationS, &sink);
    Mission out;
    out.epoch_s = static_cast<double>(scenario.start_epoch_unix_s);
    out.mounts = sink.transforms;
    out.truth = sink.ground_truth;
    std::sort(out.truth.begin(), out.truth.end(),
              [](const sim::GroundTruthSample& a, const sim::GroundTruthSample& b) {
                return a.time.stamp_s < b.time.stamp_s;
              });
    auto add = [&out](Message msg, const sim::SampleTime& t) {
      msg.arrival_s = std::max(t.true_time_s, t.stamp_s);
      msg.true_time_s = t.true_time_s;
      out.messages.push_back(std::move(msg));
    };
    for (const sim::ImuSample& s : sink.imu) {
      Message msg;
      msg.sensor = Sensor::kImu;
      msg.imu.header.stamp = stampOf(out.epoch_s, s.time.stamp_s);
      msg.imu.header.frame_id = "imu_link";
      msg.imu.orientation_covariance[0] = -1.0;
      msg.imu.angular_velocity = vectorMsg(s.angular_velocity_radps);
      msg.imu.linear_acceleration = vectorMsg(s.specific_force_mps2);
      add(msg, s.time);
    }
    for (const sim::GpsSample& s : sink.gps) {
      Message msg;
      msg.sensor = Sensor::kGps;
      msg.gps.header.stamp = stampOf(out.epoch_s, s.time.stamp_s);
      msg.gps.header.frame_id = "gps_antenna";
      msg.gps.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
      msg.gps.latitude = s.latitude_deg;
      msg.gps.longitude = s.longitude_deg;
      msg.gps.altitude = s.altitude_m;
      for (int i = 0; i < 3; ++i)
        msg.gps.position_covariance[4 * i] = s.position_variance_enu_m2(i);
      msg.gps.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
      add(msg, s.time);
    }
    for (const sim::CompassSample& s : sink.compass) {
      Message msg;
      msg.sensor = Sensor::kCompass;
      msg.compass.header.stamp = stampOf(out.epoch_s, s.time.stamp_s);
      msg.compass.header.frame_id = "compass_link";
      msg.compass.heading = s.heading_rad;
      msg.compass.variance = s.variance_rad2;
      msg.compass.true_north = s.true_north;
      add(msg, s.time);
    }
    for (const sim::ThrusterCommandSample& s : sink.thruster_commands) {
      Message msg;
      msg.sensor = Sensor::kThrusters;
      msg.thrust.header.stamp = stampOf(out.epoch_s, s.time.stamp_s);
      msg.thrust.header.frame_id = "base_link";
      msg.thrust.names = s.names;
      msg.thrust.thrust = s.thrust_n;
      add(msg, s.time);
    }
    std::stable_sort(out.messages.begin(), out.messages.end(),
                     [](const Message& a, const Message& b) { return a.arrival_s < b.arrival_s; });
    return out;
  }();
  return m;
}

EstimatorAdapter::MountLookup mountLookup(const std::vector<sim::StaticTransform>& mounts) {
  return [mounts](const std::string& base, const std::string& frame, Eigen::Quaterniond* q,
                  Eigen::Vector3d* t, std::string* error) {
    for (const sim::StaticTransform& m : mounts) {
      if (m.parent_frame == base && m.child_frame == frame) {
        *q = m.rotation;
        *t = m.translation_m;
        return true;
      }
    }
    *error = "no mounting of " + frame;
    return false;
  };
}

/// Error of one odometry message against the ground truth at its stamp.
struct Sample {
  double t = 0.0;            // [s] simulated time of the stamp
  double position_m = 0.0;   // [m] horizontal error
  double sigma_m = 0.0;      // [m] sqrt of the largest eigenvalue of the reported 2x2 covariance
  double mahalanobis = 0.0;  // [-] sqrt(e^T P^-1 e), horizontal
  double heading_rad = 0.0;  // [rad] |yaw error|
  double tilt_rad = 0.0;     // [rad] angle between the estimated and true up axes
};

double yawOf(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  return std::atan2(r(1, 0), r(0, 0));
}

struct Result {
  std::vector<Sample> samples;
  std::array<SensorCounters, kSensorCount> counters_before_fault;
  std::array<SensorCounters, kSensorCount> counters_after_fault;
  std::array<SensorCounters, kSensorCount> counters_at_end;
  std::uint64_t resets = 0;
  std::uint64_t divergences = 0;  // a fault the filter rides out is no divergence
  bool finite = true;
};

/// Runs one filter over the mission; `edit` may drop (return false) or change a message.
Result runFilter(const std::string& kind, const std::function<bool(Message*)>& edit,
                 double fault_start_s, double fault_end_s) {
  const Mission& m = mission();
  EstimatorAdapter adapter(kind, std::string(ASV_ESTIMATION_CONFIG_DIR) + "/" + kind + ".yaml",
                           mountLookup(m.mounts));
  Result result;
  bool before_taken = false, after_taken = false;
  auto snapshot = [&adapter](std::array<SensorCounters, kSensorCount>* out) {
    for (std::size_t s = 0; s < kSensorCount; ++s)
      (*out)[s] = adapter.filter().counters(static_cast<Sensor>(s));
  };
  std::size_t truth_index = 0;
  for (const Message& original : m.messages) {
    if (!before_taken && original.true_time_s >= fault_start_s) {
      snapshot(&result.counters_before_fault);
      before_taken = true;
    }
    if (!after_taken && original.true_time_s >= fault_end_s) {
      snapshot(&result.counters_after_fault);
      after_taken = true;
    }
    Message msg = original;
    if (!edit(&msg)) continue;
    switch (msg.sensor) {
      case Sensor::kImu:
        adapter.onImu(msg.imu);
        break;
      case Sensor::kGps:
        adapter.onGps(msg.gps);
        break;
      case Sensor::kCompass:
        adapter.onCompass(msg.compass);
        break;
      case Sensor::kThrusters:
        adapter.onThrust(msg.thrust);
        break;
      case Sensor::kMapFix:  // the synthetic runs hold no map fixes
        break;
    }
    const nav_msgs::OdometryPtr odom = adapter.takeOdometry();
    if (!odom) continue;
    const double t = odom->header.stamp.toSec() - m.epoch_s;
    while (truth_index + 1 < m.truth.size() &&
           std::abs(m.truth[truth_index + 1].time.stamp_s - t) <=
               std::abs(m.truth[truth_index].time.stamp_s - t)) {
      ++truth_index;
    }
    const sim::GroundTruthSample& truth = m.truth[truth_index];
    const Eigen::Vector2d e(odom->pose.pose.position.x - truth.position_map_m.x(),
                            odom->pose.pose.position.y - truth.position_map_m.y());
    Eigen::Matrix2d p;
    p << odom->pose.covariance[0], odom->pose.covariance[1], odom->pose.covariance[6],
        odom->pose.covariance[7];
    const Eigen::Quaterniond q(odom->pose.pose.orientation.w, odom->pose.pose.orientation.x,
                               odom->pose.pose.orientation.y, odom->pose.pose.orientation.z);
    Sample s;
    s.t = t;
    s.position_m = e.norm();
    s.sigma_m =
        std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(p).eigenvalues().maxCoeff());
    s.mahalanobis = std::sqrt(e.dot(p.inverse() * e));
    s.heading_rad =
        std::abs(std::remainder(yawOf(q) - yawOf(truth.orientation_map_base), 2.0 * M_PI));
    const Eigen::Vector3d up_est = q * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d up_true = truth.orientation_map_base * Eigen::Vector3d::UnitZ();
    s.tilt_rad = std::acos(std::min(1.0, up_est.dot(up_true)));
    if (!std::isfinite(s.position_m) || !std::isfinite(s.sigma_m) || !std::isfinite(s.heading_rad))
      result.finite = false;
    result.samples.push_back(s);
  }
  result.resets = adapter.filter().resets();
  result.divergences = adapter.filter().divergences();
  snapshot(&result.counters_at_end);
  return result;
}

/// Maximum of a field over the samples with t in [from, to).
double maxOver(const Result& r, double from, double to, double Sample::*field) {
  double m = 0.0;
  for (const Sample& s : r.samples)
    if (s.t >= from && s.t < to) m = std::max(m, s.*field);
  return m;
}

/// The run without a fault, for the "recovered" comparisons (cached per filter).
const Result& cleanRun(const std::string& kind) {
  static std::map<std::string, Result> runs;
  auto it = runs.find(kind);
  if (it == runs.end())
    it = runs.emplace(kind, runFilter(
                                kind, [](Message*) { return true; }, 0.0, 0.0))
             .first;
  return it->second;
}

/// Sample nearest to t.
const Sample& at(const Result& r, double t) {
  const Sample* best = &r.samples.front();
  for (const Sample& s : r.samples)
    if (std::abs(s.t - t) < std::abs(best->t - t)) best = &s;
  return *best;
}

class SensorFaults : public ::testing::TestWithParam<std::string> {};

// GPS outage of 60 s at the first turn. Bounds: position error during the outage <= 250 m for
// IC (IMU-only dead reckoning: 0.5 a t^2 with the residual accelerometer bias and tilt) and
// <= 80 m for MB3D/MBCF (the model drifts with the wind); the reported 1-sigma grows at least
// 10x (IC) / 5x (MB3D, MBCF); the error stays inside 3 sigma for every filter (horizontal
// Mahalanobis distance <= 3: MB3D/MBCF carry the damping errors and the GPS offset with their
// uncertainty through the outage); 10-20 s after the return the error is within the
// pre-outage level (max <= max over 30-60 s + 0.5 m), and from 10 s after the return to the end
// within the run without the fault (max <= clean max + 0.5 m). The model-based filters come back
// only because a run of gated fixes re-acquires the GPS (Estimator::gateGps).
TEST_P(SensorFaults, GpsOutageOf60s) {
  const std::string kind = GetParam();
  const Result r = runFilter(
      kind,
      [](Message* m) {
        return !(m->sensor == Sensor::kGps && m->true_time_s >= kGpsOutageStartS &&
                 m->true_time_s < kGpsOutageEndS);
      },
      kGpsOutageStartS, kGpsOutageEndS);
  const Result& clean = cleanRun(kind);
  ASSERT_TRUE(r.finite);
  EXPECT_EQ(r.resets, 0u);
  EXPECT_EQ(r.divergences, 0u);
  const double pre_max = maxOver(r, 30.0, kGpsOutageStartS, &Sample::position_m);
  const double pre_sigma = at(r, kGpsOutageStartS - 0.1).sigma_m;
  const double outage_max = maxOver(r, kGpsOutageStartS, kGpsOutageEndS, &Sample::position_m);
  const double end_sigma = at(r, kGpsOutageEndS - 0.1).sigma_m;
  const double mahalanobis_max = maxOver(r, kGpsOutageStartS, kGpsOutageEndS, &Sample::mahalanobis);
  const double recovered_from = kGpsOutageEndS + 10.0;
  const double after_max = maxOver(r, recovered_from, kDurationS, &Sample::position_m);
  const double clean_after_max = maxOver(clean, recovered_from, kDurationS, &Sample::position_m);
  const double ten_s_max = maxOver(r, recovered_from, recovered_from + 10.0, &Sample::position_m);
  const std::size_t gps = static_cast<std::size_t>(Sensor::kGps);
  const std::uint64_t gated_after_return =
      r.counters_at_end[gps].rejected_gate - r.counters_after_fault[gps].rejected_gate;
  std::printf(
      "[%s] GPS outage %.0f-%.0f s: error before max %.2f m (sigma %.2f m); during max "
      "%.2f m, sigma at the end %.2f m, max Mahalanobis %.2f; 10-20 s after the return "
      "max %.2f m; from 10 s after it to the end max %.2f m (without the fault %.2f m); "
      "fixes gated after the return %llu\n",
      kind.c_str(), kGpsOutageStartS, kGpsOutageEndS, pre_max, pre_sigma, outage_max, end_sigma,
      mahalanobis_max, ten_s_max, after_max, clean_after_max,
      static_cast<unsigned long long>(gated_after_return));
  const bool ic = kind == "ic";
  EXPECT_LT(outage_max, ic ? 250.0 : 80.0);
  EXPECT_GT(end_sigma, (ic ? 10.0 : 5.0) * pre_sigma);
  EXPECT_LE(mahalanobis_max, 3.0);
  EXPECT_LE(ten_s_max, pre_max + 0.5);
  EXPECT_LE(after_max, clean_after_max + 0.5);
}

// IMU dropout of 2 s in the turn. Bounds, from the dropout to 12 s later: tilt <= 20 deg,
// heading <= 20 deg, position <= 10 m (IC and MBCF hold the last rates or the attitude over the
// gap while the waves rock the boat by ~5 deg/s and it turns at ~7 deg/s); no reset; from 30 s
// after it to the end the tilt is within 1 deg and the heading within 1 deg of the run without
// the fault (max over the window).
TEST_P(SensorFaults, ImuDropoutOf2s) {
  const std::string kind = GetParam();
  const Result r = runFilter(
      kind,
      [](Message* m) {
        return !(m->sensor == Sensor::kImu && m->true_time_s >= kImuDropoutStartS &&
                 m->true_time_s < kImuDropoutEndS);
      },
      kImuDropoutStartS, kImuDropoutEndS);
  const Result& clean = cleanRun(kind);
  ASSERT_TRUE(r.finite);
  EXPECT_EQ(r.resets, 0u);
  EXPECT_EQ(r.divergences, 0u);
  const double window_end = kImuDropoutEndS + 10.0;
  const double during_tilt = maxOver(r, kImuDropoutStartS, window_end, &Sample::tilt_rad);
  const double during_heading = maxOver(r, kImuDropoutStartS, window_end, &Sample::heading_rad);
  const double during_pos = maxOver(r, kImuDropoutStartS, window_end, &Sample::position_m);
  const double clean_tilt = maxOver(clean, kImuDropoutStartS, window_end, &Sample::tilt_rad);
  const double clean_heading = maxOver(clean, kImuDropoutStartS, window_end, &Sample::heading_rad);
  const double recovered_from = kImuDropoutEndS + 30.0;
  const double after_tilt = maxOver(r, recovered_from, kDurationS, &Sample::tilt_rad);
  const double after_heading = maxOver(r, recovered_from, kDurationS, &Sample::heading_rad);
  const double clean_after_tilt = maxOver(clean, recovered_from, kDurationS, &Sample::tilt_rad);
  const double clean_after_heading =
      maxOver(clean, recovered_from, kDurationS, &Sample::heading_rad);
  const double mid_tilt = maxOver(r, window_end, recovered_from, &Sample::tilt_rad);
  std::printf(
      "[%s] IMU dropout %.0f-%.0f s: in the 12 s from it tilt %.2f deg (without the "
      "fault %.2f), heading %.2f deg (%.2f), position %.2f m; 12-32 s after it tilt %.2f "
      "deg; from 30 s after it tilt %.2f deg (%.2f), heading %.2f deg (%.2f)\n",
      kind.c_str(), kImuDropoutStartS, kImuDropoutEndS, during_tilt * kRadToDeg,
      clean_tilt * kRadToDeg, during_heading * kRadToDeg, clean_heading * kRadToDeg, during_pos,
      mid_tilt * kRadToDeg, after_tilt * kRadToDeg, clean_after_tilt * kRadToDeg,
      after_heading * kRadToDeg, clean_after_heading * kRadToDeg);
  const double deg = M_PI / 180.0;
  EXPECT_LT(during_tilt, 20.0 * deg);
  EXPECT_LT(during_heading, 20.0 * deg);
  EXPECT_LT(during_pos, 10.0);
  EXPECT_LE(after_tilt, clean_after_tilt + 1.0 * deg);
  EXPECT_LE(after_heading, clean_after_heading + 1.0 * deg);
}

// Compass stuck at its last reading for 60 s while the boat turns by ~80 deg. The gate limits
// what a stuck compass can do: a reading is fused only while it lies within the gate of the
// heading the gyro carries, so the heading error stays at the gate width plus the pull of the
// readings that pass it. Bounds: heading error <= 10 deg during the fault; at least 2/3 of the
// stuck readings gated (MBCF, which re-acquires a compass after 10 gated readings, never does so
// on repeated identical readings); from 10 s after the fault to the end the heading is within
// 1 deg of the run without the fault (max over the window).
TEST_P(SensorFaults, CompassStuckFor60s) {
  const std::string kind = GetParam();
  double stuck_heading = std::numeric_limits<double>::quiet_NaN();
  for (const Message& m : mission().messages)
    if (m.sensor == Sensor::kCompass && m.true_time_s < kCompassStuckStartS)
      stuck_heading = m.compass.heading;
  ASSERT_TRUE(std::isfinite(stuck_heading));
  int stuck_readings = 0;
  const Result r = runFilter(
      kind,
      [stuck_heading, &stuck_readings](Message* m) {
        if (m->sensor == Sensor::kCompass && m->true_time_s >= kCompassStuckStartS &&
            m->true_time_s < kCompassStuckEndS) {
          m->compass.heading = stuck_heading;
          ++stuck_readings;
        }
        return true;
      },
      kCompassStuckStartS, kCompassStuckEndS);
  const Result& clean = cleanRun(kind);
  ASSERT_TRUE(r.finite);
  EXPECT_EQ(r.resets, 0u);
  EXPECT_EQ(r.divergences, 0u);
  const std::size_t compass = static_cast<std::size_t>(Sensor::kCompass);
  const std::uint64_t gated = r.counters_after_fault[compass].rejected_gate -
                              r.counters_before_fault[compass].rejected_gate;
  const double during_heading =
      maxOver(r, kCompassStuckStartS, kCompassStuckEndS, &Sample::heading_rad);
  const double clean_heading =
      maxOver(clean, kCompassStuckStartS, kCompassStuckEndS, &Sample::heading_rad);
  const double recovered_from = kCompassStuckEndS + 10.0;
  const double after_heading = maxOver(r, recovered_from, kDurationS, &Sample::heading_rad);
  const double clean_after_heading =
      maxOver(clean, recovered_from, kDurationS, &Sample::heading_rad);
  std::printf(
      "[%s] compass stuck %.0f-%.0f s: heading error max during %.2f deg (without the "
      "fault %.2f), from 10 s after %.2f deg (%.2f); stuck readings gated %llu of %d\n",
      kind.c_str(), kCompassStuckStartS, kCompassStuckEndS, during_heading * kRadToDeg,
      clean_heading * kRadToDeg, after_heading * kRadToDeg, clean_after_heading * kRadToDeg,
      static_cast<unsigned long long>(gated), stuck_readings);
  const double deg = M_PI / 180.0;
  EXPECT_LT(during_heading, 10.0 * deg);
  EXPECT_GE(3 * gated, 2u * static_cast<std::uint64_t>(stuck_readings));
  EXPECT_LE(after_heading, clean_after_heading + 1.0 * deg);
}

INSTANTIATE_TEST_SUITE_P(AllFilters, SensorFaults, ::testing::Values("ic", "mb3d", "mbcf"));

TEST(SensorFaultsSetup, TheFaultsHitTheFirstTurn) {
  // The faults must hit a manoeuvre, or they prove little: the true heading changes by more than
  // 45 deg inside the compass window and by more than 5 deg inside the IMU dropout.
  const Mission& m = mission();
  auto yaw_at = [&m](double t) {
    const sim::GroundTruthSample* best = &m.truth.front();
    for (const auto& s : m.truth)
      if (std::abs(s.time.stamp_s - t) < std::abs(best->time.stamp_s - t)) best = &s;
    return yawOf(best->orientation_map_base);
  };
  double lo = M_PI, hi = -M_PI;
  for (double t = kCompassStuckStartS; t < kCompassStuckEndS; t += 0.5) {
    lo = std::min(lo, yaw_at(t));
    hi = std::max(hi, yaw_at(t));
  }
  std::printf("true yaw range in the compass window %.1f deg, change in the IMU dropout %.1f deg\n",
              (hi - lo) * kRadToDeg,
              std::abs(yaw_at(kImuDropoutEndS) - yaw_at(kImuDropoutStartS)) * kRadToDeg);
  EXPECT_GT(hi - lo, 45.0 * M_PI / 180.0);
  EXPECT_GT(std::abs(yaw_at(kImuDropoutEndS) - yaw_at(kImuDropoutStartS)), 5.0 * M_PI / 180.0);
}

}  // namespace
}  // namespace asv_estimation
