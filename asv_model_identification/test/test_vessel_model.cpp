// The one vessel model (asv_estimation/vessel_model.h) against frozen copies of the equations it
// replaced: the identifier's templated fossenDerivative (double and Ceres jets, values and
// derivatives), Mb3dFilter::derivative and MbcfFilter's derivative and accelerometer model. The
// copies are the code as it was before the unification and must not be edited.
#include "asv_model_identification/fossen_model.h"

#include <asv_estimation/mb3d_filter.h>
#include <asv_estimation/mbcf_filter.h>
#include <asv_estimation/params.h>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

namespace asv_model_identification {
namespace {

using asv_estimation::BoatModelParams;
using asv_estimation::Mb3dFilter;
using asv_estimation::MbcfFilter;
using Eigen::Matrix3d;
using Eigen::Vector3d;

// ---- Frozen copies of the old equations (reference; do not edit). ----

template <typename T>
void oldFossenDerivative(const T* x, const double* tau, const T* p, double mass_kg,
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
  xdot[0] = cy * cp * u + (cy * sp * sr - sy * cr) * v + (cy * sp * cr + sy * sr) * w;
  xdot[1] = sy * cp * u + (sy * sp * sr + cy * cr) * v + (sy * sp * cr - cy * sr) * w;
  xdot[2] = -sp * u + cp * sr * v + cp * cr * w;
  xdot[3] = wp + sr * tp * wq + cr * tp * wr;
  xdot[4] = cr * wq - sr * wr;
  xdot[5] = (sr * wq + cr * wr) / cp;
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

Matrix3d oldRotationFromEuler(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  Matrix3d r;
  r << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return r;
}

Matrix3d oldEulerRateTransform(double roll, double pitch) {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), tp = std::tan(pitch);
  Matrix3d t;
  t << 1.0, sr * tp, cr * tp, 0.0, cr, -sr, 0.0, sr / cp, cr / cp;
  return t;
}

Mb3dFilter::StateVector oldMb3dDerivative(const Mb3dFilter::StateVector& x, const Vector6d& tau,
                                          const BoatModelParams& m) {
  using F = Mb3dFilter;
  const double roll = x(F::kEuler), pitch = x(F::kEuler + 1), yaw = x(F::kEuler + 2);
  const Vector3d v = x.segment<3>(F::kLinVel);
  const Vector3d w = x.segment<3>(F::kAngVel);
  const Vector3d inertia_w = m.inertia_kgm2.cwiseProduct(w);
  F::StateVector xdot = F::StateVector::Zero();
  xdot.segment<3>(F::kPos) = oldRotationFromEuler(roll, pitch, yaw) * v;
  xdot.segment<3>(F::kEuler) = oldEulerRateTransform(roll, pitch) * w;
  const Vector3d restoring_force(0.0, 0.0, m.restoring_z * (x(F::kPos + 2) - m.equilibrium_down_m));
  const Vector3d restoring_moment(m.restoring_roll * roll, m.restoring_pitch * pitch, 0.0);
  const Vector3d environment_frd = oldRotationFromEuler(roll, pitch, yaw).transpose() *
                                   Vector3d(x(F::kEnvForce), x(F::kEnvForce + 1), 0.0);
  const Vector3d linear_damping =
      m.damping.head<3>() + Vector3d(x(F::kDampingError), x(F::kDampingError + 1), 0.0);
  xdot.segment<3>(F::kLinVel) = (tau.head<3>() + environment_frd - m.mass_kg * w.cross(v) -
                                 linear_damping.cwiseProduct(v) - restoring_force) /
                                m.mass_kg;
  xdot.segment<3>(F::kAngVel) =
      (tau.tail<3>() - w.cross(inertia_w) - m.damping.tail<3>().cwiseProduct(w) - restoring_moment)
          .cwiseQuotient(m.inertia_kgm2);
  return xdot;
}

Vector3d oldMbcfLinearDamping(const MbcfFilter::StateVector& y, const BoatModelParams& m) {
  return m.damping.head<3>() +
         Vector3d(y(MbcfFilter::kDampingError), y(MbcfFilter::kDampingError + 1), 0.0);
}

MbcfFilter::StateVector oldMbcfDerivative(const MbcfFilter::StateVector& y, const Matrix3d& r,
                                          const Vector3d& omega, const Vector3d& force,
                                          const BoatModelParams& m) {
  using F = MbcfFilter;
  F::StateVector ydot = F::StateVector::Zero();
  const Vector3d v = y.segment<3>(F::kVel);
  ydot.segment<3>(F::kPos) = r * v;
  const Vector3d restoring(0.0, 0.0, m.restoring_z * (y(F::kPos + 2) - m.equilibrium_down_m));
  const Vector3d environment_frd =
      r.transpose() * Vector3d(y(F::kEnvForce), y(F::kEnvForce + 1), 0.0);
  ydot.segment<3>(F::kVel) = (force + environment_frd - m.mass_kg * omega.cross(v) -
                              oldMbcfLinearDamping(y, m).cwiseProduct(v) - restoring) /
                             m.mass_kg;
  return ydot;
}

Vector3d oldMbcfModelAcceleration(const MbcfFilter::StateVector& y, const Matrix3d& r,
                                  const Vector3d& force, const BoatModelParams& m) {
  using F = MbcfFilter;
  const Vector3d restoring(0.0, 0.0, m.restoring_z * (y(F::kPos + 2) - m.equilibrium_down_m));
  const Vector3d environment_frd =
      r.transpose() * Vector3d(y(F::kEnvForce), y(F::kEnvForce + 1), 0.0);
  return (force + environment_frd - oldMbcfLinearDamping(y, m).cwiseProduct(y.segment<3>(F::kVel)) -
          restoring) /
         m.mass_kg;
}

// ---- Random inputs ----

constexpr int kTrials = 500;
constexpr double kTolerance = 1e-12;

/// A model away from Table 1 (every parameter distinct) with an equilibrium off zero.
BoatModelParams randomModel(std::mt19937* rng) {
  std::uniform_real_distribution<double> scale(0.5, 2.0);
  ParameterVector p = parametersOf(BoatModelParams());
  for (int i = 0; i < kParameterCount; ++i) p(i) *= scale(*rng);
  BoatModelParams m = withParameters(BoatModelParams(), p);
  m.mass_kg *= scale(*rng);
  m.equilibrium_down_m = 0.1 * (scale(*rng) - 1.0);
  return m;
}

/// Roll and pitch within +-0.6 rad (away from the Euler singularity), yaw anywhere, speeds and
/// rates of a small boat, forces of its thrusters and the environment states.
template <int N>
Eigen::Matrix<double, N, 1> randomState(std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix<double, N, 1> x;
  for (int i = 0; i < N; ++i) x(i) = 3.0 * u(*rng);
  return x;
}

Vector6d randomWrench(std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vector6d tau;
  for (int i = 0; i < 6; ++i) tau(i) = (i < 3 ? 300.0 : 80.0) * u(*rng);
  return tau;
}

double relativeError(double value, double reference) {
  return std::abs(value - reference) / (1.0 + std::abs(reference));
}

TEST(VesselModel, IdentifierDerivativeEqualsOldEquationsInDouble) {
  std::mt19937 rng(11);
  double worst = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const BoatModelParams m = randomModel(&rng);
    State12 x = randomState<12>(&rng);
    x(3) *= 0.2;
    x(4) *= 0.2;
    const Vector6d tau = randomWrench(&rng);
    const ParameterVector p = parametersOf(m);
    State12 expected, actual;
    oldFossenDerivative(x.data(), tau.data(), p.data(), m.mass_kg, m.equilibrium_down_m,
                        expected.data());
    fossenDerivative(x.data(), tau.data(), p.data(), m.mass_kg, m.equilibrium_down_m,
                     actual.data());
    for (int i = 0; i < 12; ++i) worst = std::max(worst, relativeError(actual(i), expected(i)));
  }
  std::printf("identifier model, double: worst relative difference %.3g\n", worst);
  EXPECT_LT(worst, kTolerance);
}

TEST(VesselModel, IdentifierDerivativeEqualsOldEquationsInJets) {
  // Jets on the 12 parameters and the equilibrium (what the fit differentiates) and on a state
  // that carries derivatives from earlier RK4 stages (one dual part per state, offset by 13).
  constexpr int kJetDim = kParameterCount + 1 + 12;
  using Jet = ceres::Jet<double, kJetDim>;
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst_value = 0.0, worst_derivative = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const BoatModelParams m = randomModel(&rng);
    const ParameterVector pd = parametersOf(m);
    State12 xd = randomState<12>(&rng);
    xd(3) *= 0.2;
    xd(4) *= 0.2;
    const Vector6d tau = randomWrench(&rng);
    Jet p[kParameterCount], x[12], expected[12], actual[12];
    for (int i = 0; i < kParameterCount; ++i) p[i] = Jet(pd(i), i);
    const Jet equilibrium(m.equilibrium_down_m, kParameterCount);
    for (int i = 0; i < 12; ++i) {
      x[i] = Jet(xd(i), kParameterCount + 1 + i);
      x[i].v(0) = u(rng);  // as if x already depended on D_x
    }
    oldFossenDerivative(x, tau.data(), p, m.mass_kg, equilibrium, expected);
    fossenDerivative(x, tau.data(), p, m.mass_kg, equilibrium, actual);
    for (int i = 0; i < 12; ++i) {
      worst_value = std::max(worst_value, relativeError(actual[i].a, expected[i].a));
      for (int k = 0; k < kJetDim; ++k)
        worst_derivative =
            std::max(worst_derivative, relativeError(actual[i].v(k), expected[i].v(k)));
    }
  }
  std::printf("identifier model, jets: worst relative difference %.3g (values), %.3g (dual)\n",
              worst_value, worst_derivative);
  EXPECT_LT(worst_value, kTolerance);
  EXPECT_LT(worst_derivative, kTolerance);
}

TEST(VesselModel, Mb3dDerivativeEqualsOldEquations) {
  std::mt19937 rng(13);
  double worst = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const BoatModelParams m = randomModel(&rng);
    Mb3dFilter::StateVector x = randomState<Mb3dFilter::kDim>(&rng);
    x(Mb3dFilter::kEuler) *= 0.2;
    x.segment<2>(Mb3dFilter::kEnvForce) *= 10.0;      // [N]
    x.segment<2>(Mb3dFilter::kDampingError) *= 10.0;  // [kg/s]
    x(Mb3dFilter::kEuler + 1) *= 0.2;
    const Vector6d tau = randomWrench(&rng);
    const Mb3dFilter::StateVector expected = oldMb3dDerivative(x, tau, m);
    const Mb3dFilter::StateVector actual = Mb3dFilter::derivative(x, tau, m);
    for (int i = 0; i < Mb3dFilter::kDim; ++i)
      worst = std::max(worst, relativeError(actual(i), expected(i)));
  }
  std::printf("MB3D model: worst relative difference %.3g\n", worst);
  EXPECT_LT(worst, kTolerance);
}

TEST(VesselModel, MbcfDerivativeAndAccelerometerModelEqualOldEquations) {
  std::mt19937 rng(14);
  double worst = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const BoatModelParams m = randomModel(&rng);
    MbcfFilter::StateVector y = randomState<MbcfFilter::kDim>(&rng);
    y.segment<2>(MbcfFilter::kEnvForce) *= 10.0;
    y.segment<2>(MbcfFilter::kDampingError) *= 10.0;
    const Vector3d euler = 0.5 * randomState<3>(&rng);
    const Matrix3d r = oldRotationFromEuler(euler.x(), euler.y(), 3.0 * euler.z());
    const Vector3d omega = randomState<3>(&rng) / 3.0;
    const Vector3d force = randomWrench(&rng).head<3>();
    const MbcfFilter::StateVector expected = oldMbcfDerivative(y, r, omega, force, m);
    const MbcfFilter::StateVector actual = MbcfFilter::derivative(y, r, omega, force, m);
    for (int i = 0; i < MbcfFilter::kDim; ++i)
      worst = std::max(worst, relativeError(actual(i), expected(i)));
    const Vector3d expected_acc = oldMbcfModelAcceleration(y, r, force, m);
    const Vector3d actual_acc = MbcfFilter::modelAcceleration(y, r, force, m);
    for (int i = 0; i < 3; ++i)
      worst = std::max(worst, relativeError(actual_acc(i), expected_acc(i)));
  }
  std::printf("MBCF model: worst relative difference %.3g\n", worst);
  EXPECT_LT(worst, kTolerance);
}

}  // namespace
}  // namespace asv_model_identification
