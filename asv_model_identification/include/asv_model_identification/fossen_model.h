// The paper's linear Fossen model (Eq. 1-4) for the identifier: a thin adapter from the Table 1
// parameter vector that Ceres differentiates to asv_estimation's model (vessel_model.h, the one
// implementation MB3D predicts with), and the RK4 step the fit integrates it with.
//
// State x (12) = [north, east, down [m] (NED), roll, pitch, yaw [rad] (ZYX),
//                 u, v, w [m/s], p, q, r [rad/s] (FRD body at the CoG)].
#pragma once

#include <asv_estimation/params.h>
#include <asv_estimation/vessel_model.h>

#include <Eigen/Core>

#include <array>
#include <string>

namespace asv_model_identification {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using State12 = Eigen::Matrix<double, 12, 1>;

/// The identified parameters in paper Table 1 order.
enum ParameterIndex : int {
  kDx = 0,
  kDy,
  kDz,
  kDphi,
  kDtheta,
  kDpsi,
  kIphi,
  kItheta,
  kIpsi,
  kGz,
  kGphi,
  kGtheta,
  kParameterCount
};
using ParameterVector = Eigen::Matrix<double, kParameterCount, 1>;

/// Table 1 symbol of a parameter ("D_x", ...) and its unit ("kg/s", ...).
const char* parameterName(int index);
const char* parameterUnit(int index);

/// Table 1 parameters of an estimator model, and the model with them replaced.
ParameterVector parametersOf(const asv_estimation::BoatModelParams& model);
asv_estimation::BoatModelParams withParameters(const asv_estimation::BoatModelParams& model,
                                               const ParameterVector& parameters);

/// The model of asv_estimation (vessel_model.h) with the Table 1 parameters `p`
/// (kParameterCount values), in the scalar the fit differentiates.
template <typename T>
inline asv_estimation::FossenModel<T> fossenModel(const T* p, double mass_kg,
                                                  const T& equilibrium_down_m) {
  asv_estimation::FossenModel<T> m;
  m.mass_kg = T(mass_kg);
  m.inertia_kgm2 << p[kIphi], p[kItheta], p[kIpsi];
  m.linear_damping_kgps << p[kDx], p[kDy], p[kDz];
  m.angular_damping_kgm2ps << p[kDphi], p[kDtheta], p[kDpsi];
  m.restoring_z_kgps2 = p[kGz];
  m.restoring_roll_kgm2ps2 = p[kGphi];
  m.restoring_pitch_kgm2ps2 = p[kGtheta];
  m.equilibrium_down_m = equilibrium_down_m;
  return m;
}

/// xdot of Eq. 1-4 (asv_estimation::fossenStateDerivative) for the Table 1 parameters `p`, mass
/// [kg], the equilibrium down coordinate [m] of the CoG and the generalized thrust force tau
/// (FRD, [N], [N m]). Raw arrays because rk4Step and Ceres work on them.
template <typename T>
inline void fossenDerivative(const T* x, const double* tau, const T* p, double mass_kg,
                             const T& equilibrium_down_m, T* xdot) {
  using Vector12T = asv_estimation::Vector12T<T>;
  const Vector6d tau_frd = Eigen::Map<const Vector6d>(tau);
  Eigen::Map<Vector12T> xdot_out(xdot);
  xdot_out = asv_estimation::fossenStateDerivative<T>(fossenModel(p, mass_kg, equilibrium_down_m),
                                                      Eigen::Map<const Vector12T>(x),
                                                      tau_frd.template cast<T>());
}

/// One classical Runge-Kutta step of length h [s] with tau held over the step. RK4 rather than
/// MB3D's Euler step: the fit must recover the continuous-time parameters, and an Euler step of
/// 10 ms would bias the lightly damped roll (it adds about omega^2 dt / 2 of negative damping).
template <typename T>
void rk4Step(const double* tau, const T* p, double mass_kg, const T& equilibrium_down_m, double h,
             T* x) {
  std::array<T, 12> k1, k2, k3, k4, stage;
  fossenDerivative(x, tau, p, mass_kg, equilibrium_down_m, k1.data());
  for (int i = 0; i < 12; ++i) stage[i] = x[i] + T(0.5 * h) * k1[i];
  fossenDerivative(stage.data(), tau, p, mass_kg, equilibrium_down_m, k2.data());
  for (int i = 0; i < 12; ++i) stage[i] = x[i] + T(0.5 * h) * k2[i];
  fossenDerivative(stage.data(), tau, p, mass_kg, equilibrium_down_m, k3.data());
  for (int i = 0; i < 12; ++i) stage[i] = x[i] + T(h) * k3[i];
  fossenDerivative(stage.data(), tau, p, mass_kg, equilibrium_down_m, k4.data());
  for (int i = 0; i < 12; ++i) {
    x[i] += T(h / 6.0) * (k1[i] + T(2.0) * k2[i] + T(2.0) * k3[i] + k4[i]);
  }
}

}  // namespace asv_model_identification
