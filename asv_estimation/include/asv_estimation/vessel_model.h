// The vessel model of the paper (Eq. 1-4), the project's only implementation of its equations:
// MB3D predicts with all of it, MBCF with its translational rows, and asv_model_identification
// fits its parameters through it (fossen_model.h). Header-only templates on the scalar so that
// Ceres jets differentiate the same code the filters run; plain Eigen, no ROS. The templates are
// declared inline so that GCC inlines them into the filters' steps as it did the old code.
//
// Frames and units as in the filters: eta = [north, east, down [m] (NED), roll, pitch, yaw [rad]
// (ZYX Euler)], nu = [u, v, w [m/s], p, q, r [rad/s]] in the body frame (FRD) at the CoG, tau the
// generalized force [N, N m] in FRD about the CoG. Conversions from other frames (ENU/FLU) stay
// with the callers.
//
// M nu_dot + C(nu) nu + D nu + G eta = tau with M = diag(m, m, m, I_phi, I_theta, I_psi) (rigid
// body and added mass lumped in Table 1's values), C(nu) nu = [m w x v; w x (I w)], D and G
// diagonal (linear damping; the restoring terms of Eq. 4 on the down coordinate, roll and pitch).
#pragma once

#include "asv_estimation/params.h"
#include "asv_estimation/so3.h"

#include <Eigen/Core>

namespace asv_estimation {

template <typename T>
using Vector3T = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Vector6T = Eigen::Matrix<T, 6, 1>;
template <typename T>
using Vector12T = Eigen::Matrix<T, 12, 1>;

/// Table 1 parameters, the mass and the equilibrium, in scalar T (jets when they are fitted).
template <typename T>
struct FossenModel {
  T mass_kg;
  Vector3T<T> inertia_kgm2;            // I_phi, I_theta, I_psi [kg m^2]
  Vector3T<T> linear_damping_kgps;     // D_x, D_y, D_z [kg/s]
  Vector3T<T> angular_damping_kgm2ps;  // D_phi, D_theta, D_psi [kg m^2/s]
  T restoring_z_kgps2;                 // G_z [kg/s^2] on (down - equilibrium_down_m)
  T restoring_roll_kgm2ps2;            // G_phi [kg m^2/s^2] on roll
  T restoring_pitch_kgm2ps2;           // G_theta [kg m^2/s^2] on pitch
  T equilibrium_down_m;                // [m] down coordinate of the CoG at rest
};

/// The model of the filters' configuration (BoatModelParams keeps the YAML's names).
inline FossenModel<double> fossenModelOf(const BoatModelParams& m) {
  FossenModel<double> model;
  model.mass_kg = m.mass_kg;
  model.inertia_kgm2 = m.inertia_kgm2;
  model.linear_damping_kgps = m.damping.head<3>();
  model.angular_damping_kgm2ps = m.damping.tail<3>();
  model.restoring_z_kgps2 = m.restoring_z;
  model.restoring_roll_kgm2ps2 = m.restoring_roll;
  model.restoring_pitch_kgm2ps2 = m.restoring_pitch;
  model.equilibrium_down_m = m.equilibrium_down_m;
  return model;
}

/// G eta of Eq. 4, force rows [N]. The linear model applies it in the body rows directly (roll
/// and pitch are small), which is what the paper and Table 1's fit assume.
template <typename T>
inline Vector3T<T> restoringForce(const FossenModel<T>& m, const T& down_m) {
  return Vector3T<T>(T(0.0), T(0.0), m.restoring_z_kgps2 * (down_m - m.equilibrium_down_m));
}

/// G eta of Eq. 4, moment rows [N m]; no yaw restoring.
template <typename T>
inline Vector3T<T> restoringMoment(const FossenModel<T>& m, const T& roll_rad, const T& pitch_rad) {
  return Vector3T<T>(m.restoring_roll_kgm2ps2 * roll_rad, m.restoring_pitch_kgm2ps2 * pitch_rad,
                     T(0.0));
}

/// nu_1_dot [m/s^2] (FRD) of Eq. 2-4 for the total external force_frd_n (thrust and whatever the
/// caller adds, e.g. an estimated environment force). MBCF calls this alone, with the attitude
/// and angular rate it takes from the IMU.
template <typename T>
inline Vector3T<T> linearAcceleration(const FossenModel<T>& m, const Vector3T<T>& velocity_frd_mps,
                                      const Vector3T<T>& angular_velocity_frd_radps,
                                      const Vector3T<T>& force_frd_n, const T& down_m) {
  return (force_frd_n - m.mass_kg * angular_velocity_frd_radps.cross(velocity_frd_mps) -
          m.linear_damping_kgps.cwiseProduct(velocity_frd_mps) - restoringForce(m, down_m)) /
         m.mass_kg;
}

/// nu_2_dot [rad/s^2] (FRD) of Eq. 2-4 for the external moment_frd_nm about the CoG.
template <typename T>
inline Vector3T<T> angularAcceleration(const FossenModel<T>& m,
                                       const Vector3T<T>& angular_velocity_frd_radps,
                                       const Vector3T<T>& moment_frd_nm, const T& roll_rad,
                                       const T& pitch_rad) {
  const Vector3T<T>& w = angular_velocity_frd_radps;
  const Vector3T<T> inertia_w = m.inertia_kgm2.cwiseProduct(w);
  return (moment_frd_nm - w.cross(inertia_w) - m.angular_damping_kgm2ps.cwiseProduct(w) -
          restoringMoment(m, roll_rad, pitch_rad))
      .cwiseQuotient(m.inertia_kgm2);
}

/// [eta_dot; nu_dot] of Eq. 1-4 for x = [eta; nu] (any 12-vector expression, e.g. the head of a
/// filter state, read in place) and the external generalized force tau_frd. An external force
/// known in the world frame (MB3D's environment force b_e) is added as R^T force_ned_n, with the
/// rotation Eq. 1 computes anyway; nullptr for none. Eq. 1 is eta_dot = J(eta) nu with
/// J = diag(R(Theta), T(Theta)) (so3.h).
template <typename T, typename StateDerived>
inline Vector12T<T> fossenStateDerivative(const FossenModel<T>& m,
                                          const Eigen::MatrixBase<StateDerived>& x,
                                          const Vector6T<T>& tau_frd,
                                          const Vector3T<T>* force_ned_n = nullptr) {
  static_assert(StateDerived::RowsAtCompileTime == 12 && StateDerived::ColsAtCompileTime == 1,
                "x = [eta; nu], 12 values");
  const T& roll = x(3);
  const T& pitch = x(4);
  const Eigen::Matrix<T, 3, 3> r_ned_frd = rotationFromEuler(roll, pitch, x(5));
  const Vector3T<T> velocity_frd = x.template segment<3>(6);
  const Vector3T<T> angular_velocity_frd = x.template segment<3>(9);
  Vector3T<T> force_frd = tau_frd.template head<3>();
  if (force_ned_n != nullptr) force_frd += r_ned_frd.transpose() * *force_ned_n;
  Vector12T<T> xdot;
  xdot.template segment<3>(0) = r_ned_frd * velocity_frd;
  xdot.template segment<3>(3) = eulerRateTransform(roll, pitch) * angular_velocity_frd;
  xdot.template segment<3>(6) =
      linearAcceleration(m, velocity_frd, angular_velocity_frd, force_frd, x(2));
  xdot.template segment<3>(9) = angularAcceleration(
      m, angular_velocity_frd, Vector3T<T>(tau_frd.template tail<3>()), roll, pitch);
  return xdot;
}

}  // namespace asv_estimation
