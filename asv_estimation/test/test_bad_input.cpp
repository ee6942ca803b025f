// Bad-input matrix, through EstimatorAdapter (the code path of the nodelets and the headless
// runner) with the shipped configurations, for the three filters: NaN/Inf in every field of every
// input message, NO_FIX and unusable GPS covariances, unknown thruster names, and stamps that are
// duplicated, out of order, stray, looped (bag loop) or jump forward by hours.
//
// Each case replaces messages of a synthetic Fossen run (test/synthetic.h, the filters' own model
// class with thrust and waves they do not know) once the filter has converged, then asserts:
// nothing throws, the state is finite with symmetric positive-definite covariances, the input is
// counted in the right counter of EstimatorStatus AND shown by the diagnostics the nodelet
// publishes, and after it good data bring the estimate back within a stated bound of the truth.
// A field the filter does not read must change nothing: the run is then bit-identical to the
// clean one.
#include "asv_estimation/frames.h"
#include "asv_estimation/ros/estimator_adapter.h"
#include "asv_estimation/ros/estimator_diagnostics.h"
#include "asv_estimation/so3.h"
#include "scenario.h"

#include <GeographicLib/LocalCartesian.hpp>

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <array>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace asv_estimation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEpochS = 1381399200.0;  // [s] 2013-10-10T10:00:00Z, stamps of the run
constexpr double kScenarioS = 30.0;       // [s] synthetic run
constexpr double kInjectS = 15.0;         // [s] first bad input (the filters have converged)
constexpr double kFinalWindowS = 2.0;     // [s] recovery is judged over the last 2 s
// Recovery bounds of every case, against the Fossen truth over the final window. The clean runs
// measure 0.2-0.5 m and < 1 deg (README / report); these leave room for a filter that had to
// restart (bag loop, timeline jump) with 15 s of data since.
constexpr double kMaxPositionErrorM = 1.5;                  // [m] horizontal
constexpr double kMaxHeadingErrorRad = 3.0 * M_PI / 180.0;  // [rad]
constexpr double kMaxTiltErrorRad = 2.0 * M_PI / 180.0;     // [rad]
const Eigen::Vector3d kGpsLeverFlu(0.3, 0.0, 0.5);  // [m] antenna in base_link = sim.lever_frd

std::string configFile(const std::string& kind) {
  return std::string(ASV_ESTIMATION_CONFIG_DIR) + "/" + kind + ".yaml";
}

/// One input message of the run, in scenario time t [s] (its stamp is kEpochS + t + offset).
struct Message {
  Sensor sensor = Sensor::kImu;
  double t = 0.0;
  sensor_msgs::Imu imu;
  sensor_msgs::NavSatFix gps;
  asv_msgs::CompassHeading compass;
  asv_msgs::ThrusterCommand thrust;
  void setStamp(double stamp_s) {
    ros::Time s;
    s.fromSec(stamp_s);
    imu.header.stamp = gps.header.stamp = compass.header.stamp = thrust.header.stamp = s;
  }
  double stamp() const {
    switch (sensor) {
      case Sensor::kImu:
        return imu.header.stamp.toSec();
      case Sensor::kGps:
        return gps.header.stamp.toSec();
      case Sensor::kCompass:
        return compass.header.stamp.toSec();
      case Sensor::kThrusters:
        return thrust.header.stamp.toSec();
      case Sensor::kMapFix:  // the synthetic runs hold no map fixes
        break;
    }
    return 0.0;
  }
};

/// The synthetic run as ROS messages, written the way the drivers write them (frames of
/// docs/conventions.md, NavSatFix with a diagonal ENU covariance, IMU without orientation).
struct SyntheticRun {
  test::Scenario scenario;
  std::vector<Message> messages;
};

const SyntheticRun& syntheticRun() {
  static const SyntheticRun run = [] {
    SyntheticRun r;
    test::SensorSimulator sim;
    r.scenario = test::fossenScenario(kScenarioS, &sim);
    const OutputParams datum;  // the shipped configs use the default datum (checked below)
    const GeographicLib::LocalCartesian local(datum.datum_latitude_deg, datum.datum_longitude_deg,
                                              datum.datum_height_m);
    for (const test::Event& e : r.scenario.events) {
      Message m;
      m.sensor = e.sensor;
      m.t = e.stamp;
      m.imu.header.frame_id = "imu_link";
      m.gps.header.frame_id = "gps_antenna";
      m.compass.header.frame_id = "compass_link";
      m.thrust.header.frame_id = "base_link";
      switch (e.sensor) {
        case Sensor::kImu: {
          m.imu.orientation_covariance[0] = -1.0;
          const Eigen::Vector3d w = frames::fluFromFrd(e.imu.angular_velocity_frd);
          const Eigen::Vector3d f = frames::fluFromFrd(e.imu.specific_force_frd);
          m.imu.angular_velocity.x = w.x();
          m.imu.angular_velocity.y = w.y();
          m.imu.angular_velocity.z = w.z();
          m.imu.linear_acceleration.x = f.x();
          m.imu.linear_acceleration.y = f.y();
          m.imu.linear_acceleration.z = f.z();
          for (int i = 0; i < 3; ++i) {
            m.imu.angular_velocity_covariance[4 * i] = sim.gyro_std * sim.gyro_std;
            m.imu.linear_acceleration_covariance[4 * i] = sim.accel_std * sim.accel_std;
          }
          break;
        }
        case Sensor::kGps: {
          const Eigen::Vector3d enu = frames::enuFromNed(e.gps.antenna_position_ned);
          local.Reverse(enu.x(), enu.y(), enu.z(), m.gps.latitude, m.gps.longitude, m.gps.altitude);
          m.gps.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
          m.gps.status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
          m.gps.position_covariance[0] = e.gps.covariance_ned(1, 1);  // east
          m.gps.position_covariance[4] = e.gps.covariance_ned(0, 0);  // north
          m.gps.position_covariance[8] = e.gps.covariance_ned(2, 2);  // up
          m.gps.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
          break;
        }
        case Sensor::kCompass:
          m.compass.heading = e.compass.heading;
          m.compass.variance = e.compass.variance;
          m.compass.true_north = true;
          break;
        case Sensor::kThrusters:
          m.thrust.names = {"port", "starboard"};
          m.thrust.thrust = e.thrust.thrust;
          break;
        case Sensor::kMapFix:
          break;
      }
      m.setStamp(kEpochS + m.t);
      r.messages.push_back(m);
    }
    return r;
  }();
  return run;
}

EstimatorAdapter::MountLookup mounts() {
  return [](const std::string&, const std::string& frame, Eigen::Quaterniond* q, Eigen::Vector3d* t,
            std::string* error) {
    *q = Eigen::Quaterniond::Identity();
    if (frame == "imu_link" || frame == "compass_link") {
      t->setZero();
      return true;
    }
    if (frame == "gps_antenna") {
      *t = kGpsLeverFlu;
      return true;
    }
    *error = "unknown frame " + frame;
    return false;
  };
}

void feed(EstimatorAdapter* adapter, const Message& m) {
  switch (m.sensor) {
    case Sensor::kImu:
      adapter->onImu(m.imu);
      break;
    case Sensor::kGps:
      adapter->onGps(m.gps);
      break;
    case Sensor::kCompass:
      adapter->onCompass(m.compass);
      break;
    case Sensor::kThrusters:
      adapter->onThrust(m.thrust);
      break;
    case Sensor::kMapFix:
      break;
  }
  adapter->takeOdometry();  // as the nodelet does after every message
}

bool symmetricPositiveDefinite(const Matrix6d& p) {
  const double scale = std::max(1e-300, p.cwiseAbs().maxCoeff());
  return p.allFinite() && (p - p.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale &&
         Eigen::LLT<Matrix6d>(p).info() == Eigen::Success && p.diagonal().minCoeff() > 0.0;
}

/// Finite state with SPD covariances; describes the first failure.
::testing::AssertionResult stateSound(const Estimator& filter) {
  if (!filter.initialized()) return ::testing::AssertionSuccess();
  const NavState s = filter.state();
  if (!std::isfinite(s.stamp) || !s.position_ned.allFinite() ||
      !s.orientation_ned_frd.coeffs().allFinite() || !s.velocity_frd.allFinite() ||
      !s.angular_velocity_frd.allFinite() || !s.gyro_bias_frd.allFinite()) {
    return ::testing::AssertionFailure() << "state not finite";
  }
  if (std::abs(s.orientation_ned_frd.norm() - 1.0) > 1e-9) {
    return ::testing::AssertionFailure() << "attitude quaternion not unit";
  }
  if (!symmetricPositiveDefinite(s.pose_covariance)) {
    return ::testing::AssertionFailure() << "pose covariance not SPD:\n" << s.pose_covariance;
  }
  if (!symmetricPositiveDefinite(s.twist_covariance)) {
    return ::testing::AssertionFailure() << "twist covariance not SPD:\n" << s.twist_covariance;
  }
  return ::testing::AssertionSuccess();
}

enum class Counter { kInvalid, kOutOfOrder, kIgnored, kRestart };

/// A bad input: what replaces the first message of `sensor` at or after kInjectS.
struct Case {
  std::string name;
  Sensor sensor;
  std::function<std::vector<Message>(const Message&)> replace;
  Counter counter;
  /// Only for kRestart: the rest of the run arrives on another timeline instead.
  std::function<void(const SyntheticRun&, std::vector<Message>*)> rest_of_run;
};

std::uint64_t counterOf(const SensorCounters& c, Counter which) {
  return which == Counter::kInvalid ? c.rejected_invalid : c.rejected_out_of_order;
}

const asv_msgs::SensorStatus* sensorStatus(const asv_msgs::EstimatorStatus& status, Sensor s) {
  for (const auto& entry : status.sensors)
    if (entry.sensor == sensorName(s)) return &entry;
  return nullptr;
}

std::string diagnosticValue(const diagnostic_updater::DiagnosticStatusWrapper& stat,
                            const std::string& key) {
  for (const auto& kv : stat.values)
    if (kv.key == key) return kv.value;
  return "<missing " + key + ">";
}

struct Errors {
  double position_m = 0.0, heading_rad = 0.0, tilt_rad = 0.0;  // maxima over the final window
};

/// Error of the estimate against the truth at the scenario time of its stamp.
void accumulateError(const Estimator& filter, const SyntheticRun& run, double timeline_offset_s,
                     Errors* errors) {
  const NavState s = filter.state();
  const test::Truth truth = run.scenario.truth(s.stamp - kEpochS - timeline_offset_s);
  const Eigen::Matrix3d r = s.orientation_ned_frd.toRotationMatrix();
  errors->position_m =
      std::max(errors->position_m, (s.position_ned - truth.position_ned).head<2>().norm());
  errors->heading_rad =
      std::max(errors->heading_rad, std::abs(wrapAngle(headingOf(r) - headingOf(truth.r_ned_frd))));
  errors->tilt_rad =
      std::max(errors->tilt_rad, std::acos(std::min(1.0, r.col(2).dot(truth.r_ned_frd.col(2)))));
}

// ---------------------------------------------------------------------------------------------
// The case table.

Case invalidField(const std::string& name, Sensor sensor, std::function<void(Message*)> corrupt,
                  Counter counter = Counter::kInvalid) {
  Case c;
  c.name = name;
  c.sensor = sensor;
  c.counter = counter;
  c.replace = [corrupt](const Message& original) {
    Message m = original;
    corrupt(&m);
    return std::vector<Message>{m};
  };
  return c;
}

/// The original message, then a copy of it with its stamp moved by `shift_s`.
Case extraStamp(const std::string& name, Sensor sensor, double shift_s, bool absolute = false) {
  Case c;
  c.name = name;
  c.sensor = sensor;
  c.counter = Counter::kOutOfOrder;
  c.replace = [shift_s, absolute](const Message& original) {
    Message copy = original;
    copy.setStamp(absolute ? shift_s : original.stamp() + shift_s);
    return std::vector<Message>{original, copy};
  };
  return c;
}

std::vector<Case> makeCases() {
  std::vector<Case> cases;
  const std::vector<std::pair<std::string, double>> bad_values = {{"nan", kNaN}, {"inf", kInf}};
  for (const auto& bv : bad_values) {
    const std::string v = bv.first;
    const double x = bv.second;
    // sensor_msgs/Imu: the rates and specific force are read, the rest is not.
    const char* axes[] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) {
      cases.push_back(invalidField("imu_angular_velocity_" + std::string(axes[i]) + "_" + v,
                                   Sensor::kImu, [i, x](Message* m) {
                                     double* f[] = {&m->imu.angular_velocity.x,
                                                    &m->imu.angular_velocity.y,
                                                    &m->imu.angular_velocity.z};
                                     *f[i] = x;
                                   }));
      cases.push_back(invalidField("imu_linear_acceleration_" + std::string(axes[i]) + "_" + v,
                                   Sensor::kImu, [i, x](Message* m) {
                                     double* f[] = {&m->imu.linear_acceleration.x,
                                                    &m->imu.linear_acceleration.y,
                                                    &m->imu.linear_acceleration.z};
                                     *f[i] = x;
                                   }));
    }
    const char* quaternion[] = {"x", "y", "z", "w"};
    for (int i = 0; i < 4; ++i) {
      cases.push_back(invalidField(
          "imu_orientation_" + std::string(quaternion[i]) + "_" + v + "_unread", Sensor::kImu,
          [i, x](Message* m) {
            double* f[] = {&m->imu.orientation.x, &m->imu.orientation.y, &m->imu.orientation.z,
                           &m->imu.orientation.w};
            *f[i] = x;
          },
          Counter::kIgnored));
    }
    for (int i = 0; i < 9; ++i) {
      const std::string n = std::to_string(i);
      cases.push_back(invalidField(
          "imu_orientation_covariance_" + n + "_" + v + "_unread", Sensor::kImu,
          [i, x](Message* m) { m->imu.orientation_covariance[i] = x; }, Counter::kIgnored));
      cases.push_back(invalidField(
          "imu_angular_velocity_covariance_" + n + "_" + v + "_unread", Sensor::kImu,
          [i, x](Message* m) { m->imu.angular_velocity_covariance[i] = x; }, Counter::kIgnored));
      cases.push_back(invalidField(
          "imu_linear_acceleration_covariance_" + n + "_" + v + "_unread", Sensor::kImu,
          [i, x](Message* m) { m->imu.linear_acceleration_covariance[i] = x; }, Counter::kIgnored));
    }
    // sensor_msgs/NavSatFix.
    cases.push_back(
        invalidField("gps_latitude_" + v, Sensor::kGps, [x](Message* m) { m->gps.latitude = x; }));
    cases.push_back(invalidField("gps_longitude_" + v, Sensor::kGps,
                                 [x](Message* m) { m->gps.longitude = x; }));
    cases.push_back(
        invalidField("gps_altitude_" + v, Sensor::kGps, [x](Message* m) { m->gps.altitude = x; }));
    for (int i = 0; i < 9; ++i) {
      // A full covariance is read entirely; with DIAGONAL_KNOWN only the diagonal is.
      cases.push_back(invalidField(
          "gps_covariance_known_" + std::to_string(i) + "_" + v, Sensor::kGps, [i, x](Message* m) {
            m->gps.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_KNOWN;
            m->gps.position_covariance[i] = x;
          }));
      const bool diagonal = i % 4 == 0;
      cases.push_back(invalidField(
          "gps_covariance_diagonal_known_" + std::to_string(i) + "_" + v +
              (diagonal ? "" : "_unread"),
          Sensor::kGps, [i, x](Message* m) { m->gps.position_covariance[i] = x; },
          diagonal ? Counter::kInvalid : Counter::kIgnored));
    }
    // asv_msgs/CompassHeading.
    cases.push_back(invalidField("compass_heading_" + v, Sensor::kCompass,
                                 [x](Message* m) { m->compass.heading = x; }));
    cases.push_back(invalidField("compass_variance_" + v, Sensor::kCompass,
                                 [x](Message* m) { m->compass.variance = x; }));
    // asv_msgs/ThrusterCommand (IC does not use thrust: unread there, see kIgnoredByIc).
    for (int i = 0; i < 2; ++i) {
      cases.push_back(invalidField("thrust_" + std::to_string(i) + "_" + v, Sensor::kThrusters,
                                   [i, x](Message* m) { m->thrust.thrust[i] = x; }));
    }
  }
  cases.push_back(invalidField("imu_linear_acceleration_absurd_25g", Sensor::kImu,
                               [](Message* m) { m->imu.linear_acceleration.z = 25.0 * 9.81; }));
  cases.push_back(invalidField("imu_angular_velocity_absurd_30radps", Sensor::kImu,
                               [](Message* m) { m->imu.angular_velocity.x = 30.0; }));
  cases.push_back(invalidField("compass_heading_absurd_100rad", Sensor::kCompass,
                               [](Message* m) { m->compass.heading = 100.0; }));
  cases.push_back(invalidField("gps_latitude_absurd_95deg", Sensor::kGps,
                               [](Message* m) { m->gps.latitude = 95.0; }));
  // A valid WGS84 fix 11 km from the datum (world_frame.max_datum_distance_m 5 km).
  cases.push_back(invalidField("gps_11km_from_the_datum", Sensor::kGps,
                               [](Message* m) { m->gps.latitude += 0.1; }));
  cases.push_back(invalidField("gps_no_fix", Sensor::kGps, [](Message* m) {
    m->gps.status.status = sensor_msgs::NavSatStatus::STATUS_NO_FIX;
  }));
  cases.push_back(invalidField("gps_covariance_zero", Sensor::kGps, [](Message* m) {
    for (double& c : m->gps.position_covariance) c = 0.0;
  }));
  cases.push_back(invalidField("gps_covariance_negative", Sensor::kGps,
                               [](Message* m) { m->gps.position_covariance[0] = -0.25; }));
  cases.push_back(invalidField("gps_covariance_unknown_type", Sensor::kGps, [](Message* m) {
    m->gps.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN;
  }));
  cases.push_back(invalidField("gps_covariance_known_asymmetric", Sensor::kGps, [](Message* m) {
    m->gps.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_KNOWN;
    m->gps.position_covariance[1] = 0.1;
  }));
  cases.push_back(invalidField("thrust_unknown_name", Sensor::kThrusters,
                               [](Message* m) { m->thrust.names[1] = "bow"; }));
  cases.push_back(invalidField("thrust_names_and_values_differ_in_length", Sensor::kThrusters,
                               [](Message* m) { m->thrust.thrust.push_back(10.0); }));
  // Stamps, for every sensor.
  for (Sensor s : {Sensor::kImu, Sensor::kGps, Sensor::kCompass, Sensor::kThrusters}) {
    const std::string n = sensorName(s);
    cases.push_back(extraStamp(n + "_duplicate", s, 0.0));
    cases.push_back(extraStamp(n + "_out_of_order_by_1s", s, -1.0));
    cases.push_back(extraStamp(n + "_stray_stamp_3h_ahead", s, 3.0 * 3600.0));
    cases.push_back(extraStamp(n + "_stray_stamp_3h_behind", s, -3.0 * 3600.0));
    cases.push_back(extraStamp(n + "_unset_stamp_zero", s, 0.0, true));
  }
  // The whole stream moves to another timeline.
  Case loop;
  loop.name = "bag_loop_back_to_start";
  loop.sensor = Sensor::kImu;
  loop.counter = Counter::kRestart;
  loop.replace = [](const Message& original) { return std::vector<Message>{original}; };
  loop.rest_of_run = [](const SyntheticRun& run, std::vector<Message>* rest) {
    *rest = run.messages;
  };
  cases.push_back(loop);
  Case jump = loop;
  jump.name = "timeline_jumps_3h_forward";
  jump.rest_of_run = [](const SyntheticRun&, std::vector<Message>* rest) {
    for (Message& m : *rest) m.setStamp(m.stamp() + 3.0 * 3600.0);
  };
  cases.push_back(jump);
  return cases;
}

const std::vector<Case>& cases() {
  static const std::vector<Case> all = makeCases();
  return all;
}

// ---------------------------------------------------------------------------------------------
// The runner.

struct RunResult {
  NavState state;
  std::array<SensorCounters, kSensorCount> counters;
  std::uint64_t resets = 0;
  std::uint64_t divergences = 0;
  Errors errors;
};

/// Feeds the synthetic run (the case injected when given) and checks the invariants on the way.
RunResult runFilter(const std::string& kind, const Case* c) {
  const SyntheticRun& run = syntheticRun();
  EstimatorAdapter adapter(kind, configFile(kind), mounts());
  EstimatorDiagnostics diagnostics;
  std::size_t inject = run.messages.size();
  if (c) {
    for (std::size_t i = 0; i < run.messages.size(); ++i) {
      if (run.messages[i].sensor == c->sensor && run.messages[i].t >= kInjectS) {
        inject = i;
        break;
      }
    }
  }
  const double clean_window_start = run.messages.back().t - kFinalWindowS;
  RunResult result;
  for (std::size_t i = 0; i < inject; ++i) {
    feed(&adapter, run.messages[i]);
    if (!c && run.messages[i].sensor == Sensor::kImu && run.messages[i].t >= clean_window_start)
      accumulateError(adapter.filter(), run, 0.0, &result.errors);
  }
  std::vector<Message> rest(run.messages.begin() + std::min(inject + 1, run.messages.size()),
                            run.messages.end());
  double timeline_offset_s = 0.0;
  if (c) {
    EXPECT_TRUE(adapter.filter().initialized());
    const Estimator& filter = adapter.filter();
    const std::array<SensorCounters, kSensorCount> before = {
        filter.counters(Sensor::kImu), filter.counters(Sensor::kGps),
        filter.counters(Sensor::kCompass), filter.counters(Sensor::kThrusters)};
    const std::uint64_t resets_before = filter.resets();
    {
      diagnostic_updater::DiagnosticStatusWrapper consumed;  // news of the good data so far
      diagnostics.fill(adapter, &consumed);
      EXPECT_EQ(consumed.level, diagnostic_msgs::DiagnosticStatus::OK) << consumed.message;
    }
    EXPECT_NO_THROW({
      for (const Message& m : c->replace(run.messages[inject])) feed(&adapter, m);
    });
    EXPECT_TRUE(stateSound(filter)) << "right after the bad input";
    const bool ignored =
        c->counter == Counter::kIgnored || (kind == "ic" && c->sensor == Sensor::kThrusters);
    const std::string sensor = sensorName(c->sensor);
    if (c->counter == Counter::kInvalid || c->counter == Counter::kOutOfOrder) {
      if (!ignored) {
        const std::uint64_t expected =
            counterOf(before[static_cast<std::size_t>(c->sensor)], c->counter) + 1;
        EXPECT_EQ(counterOf(filter.counters(c->sensor), c->counter), expected);
        const std::string what =
            c->counter == Counter::kInvalid ? "rejected invalid" : "rejected out of order";
        // EstimatorStatus, as published on ~status.
        const asv_msgs::EstimatorStatusPtr status = adapter.status(ros::Time(kEpochS));
        const asv_msgs::SensorStatus* entry = sensorStatus(*status, c->sensor);
        EXPECT_NE(entry, nullptr);
        if (entry) {
          EXPECT_EQ(c->counter == Counter::kInvalid ? entry->rejected_invalid
                                                    : entry->rejected_out_of_order,
                    expected);
        }
        // Diagnostics, as published on /diagnostics.
        diagnostic_updater::DiagnosticStatusWrapper stat;
        diagnostics.fill(adapter, &stat);
        EXPECT_EQ(stat.level, diagnostic_msgs::DiagnosticStatus::WARN) << stat.message;
        const std::string news =
            sensor + " 1 " + (c->counter == Counter::kInvalid ? "invalid" : "out of order");
        EXPECT_NE(stat.message.find(news), std::string::npos) << stat.message;
        EXPECT_EQ(diagnosticValue(stat, sensor + " " + what), std::to_string(expected));
        if (c->name == "gps_11km_from_the_datum") {  // the reason is named, not only counted
          EXPECT_NE(stat.message.find("gps 1 beyond world_frame.max_datum_distance_m (111"),
                    std::string::npos)
              << stat.message;
          EXPECT_EQ(adapter.fixesBeyondDatumBound(), 1u);
        }
      }
    }
    if (c->rest_of_run) {
      c->rest_of_run(run, &rest);
      timeline_offset_s = rest.front().stamp() - kEpochS - rest.front().t;
    }
    if (ignored || c->counter == Counter::kRestart) {
      // Nothing counted on entry: no invalid or out-of-order rejection anywhere yet.
      for (std::size_t s = 0; s < kSensorCount; ++s) {
        EXPECT_EQ(filter.counters(static_cast<Sensor>(s)).rejected_invalid,
                  before[s].rejected_invalid);
        EXPECT_EQ(filter.counters(static_cast<Sensor>(s)).rejected_out_of_order,
                  before[s].rejected_out_of_order);
      }
    }
    const double window_start = rest.back().t - kFinalWindowS;
    for (const Message& m : rest) {
      EXPECT_NO_THROW(feed(&adapter, m));
      if (m.sensor == Sensor::kImu && m.t >= window_start && filter.initialized())
        accumulateError(filter, run, timeline_offset_s, &result.errors);
    }
    EXPECT_TRUE(stateSound(filter)) << "at the end";
    if (c->counter == Counter::kRestart) {
      std::uint64_t out_of_order = 0;
      for (std::size_t s = 0; s < kSensorCount; ++s)
        out_of_order += filter.counters(static_cast<Sensor>(s)).rejected_out_of_order -
                        before[s].rejected_out_of_order;
      // The first measurements of the new timeline confirm it; then the filter restarts there.
      EXPECT_EQ(out_of_order, static_cast<std::uint64_t>(Estimator::kTimelineConfirmations - 1));
      EXPECT_EQ(filter.resets(), resets_before + 1);
      diagnostic_updater::DiagnosticStatusWrapper stat;
      diagnostics.fill(adapter, &stat);
      EXPECT_EQ(stat.level, diagnostic_msgs::DiagnosticStatus::WARN) << stat.message;
      EXPECT_NE(stat.message.find("1 restart(s) on a new timeline"), std::string::npos)
          << stat.message;
      EXPECT_EQ(diagnosticValue(stat, "resets"), std::to_string(resets_before + 1));
      EXPECT_EQ(adapter.status(ros::Time(kEpochS))->resets, resets_before + 1);
    } else {
      EXPECT_EQ(filter.resets(), resets_before);
    }
    // Good data since: nothing new to report, the filter tracks.
    diagnostic_updater::DiagnosticStatusWrapper final_stat;
    diagnostics.fill(adapter, &final_stat);
    EXPECT_EQ(final_stat.level, diagnostic_msgs::DiagnosticStatus::OK) << final_stat.message;
  }
  const Estimator& filter = adapter.filter();
  result.state = filter.state();
  for (std::size_t s = 0; s < kSensorCount; ++s)
    result.counters[s] = filter.counters(static_cast<Sensor>(s));
  result.resets = filter.resets();
  result.divergences = filter.divergences();
  return result;
}

const RunResult& cleanRun(const std::string& kind) {
  static std::map<std::string, RunResult> runs;
  auto it = runs.find(kind);
  if (it == runs.end()) {
    it = runs.emplace(kind, runFilter(kind, nullptr)).first;
    std::printf(
        "[%s] clean run: max over the last %.0f s: position %.3f m, heading %.3f deg, "
        "tilt %.3f deg\n",
        kind.c_str(), kFinalWindowS, it->second.errors.position_m,
        it->second.errors.heading_rad * 180.0 / M_PI, it->second.errors.tilt_rad * 180.0 / M_PI);
  }
  return it->second;
}

void expectIdentical(const RunResult& a, const RunResult& b) {
  EXPECT_EQ(a.state.stamp, b.state.stamp);
  EXPECT_TRUE(a.state.position_ned == b.state.position_ned);
  EXPECT_TRUE(a.state.orientation_ned_frd.coeffs() == b.state.orientation_ned_frd.coeffs());
  EXPECT_TRUE(a.state.velocity_frd == b.state.velocity_frd);
  EXPECT_TRUE(a.state.pose_covariance == b.state.pose_covariance);
  for (std::size_t s = 0; s < kSensorCount; ++s) {
    EXPECT_EQ(a.counters[s].accepted, b.counters[s].accepted) << sensorName(static_cast<Sensor>(s));
    EXPECT_EQ(a.counters[s].rejected_gate, b.counters[s].rejected_gate);
  }
}

class BadInput : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(BadInput, IsCountedReportedAndRecoveredFrom) {
  const std::string kind = std::get<0>(GetParam());
  const Case& c = cases()[static_cast<std::size_t>(std::get<1>(GetParam()))];
  SCOPED_TRACE(kind + " / " + c.name);
  const RunResult& clean = cleanRun(kind);
  const RunResult result = runFilter(kind, &c);
  // A bad input is counted where it belongs; it never passes for a diverged state.
  EXPECT_EQ(clean.divergences, 0u);
  EXPECT_EQ(result.divergences, 0u);
  if (c.counter == Counter::kIgnored || (kind == "ic" && c.sensor == Sensor::kThrusters)) {
    expectIdentical(result, clean);  // an unread field changes nothing
  }
  EXPECT_LT(result.errors.position_m, kMaxPositionErrorM);
  EXPECT_LT(result.errors.heading_rad, kMaxHeadingErrorRad);
  EXPECT_LT(result.errors.tilt_rad, kMaxTiltErrorRad);
  if (c.counter == Counter::kRestart) {
    std::printf("[%s] %s: recovered to position %.3f m, heading %.3f deg, tilt %.3f deg\n",
                kind.c_str(), c.name.c_str(), result.errors.position_m,
                result.errors.heading_rad * 180.0 / M_PI, result.errors.tilt_rad * 180.0 / M_PI);
  }
}

std::string caseName(const ::testing::TestParamInfo<BadInput::ParamType>& info) {
  return std::get<0>(info.param) + "_" +
         cases()[static_cast<std::size_t>(std::get<1>(info.param))].name;
}

INSTANTIATE_TEST_SUITE_P(AllFilters, BadInput,
                         ::testing::Combine(::testing::Values("ic", "mb3d", "mbcf"),
                                            ::testing::Range(0, static_cast<int>(cases().size()))),
                         caseName);

// ---------------------------------------------------------------------------------------------
// Divergence: a fault the front end cannot see in one message drives the state off; the filter
// must notice, reset, say why (status, diagnostics ERROR) and track again on good data.

struct DivergenceRun {
  double detected_t = -1.0;  // [s] scenario time of the message after which it was detected
  std::string reason, status_reason;
  int diagnostics_level = -1;
  std::string diagnostics_message;
  bool initialized_after = true;
  Errors errors;  // over the final window, after the fault ended at the detection
};

/// Feeds the run; from `fault_from_t` [s] until the filter reports a divergence each message goes
/// through `fault` (which may drop it by returning false), then good data to the end.
DivergenceRun runDivergence(const std::string& kind, double fault_from_t,
                            const std::function<bool(Message*)>& fault) {
  const SyntheticRun& run = syntheticRun();
  EstimatorAdapter adapter(kind, configFile(kind), mounts());
  EstimatorDiagnostics diagnostics;
  const Estimator& filter = adapter.filter();
  DivergenceRun out;
  const double window_start = run.messages.back().t - kFinalWindowS;
  for (const Message& original : run.messages) {
    Message m = original;
    const bool faulty = m.t >= fault_from_t && filter.divergences() == 0;
    if (faulty && !fault(&m)) continue;
    feed(&adapter, m);
    if (faulty && filter.divergences() > 0) {
      out.detected_t = m.t;
      out.reason = filter.divergenceLog().front().reason;
      out.initialized_after = filter.initialized();
      out.status_reason = adapter.status(ros::Time(kEpochS))->last_divergence;
      diagnostic_updater::DiagnosticStatusWrapper stat;
      diagnostics.fill(adapter, &stat);
      out.diagnostics_level = stat.level;
      out.diagnostics_message = stat.message;
    }
    if (m.sensor == Sensor::kImu && m.t >= window_start && filter.initialized())
      accumulateError(filter, run, 0.0, &out.errors);
  }
  EXPECT_EQ(filter.divergences(), out.detected_t >= 0.0 ? 1u : 0u) << "one fault, one reset";
  std::printf(
      "[%s] divergence detected at %.2f s (%s); recovered to position %.3f m, heading "
      "%.3f deg, tilt %.3f deg\n",
      kind.c_str(), out.detected_t, out.reason.c_str(), out.errors.position_m,
      out.errors.heading_rad * 180.0 / M_PI, out.errors.tilt_rad * 180.0 / M_PI);
  EXPECT_TRUE(stateSound(filter));
  return out;
}

void expectDetectedAndRecovered(const DivergenceRun& r, const std::string& reason_part,
                                double earliest_t, double latest_t) {
  ASSERT_GE(r.detected_t, earliest_t) << "not detected";
  EXPECT_LE(r.detected_t, latest_t);
  EXPECT_NE(r.reason.find(reason_part), std::string::npos) << r.reason;
  EXPECT_EQ(r.status_reason, r.reason);
  EXPECT_FALSE(r.initialized_after) << "a diverged state must not stay the estimate";
  EXPECT_EQ(r.diagnostics_level, diagnostic_msgs::DiagnosticStatus::ERROR);
  EXPECT_NE(r.diagnostics_message.find("diverged and reset: 1 divergence(s)"), std::string::npos)
      << r.diagnostics_message;
  EXPECT_LT(r.errors.position_m, kMaxPositionErrorM);
  EXPECT_LT(r.errors.heading_rad, kMaxHeadingErrorRad);
  EXPECT_LT(r.errors.tilt_rad, kMaxTiltErrorRad);
}

TEST(Divergence, CompassTurned90DegreesIsAGatedRunThatResetsTheEkfs) {
  // Every reading passes the front end (finite, in range); the EKFs' gate rejects them one by one.
  // (MBCF's complementary filter has no covariance to gate with: after a run of gated headings it
  // follows the compass again by design, MbcfFilter::kMaxConsecutiveCompassGated.)
  for (const std::string kind : {"ic", "mb3d"}) {
    SCOPED_TRACE(kind);
    // From 5 s (the filters track by then), so that the restart has as long to re-converge as
    // the bad-input cases' (15 s).
    const double fault_from_t = 5.0;
    const DivergenceRun r = runDivergence(kind, fault_from_t, [](Message* m) {
      if (m->sensor == Sensor::kCompass)
        m->compass.heading = wrapAngle(m->compass.heading + M_PI_2);
      return true;
    });
    // 50 readings in a row (frontend.max_consecutive_gated): 5 s at the run's 10 Hz.
    expectDetectedAndRecovered(r, "compass measurements gated in a row", fault_from_t + 4.0,
                               fault_from_t + 6.0);
  }
}

TEST(Divergence, AccelerometerFaultInAGpsOutageExceedsTheSpeedBoundOfIc) {
  // IC integrates the accelerometer: 8 m/s^2 of forward offset without GPS passes 30 m/s
  // (frontend.max_speed_mps) within ~4 s. The model-based filters take their velocity from the
  // model and thrust, so this fault cannot drive them there.
  const DivergenceRun r = runDivergence("ic", kInjectS, [](Message* m) {
    if (m->sensor == Sensor::kGps) return false;
    if (m->sensor == Sensor::kImu) m->imu.linear_acceleration.x += 8.0;
    return true;
  });
  expectDetectedAndRecovered(r, "above frontend.max_speed_mps", kInjectS + 2.0, kInjectS + 5.0);
}

// ---------------------------------------------------------------------------------------------
// Start-up gravity check: an IMU whose mounting in TF is wrong, or whose accelerations are not in
// m/s^2, is refused as a whole, naming the mounting, instead of tilting the filters.

struct RefusalRun {
  std::string refusal, status_refusal, diagnostics_message;
  int diagnostics_level = -1;
  std::uint64_t imu_accepted = 0, imu_invalid = 0, imu_messages = 0;
};

RefusalRun runWithImu(const std::string& kind, const std::function<void(sensor_msgs::Imu*)>& edit) {
  const SyntheticRun& run = syntheticRun();
  EstimatorAdapter adapter(kind, configFile(kind), mounts());
  for (const Message& original : run.messages) {
    Message m = original;
    if (m.sensor == Sensor::kImu) edit(&m.imu);
    feed(&adapter, m);
  }
  adapter.flush();
  RefusalRun out;
  out.refusal = adapter.imuRefusal();
  out.status_refusal = adapter.status(ros::Time(kEpochS))->imu_refused;
  EstimatorDiagnostics diagnostics;
  diagnostic_updater::DiagnosticStatusWrapper stat;
  diagnostics.fill(adapter, &stat);
  out.diagnostics_level = stat.level;
  out.diagnostics_message = stat.message;
  out.imu_accepted = adapter.filter().counters(Sensor::kImu).accepted;
  out.imu_invalid = adapter.filter().counters(Sensor::kImu).rejected_invalid;
  for (const Message& m : run.messages) out.imu_messages += m.sensor == Sensor::kImu;
  return out;
}

void expectRefused(const RefusalRun& r, const std::string& reason_part) {
  EXPECT_NE(r.refusal.find(reason_part), std::string::npos) << r.refusal;
  EXPECT_NE(r.refusal.find("(TF base_link -> imu_link)"), std::string::npos) << r.refusal;
  EXPECT_EQ(r.status_refusal, r.refusal);
  EXPECT_EQ(r.diagnostics_level, diagnostic_msgs::DiagnosticStatus::ERROR);
  EXPECT_EQ(r.diagnostics_message.rfind("IMU refused: " + r.refusal, 0), 0u)
      << r.diagnostics_message;
  // The first second (imu.gravity_check_s) of samples went in before the verdict; none after.
  EXPECT_GT(r.imu_invalid, r.imu_messages * 9 / 10);
  EXPECT_LT(r.imu_accepted, r.imu_messages / 10);
}

TEST(GravityCheck, AnImuMountedOnItsSideButStampedInItsFrameWithoutTheRotationIsRefused) {
  // The IMU is rolled 90 deg on the hull while TF says imu_link is aligned with base_link: its
  // readings are the base_link vectors rotated by R_x(-90 deg), gravity's reaction along +y.
  for (const std::string kind : {"ic", "mb3d", "mbcf"}) {
    SCOPED_TRACE(kind);
    const RefusalRun r = runWithImu(kind, [](sensor_msgs::Imu* imu) {
      const Eigen::Matrix3d r_sensor_base =
          Eigen::AngleAxisd(-M_PI_2, Eigen::Vector3d::UnitX()).toRotationMatrix();
      const Eigen::Vector3d f =
          r_sensor_base * Eigen::Vector3d(imu->linear_acceleration.x, imu->linear_acceleration.y,
                                          imu->linear_acceleration.z);
      const Eigen::Vector3d w =
          r_sensor_base * Eigen::Vector3d(imu->angular_velocity.x, imu->angular_velocity.y,
                                          imu->angular_velocity.z);
      imu->linear_acceleration.x = f.x();
      imu->linear_acceleration.y = f.y();
      imu->linear_acceleration.z = f.z();
      imu->angular_velocity.x = w.x();
      imu->angular_velocity.y = w.y();
      imu->angular_velocity.z = w.z();
    });
    expectRefused(r, "rad from base_link's up (imu.max_gravity_tilt_rad 0.5)");
  }
}

TEST(GravityCheck, AccelerationsInGInsteadOfMetresPerSecondSquaredAreRefused) {
  const RefusalRun r = runWithImu("mbcf", [](sensor_msgs::Imu* imu) {
    imu->linear_acceleration.x /= 9.80665;
    imu->linear_acceleration.y /= 9.80665;
    imu->linear_acceleration.z /= 9.80665;
  });
  expectRefused(r, "not about g: the accelerometer (or its units) is wrong");
}

TEST(GravityCheck, TheRightMountingPasses) {
  for (const std::string kind : {"ic", "mb3d", "mbcf"}) {
    const RefusalRun r = runWithImu(kind, [](sensor_msgs::Imu*) {});
    EXPECT_EQ(r.refusal, "") << kind;
    EXPECT_EQ(r.imu_invalid, 0u) << kind;
  }
}

TEST(BadInputSetup, ShippedConfigsUseTheDatumOfTheSyntheticRun) {
  // The messages are written with OutputParams' default datum; the shipped files must agree.
  for (const std::string kind : {"ic", "mb3d", "mbcf"}) {
    EstimatorAdapter adapter(kind, configFile(kind), mounts());
    const OutputParams defaults;
    EXPECT_DOUBLE_EQ(adapter.output().datum_latitude_deg, defaults.datum_latitude_deg);
    EXPECT_DOUBLE_EQ(adapter.output().datum_longitude_deg, defaults.datum_longitude_deg);
    EXPECT_DOUBLE_EQ(adapter.output().datum_height_m, defaults.datum_height_m);
    EXPECT_EQ(adapter.output().world_frame_type, "local_enu");
  }
}

TEST(EstimatorDiagnostics, SummaryFollowsMountingInitializationAndNews) {
  bool gps_mounted = false;
  EstimatorAdapter adapter(
      "mb3d", configFile("mb3d"),
      [&gps_mounted](const std::string& base, const std::string& frame, Eigen::Quaterniond* q,
                     Eigen::Vector3d* t, std::string* error) {
        if (frame == "gps_antenna" && !gps_mounted) {
          *error = "no gps_antenna yet";
          return false;
        }
        return mounts()(base, frame, q, t, error);
      });
  EstimatorDiagnostics diagnostics;
  const SyntheticRun& run = syntheticRun();
  std::size_t i = 0;
  for (; run.messages[i].t < 1.0; ++i) feed(&adapter, run.messages[i]);
  diagnostic_updater::DiagnosticStatusWrapper stat;
  diagnostics.fill(adapter, &stat);
  EXPECT_EQ(stat.level, diagnostic_msgs::DiagnosticStatus::ERROR);
  EXPECT_EQ(stat.message, "sensor mounting missing in TF");
  EXPECT_NE(diagnosticValue(stat, "messages dropped without mounting"), "0");
  gps_mounted = true;
  for (; run.messages[i].t < 3.0; ++i) feed(&adapter, run.messages[i]);
  stat = diagnostic_updater::DiagnosticStatusWrapper();
  diagnostics.fill(adapter, &stat);
  EXPECT_EQ(stat.level, diagnostic_msgs::DiagnosticStatus::OK) << stat.message;
  EXPECT_EQ(stat.message, "tracking");
  // Thrusters are listed for MB3D; two rejections of different kinds are both named.
  asv_msgs::ThrusterCommand bad;
  bad.header.stamp.fromSec(kEpochS + 3.001);
  bad.names = {"port", "starboard"};
  bad.thrust = {kNaN, 1.0};
  adapter.onThrust(bad);
  sensor_msgs::NavSatFix old_fix;
  for (const Message& m : run.messages) {
    if (m.sensor == Sensor::kGps) {
      old_fix = m.gps;
      break;
    }
  }
  old_fix.header.stamp.fromSec(kEpochS + 1.5);  // released long ago
  adapter.onGps(old_fix);
  stat = diagnostic_updater::DiagnosticStatusWrapper();
  diagnostics.fill(adapter, &stat);
  EXPECT_EQ(stat.level, diagnostic_msgs::DiagnosticStatus::WARN);
  EXPECT_EQ(stat.message, "tracking; since last report: gps 1 out of order, thrusters 1 invalid");
  EXPECT_EQ(diagnosticValue(stat, "thrusters rejected invalid"), "1");
  EXPECT_EQ(diagnosticValue(stat, "gps rejected out of order"), "1");
  // IC lists no thrusters: it does not use them.
  EstimatorAdapter ic("ic", configFile("ic"), mounts());
  stat = diagnostic_updater::DiagnosticStatusWrapper();
  EstimatorDiagnostics ic_diagnostics;
  ic_diagnostics.fill(ic, &stat);
  EXPECT_EQ(stat.level, diagnostic_msgs::DiagnosticStatus::ERROR);  // no message seen yet
  EXPECT_EQ(stat.message, "sensor mounting missing in TF");
  EXPECT_EQ(diagnosticValue(stat, "thrusters accepted"), "<missing thrusters accepted>");
}

}  // namespace
}  // namespace asv_estimation
