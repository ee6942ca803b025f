// Rotation helpers shared by the three filters (ROS-free).
//
// Conventions: a rotation matrix R or quaternion q maps body-frame vectors into the world frame
// (R_world_body). Euler angles are ZYX (yaw psi, pitch theta, roll phi) as in Fossen:
// R = Rz(psi) * Ry(theta) * Rx(phi). Attitude errors of the error-state filters are rotation
// vectors in the world frame: R_true = Exp(dtheta) * R_estimate.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>

namespace asv_estimation {

inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

/// Inverse of skew(): vex(skew(a)) = a (uses the antisymmetric part of m).
inline Eigen::Vector3d vex(const Eigen::Matrix3d& m) {
  return 0.5 * Eigen::Vector3d(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
}

/// Unit quaternion of a rotation vector [rad] (exact, small angles handled by a Taylor series).
inline Eigen::Quaterniond quatExp(const Eigen::Vector3d& rotation_vector) {
  const double angle = rotation_vector.norm();
  if (angle < 1e-8) {
    // Second-order series keeps the quaternion unit length to double precision.
    const Eigen::Vector3d half = 0.5 * rotation_vector;
    return Eigen::Quaterniond(1.0 - 0.5 * half.squaredNorm(), half.x(), half.y(), half.z())
        .normalized();
  }
  const double s = std::sin(0.5 * angle) / angle;
  return Eigen::Quaterniond(std::cos(0.5 * angle), s * rotation_vector.x(), s * rotation_vector.y(),
                            s * rotation_vector.z());
}

/// Rotation vector [rad] of a unit quaternion, angle in [0, pi].
inline Eigen::Vector3d quatLog(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in;
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // q and -q are the same rotation
  const double vec_norm = q.vec().norm();
  if (vec_norm < 1e-12) return 2.0 * q.vec();
  const double angle = 2.0 * std::atan2(vec_norm, q.w());
  return angle / vec_norm * q.vec();
}

/// Right Jacobian of SO(3): Exp(phi + d) ~= Exp(phi) * Exp(Jr(phi) * d).
inline Eigen::Matrix3d rightJacobianSO3(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  const Eigen::Matrix3d phi_x = skew(phi);
  if (angle < 1e-6) return Eigen::Matrix3d::Identity() - 0.5 * phi_x + phi_x * phi_x / 6.0;
  const double a2 = angle * angle;
  return Eigen::Matrix3d::Identity() - (1.0 - std::cos(angle)) / a2 * phi_x +
         (angle - std::sin(angle)) / (a2 * angle) * phi_x * phi_x;
}

/// Wraps an angle [rad] into [-pi, pi).
inline double wrapAngle(double angle) {
  const double two_pi = 2.0 * M_PI;
  double wrapped = std::fmod(angle + M_PI, two_pi);
  if (wrapped < 0.0) wrapped += two_pi;
  return wrapped - M_PI;
}

/// R_world_body of ZYX Euler angles [rad]. Templated on the scalar so that the vessel model
/// (vessel_model.h) runs on Ceres jets too; the double overload below is what the filters call.
/// `inline` on purpose: GCC inlines templates without it less eagerly, and an out-of-line call
/// cost the MB3D step ~5 %.
template <typename T>
inline Eigen::Matrix<T, 3, 3> rotationFromEuler(const T& roll, const T& pitch, const T& yaw) {
  using std::cos;  // std:: for double, ceres:: (found by ADL) for jets
  using std::sin;
  const T cr = cos(roll), sr = sin(roll);
  const T cp = cos(pitch), sp = sin(pitch);
  const T cy = cos(yaw), sy = sin(yaw);
  Eigen::Matrix<T, 3, 3> r;
  r << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return r;
}
inline Eigen::Matrix3d rotationFromEuler(double roll, double pitch, double yaw) {
  return rotationFromEuler<double>(roll, pitch, yaw);
}

/// ZYX Euler angles (roll, pitch, yaw) [rad] of R_world_body.
inline Eigen::Vector3d eulerFromRotation(const Eigen::Matrix3d& r) {
  const double pitch = std::asin(std::max(-1.0, std::min(1.0, -r(2, 0))));
  return Eigen::Vector3d(std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0)));
}

/// Heading [rad] (yaw of the body x axis about the world down axis, from north).
inline double headingOf(const Eigen::Matrix3d& r_world_body) {
  return std::atan2(r_world_body(1, 0), r_world_body(0, 0));
}

/// d(heading)/d(dtheta) for a world-frame attitude error, R_true = Exp(dtheta) R.
inline Eigen::RowVector3d headingJacobianWorldError(const Eigen::Matrix3d& r) {
  const double horizontal2 = r(0, 0) * r(0, 0) + r(1, 0) * r(1, 0);
  return Eigen::RowVector3d(-r(0, 0) * r(2, 0), -r(1, 0) * r(2, 0), horizontal2) / horizontal2;
}

/// Euler-rate transform T(Theta) of Fossen: dTheta/dt = T * omega_body. Templated like
/// rotationFromEuler.
template <typename T>
inline Eigen::Matrix<T, 3, 3> eulerRateTransform(const T& roll, const T& pitch) {
  using std::cos;
  using std::sin;
  using std::tan;
  const T cr = cos(roll), sr = sin(roll);
  const T cp = cos(pitch), tp = tan(pitch);
  Eigen::Matrix<T, 3, 3> t;
  t << T(1.0), sr * tp, cr * tp, T(0.0), cr, -sr, T(0.0), sr / cp, cr / cp;
  return t;
}
inline Eigen::Matrix3d eulerRateTransform(double roll, double pitch) {
  return eulerRateTransform<double>(roll, pitch);
}

}  // namespace asv_estimation
