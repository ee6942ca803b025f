// Time-ordered sensor streams of a synthetic truth and the error statistics of a filter run.
#pragma once

#include "asv_estimation/estimator.h"
#include "synthetic.h"

#include <Eigen/Cholesky>

#include <cmath>
#include <functional>
#include <memory>
#include <vector>

namespace asv_estimation {
namespace test {

struct Event {
  Sensor sensor = Sensor::kImu;
  double stamp = 0.0;
  ImuSample imu;
  GpsSample gps;
  CompassSample compass;
  ThrustSample thrust;
};

struct Scenario {
  std::vector<Event> events;
  std::function<Truth(double)> truth;  // truth at a sample stamp
};

/// IMU 100 Hz, compass 10 Hz, GPS 5 Hz and (optionally) thrust 10 Hz over `duration` [s].
template <class TruthAt>
std::vector<Event> makeEvents(const TruthAt& truth_at, double duration, SensorSimulator* sim,
                              const FossenTruth* thrust_source) {
  const bool with_thrust = thrust_source != nullptr;
  std::vector<Event> events;
  const int n = static_cast<int>(std::lround(duration * 100.0));
  for (int k = 0; k <= n; ++k) {
    const double t = k * 0.01;
    const Truth s = truth_at(k);
    if (with_thrust && k % 10 == 0) {
      Event e;
      e.sensor = Sensor::kThrusters;
      e.stamp = t;
      e.thrust.stamp = t;
      const Eigen::Vector2d f = thrust_source->thrust(t);
      e.thrust.thrust = {f(0), f(1)};
      events.push_back(e);
    }
    Event imu;
    imu.sensor = Sensor::kImu;
    imu.stamp = t;
    imu.imu = sim->imu(s);
    events.push_back(imu);
    if (k % 10 == 5) {
      Event e;
      e.sensor = Sensor::kCompass;
      e.stamp = t;
      e.compass = sim->compass(s);
      events.push_back(e);
    }
    if (k % 20 == 3) {
      Event e;
      e.sensor = Sensor::kGps;
      e.stamp = t;
      e.gps = sim->gps(s);
      events.push_back(e);
    }
  }
  return events;
}

inline Scenario constantTurnScenario(double duration, SensorSimulator* sim) {
  const ConstantTurn turn;
  Scenario sc;
  sc.events = makeEvents([&](int k) { return turn.at(k * 0.01); }, duration, sim, nullptr);
  sc.truth = [turn](double t) { return turn.at(t); };
  return sc;
}

/// Fossen truth integrated at 1 ms; sampled every 10 ms. `surge_sway_damping` [kg/s] replaces
/// Table 1's D_x, D_y of the truth when given (a hull the filters' model does not describe).
inline Scenario fossenScenario(
    double duration, SensorSimulator* sim, ThrustProfile profile = ThrustProfile::kSlowTurns,
    const Eigen::Vector2d& environment_force_ned = Eigen::Vector2d::Zero(),
    const Eigen::Vector2d& surge_sway_damping = Eigen::Vector2d(80.0, 1000.0)) {
  FossenTruth model;
  model.profile = profile;
  model.environment_force_ned = environment_force_ned;
  model.damping.head<2>() = surge_sway_damping;
  model.x(5) = 0.4;  // initial yaw [rad]
  auto samples = std::make_shared<std::vector<Truth>>();
  const int n = static_cast<int>(std::lround(duration * 100.0));
  for (int k = 0; k <= n; ++k) {
    samples->push_back(model.truth());
    for (int i = 0; i < 10; ++i) model.step(0.001);
  }
  Scenario sc;
  sc.events = makeEvents([&](int k) { return (*samples)[k]; }, duration, sim, &model);
  sc.truth = [samples](double t) {
    const long k = std::lround(t * 100.0);
    return (*samples)[std::min<std::size_t>(static_cast<std::size_t>(std::max(0L, k)),
                                            samples->size() - 1)];
  };
  return sc;
}

inline void feed(Estimator* f, const Event& e) {
  switch (e.sensor) {
    case Sensor::kImu:
      f->addImu(e.imu);
      break;
    case Sensor::kGps:
      f->addGps(e.gps);
      break;
    case Sensor::kCompass:
      f->addCompass(e.compass);
      break;
    case Sensor::kThrusters:
      f->addThrust(e.thrust);
      break;
    case Sensor::kMapFix:  // scenarios hold no map fixes (test_map_fixes adds its own)
      break;
  }
}

struct RunStats {
  double position_rms = 0.0;   // [m]
  double velocity_rms = 0.0;   // [m/s] world frame
  double tilt_rms = 0.0;       // [rad] roll/pitch (angle between the body down axes)
  double yaw_rms = 0.0;        // [rad]
  double gps_rms = 0.0;        // [m] raw GPS antenna error, the baseline
  double position_nees = 0.0;  // [-] mean normalized estimation error squared (3 dof => ~3)
  int samples = 0;
  int covariance_failures = 0;  // steps where P was not symmetric positive definite
};

/// Feeds the whole scenario; statistics over IMU steps with state stamps >= t_eval.
template <class Filter, class CovarianceOf>
RunStats run(Filter* filter, const Scenario& sc, double t_eval, const CovarianceOf& covariance_of) {
  RunStats st;
  double gps_sq = 0.0;
  int gps_n = 0;
  for (const Event& e : sc.events) {
    feed(filter, e);
    if (e.sensor == Sensor::kGps && e.stamp >= t_eval) {
      const Truth s = sc.truth(e.stamp);
      gps_sq += (e.gps.antenna_position_ned - s.position_ned -
                 s.r_ned_frd * filter->frontend().gps_lever_arm_frd)
                    .squaredNorm();
      ++gps_n;
    }
    if (e.sensor != Sensor::kImu || !filter->initialized()) continue;
    const auto p = covariance_of(*filter);
    const double asym = (p - p.transpose()).cwiseAbs().maxCoeff();
    if (!p.allFinite() || asym > 1e-9 * p.cwiseAbs().maxCoeff() ||
        Eigen::LLT<std::decay_t<decltype(p)>>(p).info() != Eigen::Success) {
      ++st.covariance_failures;
    }
    const NavState est = filter->state();
    if (est.stamp < t_eval) continue;
    const Truth s = sc.truth(est.stamp);
    const Eigen::Matrix3d r_est = est.orientation_ned_frd.toRotationMatrix();
    const Eigen::Vector3d dp = est.position_ned - s.position_ned;
    st.position_rms += dp.squaredNorm();
    st.position_nees += dp.dot(est.pose_covariance.topLeftCorner<3, 3>().inverse() * dp);
    st.velocity_rms += (r_est * est.velocity_frd - s.velocity_ned).squaredNorm();
    const double tilt = std::acos(std::min(1.0, r_est.col(2).dot(s.r_ned_frd.col(2))));
    st.tilt_rms += tilt * tilt;
    const double yaw_err = std::remainder(
        std::atan2(r_est(1, 0), r_est(0, 0)) - std::atan2(s.r_ned_frd(1, 0), s.r_ned_frd(0, 0)),
        2.0 * M_PI);
    st.yaw_rms += yaw_err * yaw_err;
    ++st.samples;
  }
  if (st.samples > 0) {
    st.position_rms = std::sqrt(st.position_rms / st.samples);
    st.position_nees /= st.samples;
    st.velocity_rms = std::sqrt(st.velocity_rms / st.samples);
    st.tilt_rms = std::sqrt(st.tilt_rms / st.samples);
    st.yaw_rms = std::sqrt(st.yaw_rms / st.samples);
  }
  if (gps_n > 0) st.gps_rms = std::sqrt(gps_sq / gps_n);
  return st;
}

}  // namespace test
}  // namespace asv_estimation
