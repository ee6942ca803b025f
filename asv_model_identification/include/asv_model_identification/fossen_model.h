// The linear Fossen model of the paper (Eq. 1-4) exactly as asv_estimation's MB3D filter writes it
// (Mb3dFilter::derivative), templated so that Ceres can differentiate the prediction error with
// respect to the parameters. test_fossen_model checks both against each other numerically.
//
// State x (12) = [north, east, down [m] (NED), roll, pitch, yaw [rad] (ZYX),
//                 u, v, w [m/s], p, q, r [rad/s] (FRD body at the CoG)].
#pragma once

#include <asv_estimation/params.h>

#include <Eigen/Core>

#include <array>
#include <cmath>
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

/// xdot of Eq. 1-4 for the Table 1 parameters `p` (kParameterCount values), mass [kg], the
/// equilibrium down coordinate [m] of the CoG and the generalized thrust force tau (FRD, [N], [N
/// m]).
template <typename T>
void fossenDerivative(const T* x, const double* tau, const T* p, double mass_kg,
                      const T& equilibrium_down_m, T* xdot) {
  using std::cos;
  using std::sin;
  using std::tan;
  const T& roll = x[3];
  const T& pitch = x[4];
  const T& yaw = x[5];
  const T cr = cos(roll), sr = sin(roll), cp = cos(pitch), sp = sin(pitch), tp = tan(pitch);
  const T cy = cos(yaw), sy = sin(yaw);
  const T& u = x[6];
  const T& v = x[7];
  const T& w = x[8];
  const T& wp = x[9];
  const T& wq = x[10];
  const T& wr = x[11];
  // Eq. 1: eta_dot = J(eta) nu (ZYX rotation and Euler-rate transform).
  xdot[0] = cy * cp * u + (cy * sp * sr - sy * cr) * v + (cy * sp * cr + sy * sr) * w;
  xdot[1] = sy * cp * u + (sy * sp * sr + cy * cr) * v + (sy * sp * cr - cy * sr) * w;
  xdot[2] = -sp * u + cp * sr * v + cp * cr * w;
  xdot[3] = wp + sr * tp * wq + cr * tp * wr;
  xdot[4] = cr * wq - sr * wr;
  xdot[5] = (sr * wq + cr * wr) / cp;
  // Eq. 2-4: M nu_dot = tau - C(nu) nu - D nu - G eta with C(nu) nu = [m w x v; w x (I w)].
  const T m(mass_kg);
  xdot[6] = (T(tau[0]) - m * (wq * w - wr * v) - p[kDx] * u) / m;
  xdot[7] = (T(tau[1]) - m * (wr * u - wp * w) - p[kDy] * v) / m;
  xdot[8] =
      (T(tau[2]) - m * (wp * v - wq * u) - p[kDz] * w - p[kGz] * (x[2] - equilibrium_down_m)) / m;
  const T ip = p[kIphi] * wp, iq = p[kItheta] * wq, ir = p[kIpsi] * wr;
  xdot[9] = (T(tau[3]) - (wq * ir - wr * iq) - p[kDphi] * wp - p[kGphi] * roll) / p[kIphi];
  xdot[10] = (T(tau[4]) - (wr * ip - wp * ir) - p[kDtheta] * wq - p[kGtheta] * pitch) / p[kItheta];
  xdot[11] = (T(tau[5]) - (wp * iq - wq * ip) - p[kDpsi] * wr) / p[kIpsi];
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
