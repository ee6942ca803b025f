// Synthetic truth for the filter tests, written independently of the filter code: an analytic
// constant-turn trajectory with rocking (exact IMU values from the kinematics) and an RK4
// integration of Fossen's equations (Eq. 1-4) with known thrust and wave disturbances.
#pragma once

#include "asv_estimation/types.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <random>

namespace asv_estimation {
namespace test {

struct Truth {
  double t = 0.0;
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();
  Eigen::Matrix3d r_ned_frd = Eigen::Matrix3d::Identity();
  Eigen::Vector3d euler = Eigen::Vector3d::Zero();  // roll, pitch, yaw
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_frd = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_frd = Eigen::Vector3d::Zero();
  Eigen::Vector3d specific_force_frd = Eigen::Vector3d::Zero();
};

inline Eigen::Matrix3d zyx(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// Body rates of ZYX Euler rates: omega = [phi_dot - sin(theta) psi_dot, ...] (inverse of T).
inline Eigen::Vector3d bodyRates(const Eigen::Vector3d& e, const Eigen::Vector3d& e_dot) {
  const double sr = std::sin(e.x()), cr = std::cos(e.x());
  const double sp = std::sin(e.y()), cp = std::cos(e.y());
  return Eigen::Vector3d(e_dot.x() - sp * e_dot.z(), cr * e_dot.y() + sr * cp * e_dot.z(),
                         -sr * e_dot.y() + cr * cp * e_dot.z());
}

/// Horizontal constant turn at speed U [m/s] and yaw rate r [rad/s], with sinusoidal roll,
/// pitch and heave; everything analytic, so the IMU readings are exact.
struct ConstantTurn {
  double speed = 1.0, yaw_rate = 0.1, yaw0 = 0.3;
  double roll_amp = 0.08, roll_freq = 2.0 * M_PI * 0.5;
  double pitch_amp = 0.05, pitch_freq = 2.0 * M_PI * 0.3;
  double heave_amp = 0.05, heave_freq = 2.0 * M_PI * 0.4;
  double gravity = 9.81;
  Eigen::Vector3d origin = Eigen::Vector3d(100.0, -50.0, 0.0);

  Truth at(double t) const {
    Truth s;
    s.t = t;
    const double yaw = yaw0 + yaw_rate * t;
    s.euler = Eigen::Vector3d(roll_amp * std::sin(roll_freq * t),
                              pitch_amp * std::sin(pitch_freq * t + 0.7), yaw);
    const Eigen::Vector3d euler_dot(roll_amp * roll_freq * std::cos(roll_freq * t),
                                    pitch_amp * pitch_freq * std::cos(pitch_freq * t + 0.7),
                                    yaw_rate);
    s.r_ned_frd = zyx(s.euler.x(), s.euler.y(), s.euler.z());
    const double k = speed / yaw_rate;
    s.position_ned = origin + Eigen::Vector3d(k * (std::sin(yaw) - std::sin(yaw0)),
                                              -k * (std::cos(yaw) - std::cos(yaw0)),
                                              heave_amp * std::sin(heave_freq * t));
    s.velocity_ned = Eigen::Vector3d(speed * std::cos(yaw), speed * std::sin(yaw),
                                     heave_amp * heave_freq * std::cos(heave_freq * t));
    const Eigen::Vector3d accel_ned(
        -speed * yaw_rate * std::sin(yaw), speed * yaw_rate * std::cos(yaw),
        -heave_amp * heave_freq * heave_freq * std::sin(heave_freq * t));
    s.velocity_frd = s.r_ned_frd.transpose() * s.velocity_ned;
    s.omega_frd = bodyRates(s.euler, euler_dot);
    s.specific_force_frd =
        s.r_ned_frd.transpose() * (accel_ned - Eigen::Vector3d(0.0, 0.0, gravity));
    return s;
  }
};

enum class ThrustProfile { kSlowTurns, kSurgeSteps };

/// Test-local RK4 integration of M nu_dot + C nu + D nu + G eta = tau (Eq. 1-4), Table 1 values,
/// with a thrust profile and wave disturbances the filters do not know.
struct FossenTruth {
  double m = 155.0, gravity = 9.81;
  Eigen::Vector3d inertia = Eigen::Vector3d(5.0, 2.0, 190.0);
  Eigen::Matrix<double, 6, 1> damping =
      (Eigen::Matrix<double, 6, 1>() << 80.0, 1000.0, 900.0, 0.5, 0.5, 200.0).finished();
  double gz = 600.0, gphi = 70.0, gtheta = 70.0;
  double wave_roll_torque = 1.5, wave_pitch_torque = 1.0, wave_heave_force = 20.0;  // [N m], [N]
  // Steady push of wind and current on the hull, world frame north/east [N].
  Eigen::Vector2d environment_force_ned = Eigen::Vector2d::Zero();
  Eigen::Matrix<double, 12, 1> x = Eigen::Matrix<double, 12, 1>::Zero();  // eta, nu
  double t = 0.0;

  /// Thrust [N] of port and starboard at t: steady forward push with a slow differential,
  /// commanded at 10 Hz and held (as the filters receive it).
  ThrustProfile profile = ThrustProfile::kSlowTurns;
  Eigen::Vector2d thrust(double time) const {
    const double command_time = std::floor(time * 10.0 + 1e-9) / 10.0;
    if (profile == ThrustProfile::kSurgeSteps) {
      const double f = std::fmod(command_time, 12.0) < 6.0 ? 60.0 : 0.0;
      return Eigen::Vector2d(f, f);
    }
    const double diff = 15.0 * std::sin(2.0 * M_PI * command_time / 40.0);
    return Eigen::Vector2d(40.0 + diff, 40.0 - diff);
  }
  /// Generalized thrust force for thrusters at FRD (-1.1, -0.5, 0) (port) and (-1.1, 0.5, 0).
  static Eigen::Matrix<double, 6, 1> thrustWrench(const Eigen::Vector2d& f) {
    Eigen::Matrix<double, 6, 1> tau = Eigen::Matrix<double, 6, 1>::Zero();
    tau(0) = f(0) + f(1);
    tau(5) = 0.5 * f(0) - 0.5 * f(1);  // r x F, z component: -y * Fx
    return tau;
  }
  Eigen::Matrix<double, 6, 1> wave(double time) const {
    Eigen::Matrix<double, 6, 1> tau = Eigen::Matrix<double, 6, 1>::Zero();
    tau(2) = wave_heave_force * std::sin(2.0 * M_PI * 0.35 * time);
    tau(3) = wave_roll_torque * std::sin(2.0 * M_PI * 0.45 * time);
    tau(4) = wave_pitch_torque * std::sin(2.0 * M_PI * 0.3 * time + 1.0);
    return tau;
  }
  Eigen::Matrix<double, 6, 1> nuDot(const Eigen::Matrix<double, 12, 1>& s, double time) const {
    const Eigen::Vector3d v = s.segment<3>(6), w = s.segment<3>(9);
    const Eigen::Matrix<double, 6, 1> tau = thrustWrench(thrust(time)) + wave(time);
    const Eigen::Vector3d environment_frd =
        zyx(s(3), s(4), s(5)).transpose() *
        Eigen::Vector3d(environment_force_ned.x(), environment_force_ned.y(), 0.0);
    Eigen::Matrix<double, 6, 1> out;
    out.head<3>() = (tau.head<3>() + environment_frd - m * w.cross(v) -
                     damping.head<3>().cwiseProduct(v) - Eigen::Vector3d(0.0, 0.0, gz * s(2))) /
                    m;
    const Eigen::Vector3d iw = inertia.cwiseProduct(w);
    out.tail<3>() = (tau.tail<3>() - w.cross(iw) - damping.tail<3>().cwiseProduct(w) -
                     Eigen::Vector3d(gphi * s(3), gtheta * s(4), 0.0))
                        .cwiseQuotient(inertia);
    return out;
  }
  Eigen::Matrix<double, 12, 1> f(const Eigen::Matrix<double, 12, 1>& s, double time) const {
    Eigen::Matrix<double, 12, 1> d;
    const Eigen::Vector3d e = s.segment<3>(3);
    d.head<3>() = zyx(e.x(), e.y(), e.z()) * s.segment<3>(6);
    const Eigen::Vector3d w = s.segment<3>(9);
    const double sr = std::sin(e.x()), cr = std::cos(e.x()), cp = std::cos(e.y()),
                 tp = std::tan(e.y());
    d.segment<3>(3) = Eigen::Vector3d(w.x() + sr * tp * w.y() + cr * tp * w.z(),
                                      cr * w.y() - sr * w.z(), (sr * w.y() + cr * w.z()) / cp);
    d.tail<6>() = nuDot(s, time);
    return d;
  }
  void step(double dt) {
    const auto k1 = f(x, t);
    const auto k2 = f(x + 0.5 * dt * k1, t + 0.5 * dt);
    const auto k3 = f(x + 0.5 * dt * k2, t + 0.5 * dt);
    const auto k4 = f(x + dt * k3, t + dt);
    x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    t += dt;
  }
  Truth truth() const {
    Truth s;
    s.t = t;
    s.position_ned = x.head<3>();
    s.euler = x.segment<3>(3);
    s.r_ned_frd = zyx(s.euler.x(), s.euler.y(), s.euler.z());
    s.velocity_frd = x.segment<3>(6);
    s.velocity_ned = s.r_ned_frd * s.velocity_frd;
    s.omega_frd = x.segment<3>(9);
    // Specific force = inertial acceleration of the CoG in body axes minus gravity.
    const Eigen::Matrix<double, 6, 1> nd = nuDot(x, t);
    s.specific_force_frd = nd.head<3>() + s.omega_frd.cross(s.velocity_frd) -
                           s.r_ned_frd.transpose() * Eigen::Vector3d(0.0, 0.0, gravity);
    return s;
  }
};

/// Noisy sensor readings of a truth sample (fixed seeds: deterministic tests).
struct SensorSimulator {
  std::mt19937 rng{42};
  std::normal_distribution<double> unit{0.0, 1.0};
  double gyro_std = 0.02, accel_std = 0.2;  // [rad/s], [m/s^2] per 100 Hz sample
  double gps_std_h = 0.5, gps_std_v = 1.0;  // [m]
  double compass_std = 0.02;                // [rad]
  Eigen::Vector3d gyro_bias = Eigen::Vector3d(0.01, -0.005, 0.008);
  Eigen::Vector3d accel_bias = Eigen::Vector3d(0.05, -0.03, 0.02);
  Eigen::Vector3d lever_frd = Eigen::Vector3d(0.3, 0.0, -0.5);

  Eigen::Vector3d noise(double sigma) {
    return sigma * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
  }
  ImuSample imu(const Truth& s) {
    ImuSample m;
    m.stamp = s.t;
    m.angular_velocity_frd = s.omega_frd + gyro_bias + noise(gyro_std);
    m.specific_force_frd = s.specific_force_frd + accel_bias + noise(accel_std);
    return m;
  }
  GpsSample gps(const Truth& s) {
    GpsSample m;
    m.stamp = s.t;
    const Eigen::Vector3d n(gps_std_h * unit(rng), gps_std_h * unit(rng), gps_std_v * unit(rng));
    m.antenna_position_ned = s.position_ned + s.r_ned_frd * lever_frd + n;
    m.covariance_ned =
        Eigen::Vector3d(gps_std_h * gps_std_h, gps_std_h * gps_std_h, gps_std_v * gps_std_v)
            .asDiagonal();
    return m;
  }
  CompassSample compass(const Truth& s) {
    CompassSample m;
    m.stamp = s.t;
    m.heading = std::atan2(s.r_ned_frd(1, 0), s.r_ned_frd(0, 0)) + compass_std * unit(rng);
    if (m.heading >= M_PI) m.heading -= 2.0 * M_PI;
    if (m.heading < -M_PI) m.heading += 2.0 * M_PI;
    m.variance = compass_std * compass_std;
    return m;
  }
};

inline double rotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

}  // namespace test
}  // namespace asv_estimation
