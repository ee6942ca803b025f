// Every analytic Jacobian of the three filters against central numerical differences.
#include "asv_estimation/ic_filter.h"
#include "asv_estimation/mb3d_filter.h"
#include "asv_estimation/mbcf_filter.h"
#include "asv_estimation/so3.h"

#include <gtest/gtest.h>

namespace asv_estimation {
namespace {

constexpr double kStep = 1e-6;

IcNominalState someIcState() {
  IcNominalState x;
  x.position_ned = Eigen::Vector3d(12.0, -3.0, 0.4);
  x.attitude = Eigen::Quaterniond(rotationFromEuler(0.1, -0.07, 2.3));
  x.velocity_ned = Eigen::Vector3d(0.8, -0.5, 0.05);
  x.gyro_bias = Eigen::Vector3d(0.01, -0.02, 0.005);
  x.accel_bias = Eigen::Vector3d(0.05, 0.02, -0.04);
  return x;
}

TEST(IcJacobians, TransitionMatchesNumericalDifferentiation) {
  const IcNominalState x = someIcState();
  const Eigen::Vector3d gyro(0.3, -0.2, 0.5), force(0.8, -0.4, -9.6);
  const double dt = 0.01, g = 9.81;
  const IcFilter::Covariance f = IcFilter::transitionJacobian(x, gyro, force, dt);
  const IcNominalState x_next = IcFilter::propagate(x, gyro, force, dt, g);
  IcFilter::Covariance numeric;
  for (int i = 0; i < IcFilter::kDim; ++i) {
    IcFilter::ErrorVector d = IcFilter::ErrorVector::Zero();
    d(i) = kStep;
    const auto plus = IcFilter::propagate(IcFilter::boxplus(x, d), gyro, force, dt, g);
    const auto minus = IcFilter::propagate(IcFilter::boxplus(x, -d), gyro, force, dt, g);
    numeric.col(i) =
        (IcFilter::boxminus(plus, x_next) - IcFilter::boxminus(minus, x_next)) / (2.0 * kStep);
  }
  EXPECT_LT((f - numeric).cwiseAbs().maxCoeff(), 1e-7) << "analytic\n"
                                                       << f << "\nnumeric\n"
                                                       << numeric;
}

TEST(IcJacobians, StructuredCovariancePropagationEqualsDenseProduct) {
  const IcNominalState x = someIcState();
  const Eigen::Vector3d gyro(0.3, -0.2, 0.5), force(0.8, -0.4, -9.6);
  const double dt = 0.01;
  Eigen::Matrix<double, 15, 15> a = Eigen::Matrix<double, 15, 15>::Random();
  const IcFilter::Covariance p = a * a.transpose() + IcFilter::Covariance::Identity();
  const IcFilter::Covariance f = IcFilter::transitionJacobian(x, gyro, force, dt);
  const IcFilter::Covariance dense = f * p * f.transpose();
  const IcFilter::Covariance structured = IcFilter::propagateCovariance(p, x, gyro, force, dt);
  EXPECT_LT((dense - structured).cwiseAbs().maxCoeff(), 1e-12 * dense.cwiseAbs().maxCoeff());
}

TEST(IcJacobians, GpsAndHeadingMatchNumericalDifferentiation) {
  const IcNominalState x = someIcState();
  const Eigen::Vector3d lever(0.3, -0.1, -0.6);
  const auto h_gps = IcFilter::gpsJacobian(x, lever);
  const auto h_heading = IcFilter::headingJacobian(x);
  for (int i = 0; i < IcFilter::kDim; ++i) {
    IcFilter::ErrorVector d = IcFilter::ErrorVector::Zero();
    d(i) = kStep;
    const Eigen::Vector3d num_gps = (IcFilter::predictGps(IcFilter::boxplus(x, d), lever) -
                                     IcFilter::predictGps(IcFilter::boxplus(x, -d), lever)) /
                                    (2.0 * kStep);
    EXPECT_LT((h_gps.col(i) - num_gps).cwiseAbs().maxCoeff(), 1e-8) << "column " << i;
    const double num_heading = wrapAngle(IcFilter::predictHeading(IcFilter::boxplus(x, d)) -
                                         IcFilter::predictHeading(IcFilter::boxplus(x, -d))) /
                               (2.0 * kStep);
    EXPECT_NEAR(h_heading(0, i), num_heading, 1e-8) << "column " << i;
  }
}

Mb3dFilter::StateVector someMb3dState() {
  Mb3dFilter::StateVector x;
  x << 5.0, -2.0, 0.03, 0.08, -0.05, 1.2, 0.9, -0.1, 0.02, 0.05, -0.03, 0.12, 0.01, -0.004, 0.002,
      14.0, -9.0,      // environmental force north, east [N]
      -25.0, -600.0,   // damping errors dD_x, dD_y [kg/s]
      0.8, -1.1, 1.5;  // GPS offset north, east, down [m]
  return x;
}

TEST(Mb3dJacobians, ModelDerivativeMatchesNumericalDifferentiation) {
  BoatModelParams model;
  model.equilibrium_down_m = 0.01;
  const Mb3dFilter::StateVector x = someMb3dState();
  Vector6d tau;
  tau << 70.0, 3.0, -5.0, 0.5, -0.3, 8.0;
  const Mb3dFilter::Covariance a = Mb3dFilter::derivativeJacobian(x, model);
  Mb3dFilter::Covariance numeric;
  for (int i = 0; i < Mb3dFilter::kDim; ++i) {
    Mb3dFilter::StateVector d = Mb3dFilter::StateVector::Zero();
    d(i) = kStep;
    numeric.col(i) =
        (Mb3dFilter::derivative(x + d, tau, model) - Mb3dFilter::derivative(x - d, tau, model)) /
        (2.0 * kStep);
  }
  EXPECT_LT((a - numeric).cwiseAbs().maxCoeff(), 1e-6) << "analytic\n"
                                                       << a << "\nnumeric\n"
                                                       << numeric;
  // F = I + dt A is then the Jacobian of the Euler step x + dt xdot by construction.
}

TEST(Mb3dJacobians, MeasurementJacobiansMatchNumericalDifferentiation) {
  const Mb3dFilter::StateVector x = someMb3dState();
  const Eigen::Vector3d lever(0.3, -0.1, -0.6);
  const auto h_gps = Mb3dFilter::gpsJacobian(x, lever);
  const auto h_gyro = Mb3dFilter::gyroJacobian();
  const auto h_heading = Mb3dFilter::headingJacobian();
  for (int i = 0; i < Mb3dFilter::kDim; ++i) {
    Mb3dFilter::StateVector d = Mb3dFilter::StateVector::Zero();
    d(i) = kStep;
    const Eigen::Vector3d num_gps =
        (Mb3dFilter::predictGps(x + d, lever) - Mb3dFilter::predictGps(x - d, lever)) /
        (2.0 * kStep);
    EXPECT_LT((h_gps.col(i) - num_gps).cwiseAbs().maxCoeff(), 1e-8) << "column " << i;
    const Eigen::Vector3d num_gyro =
        (Mb3dFilter::predictGyro(x + d) - Mb3dFilter::predictGyro(x - d)) / (2.0 * kStep);
    EXPECT_LT((h_gyro.col(i) - num_gyro).cwiseAbs().maxCoeff(), 1e-8) << "column " << i;
    // The compass measures the yaw state itself.
    const double num_heading =
        ((x + d)(Mb3dFilter::kEuler + 2) - (x - d)(Mb3dFilter::kEuler + 2)) / (2.0 * kStep);
    EXPECT_NEAR(h_heading(0, i), num_heading, 1e-9);
  }
}

TEST(MbcfJacobians, ReducedModelAndGpsMatchNumericalDifferentiation) {
  BoatModelParams model;
  const Eigen::Matrix3d r = rotationFromEuler(0.05, -0.03, 0.8);
  const Eigen::Vector3d omega(0.02, -0.05, 0.1), force(75.0, 2.0, -3.0);
  MbcfFilter::StateVector y;
  // ..., environmental force N, E [N], damping errors dD_x, dD_y [kg/s], GPS offset NED [m]
  y << 3.0, 4.0, 0.02, 1.1, -0.2, 0.03, 14.0, -9.0, -25.0, -600.0, 0.8, -1.1, 1.5;
  const MbcfFilter::Covariance a = MbcfFilter::derivativeJacobian(y, r, omega, model);
  const Eigen::Vector3d lever(0.3, -0.1, -0.6);
  const auto h = MbcfFilter::gpsJacobian();
  for (int i = 0; i < MbcfFilter::kDim; ++i) {
    MbcfFilter::StateVector d = MbcfFilter::StateVector::Zero();
    d(i) = kStep;
    const MbcfFilter::StateVector num = (MbcfFilter::derivative(y + d, r, omega, force, model) -
                                         MbcfFilter::derivative(y - d, r, omega, force, model)) /
                                        (2.0 * kStep);
    EXPECT_LT((a.col(i) - num).cwiseAbs().maxCoeff(), 1e-7) << "column " << i;
    const Eigen::Vector3d num_gps =
        (MbcfFilter::predictGps(y + d, r, lever) - MbcfFilter::predictGps(y - d, r, lever)) /
        (2.0 * kStep);
    EXPECT_LT((h.col(i) - num_gps).cwiseAbs().maxCoeff(), 1e-8) << "column " << i;
  }
}

TEST(MbcfCorrection, VexFormMatchesCrossProductAndReducesTheError) {
  // -vex(k/2 (v v_hat^T - v_hat v^T)) = k/2 v x v_hat: rotating the estimate along it closes the
  // gap.
  const Eigen::Vector3d v = Eigen::Vector3d(0.2, -0.1, 1.0).normalized();
  const Eigen::Vector3d v_hat = Eigen::Vector3d(0.0, 0.15, 1.0).normalized();
  const Eigen::Vector3d w = MbcfFilter::correction(v, v_hat, 2.0);
  EXPECT_LT((w - v.cross(v_hat)).norm(), 1e-12);
  // The estimate's body-frame direction moves as v_hat_dot = -w x v_hat (R_hat_dot = R_hat [w]x).
  const Eigen::Vector3d v_hat_next = (v_hat - 0.01 * w.cross(v_hat)).normalized();
  EXPECT_LT((v_hat_next - v).norm(), (v_hat - v).norm());
}

}  // namespace
}  // namespace asv_estimation
