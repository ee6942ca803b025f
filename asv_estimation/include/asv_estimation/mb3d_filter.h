// Model-based 3-D EKF (paper Section 2.2): Fossen's model (Eq. 1-4) as the prediction, GPS
// (antenna lever arm), compass and gyroscope (omega = nu_2 + b_g) as updates. Accelerometers are
// not used, as in the paper.
//
// State x (25) = [eta (6), nu (6), b_g (3), b_e (2), dD (2), b_gps (3), b_map (3)]:
//   eta = [north, east, down [m] (NED), roll phi, pitch theta, yaw psi [rad] (ZYX)],
//   nu  = [u, v, w [m/s], p, q, r [rad/s]] in the body frame (FRD) at the CoG,
//   b_g = gyroscope bias [rad/s],
//   b_e = environmental force north, east [N] (wind, current, wave drift; a random walk, see
//         EnvironmentForceParams), entering Eq. 2 as tau + R^T (b_e, 0); zero and frozen when
//         disabled,
//   dD  = error of Table 1's surge and sway damping D_x, D_y [kg/s] (random walks, see
//         DampingErrorParams), entering Eq. 2 as -(D + diag(dD, 0)) nu_1; zero and frozen when
//         disabled,
//   b_gps = slowly varying GPS error north, east, down [m] (first-order Gauss-Markov, see
//         GpsOffsetParams), added to the predicted fix; zero and frozen when disabled,
//   b_map = offset of the shore map (map minus world coordinates, NED) [m], constant up to a
//         slow random walk, added to the predicted map fix; zero and frozen until a map is
//         anchored (Estimator::addMapFix).
// Restoring force: the paper's G_z acts on eta_z measured from the equilibrium, so the model
// uses g_z = G_z (down - equilibrium_down_m); equilibrium_down_m is the CoG's down coordinate at
// rest in the world frame (configuration, 0 when the world origin sits at the resting CoG depth).
// Discretization x_{k+1} = x_k + dt xdot_k with the fixed step model.integration_dt_s; a shorter
// last step reaches a measurement stamp exactly. F = I + dt d(xdot)/dx (analytic); P = F P F^T + Q
// is propagated by blocks (Estimator::propagateModelCovariance): only eta and nu (the first 12
// states) are coupled densely; the gyro bias, model-error and offset states have identity or
// diagonal transitions.
#pragma once

#include "asv_estimation/boat_model.h"
#include "asv_estimation/estimator.h"

#include <Eigen/Core>

namespace asv_estimation {

class Mb3dFilter : public Estimator {
 public:
  static constexpr int kDim = 25;
  using StateVector = Eigen::Matrix<double, kDim, 1>;
  using Covariance = Eigen::Matrix<double, kDim, kDim>;
  static constexpr int kPos = 0, kEuler = 3, kLinVel = 6, kAngVel = 9, kBias = 12, kEnvForce = 15,
                       kDampingError = 17, kGpsOffset = 19, kMapOffset = 22;
  /// eta and nu: the states the model couples densely (the core of propagateModelCovariance).
  static constexpr int kCoreDim = 12;

  explicit Mb3dFilter(const Mb3dParams& params);

  const char* name() const override { return "mb3d"; }
  bool initialized() const override { return initialized_; }
  NavState state() const override;

  void processImu(const ImuSample& imu) override;
  void processGps(const GpsSample& gps) override;
  void processCompass(const CompassSample& compass) override;
  void processThrust(const ThrustSample& thrust) override;
  void processMapFix(const MapFixSample& fix, const Eigen::Vector3d& motion_since_fix_ned,
                     double delay_s) override;
  bool anchorMapToCurrentEstimate(
      const Eigen::Vector3d& map_minus_own_estimate_ned = Eigen::Vector3d::Zero()) override;

  void initialize(double stamp, const StateVector& x, const Covariance& p);
  const StateVector& x() const { return x_; }
  const Covariance& covariance() const { return covariance_; }
  double time() const { return time_; }
  /// Advances the state to `stamp` with the held thrust (used before each update).
  void predictTo(double stamp);

  // The model, exposed for the Jacobian tests.
  static StateVector derivative(const StateVector& x, const Vector6d& tau,
                                const BoatModelParams& model);
  /// Dense A = d(xdot)/dx (25 x 25) of the non-zero blocks of modelJacobian.
  static Covariance derivativeJacobian(const StateVector& x, const BoatModelParams& model);
  static Eigen::Vector3d predictGps(const StateVector& x, const Eigen::Vector3d& lever_frd);
  static Eigen::Matrix<double, 3, kDim> gpsJacobian(const StateVector& x,
                                                    const Eigen::Vector3d& lever_frd);
  static Eigen::Vector3d predictGyro(const StateVector& x);
  static Eigen::Matrix<double, 3, kDim> gyroJacobian();
  static Eigen::Matrix<double, 1, kDim> headingJacobian();

 protected:
  int expectedThrusterCount() const override {
    return params_.model.thrust_commands ? static_cast<int>(params_.model.thrusters.size()) : -1;
  }
  double maxThrust() const override { return params_.model.max_thrust_n; }
  void reset() override;
  void applyMapOffsetPrior() override;

 private:
  using CoreMatrix = Eigen::Matrix<double, kCoreDim, kCoreDim>;
  /// The non-zero blocks of d(xdot)/dx (see Estimator::ModelJacobian).
  static ModelJacobian<kCoreDim> modelJacobian(const StateVector& x, const BoatModelParams& model);
  void step(double dt);
  /// Q of a step over dt [s], added to the diagonal of P (`gps_offset_decay` from decayGpsOffset).
  void addProcessNoise(double dt, double gps_offset_decay);
  /// Keeps D + dD >= min_damping_fraction D (a negative damping would make the model unstable).
  void clampDampingError();
  void tryInitialize(double stamp);
  template <int N>
  void applyUpdate(const Eigen::Matrix<double, N, 1>& innovation,
                   const Eigen::Matrix<double, N, kDim>& h, const Eigen::Matrix<double, N, N>& r);

  Mb3dParams params_;
  ThrustInput thrust_;
  bool initialized_ = false;
  double time_ = 0.0;
  StateVector x_ = StateVector::Zero();
  Covariance covariance_ = Covariance::Identity();
  bool have_gps_ = false, have_compass_ = false, have_imu_ = false;
  GpsSample init_gps_;
  CompassSample init_compass_;
  ImuSample last_imu_;
};

/// d(R(Theta) v)/dTheta for ZYX Euler angles: columns are d/droll, d/dpitch, d/dyaw.
Eigen::Matrix3d rotatedVectorEulerJacobian(double roll, double pitch, double yaw,
                                           const Eigen::Vector3d& v);
/// d(R(Theta)^T v)/dTheta: a world-frame vector seen in the body frame.
Eigen::Matrix3d inverseRotatedVectorEulerJacobian(double roll, double pitch, double yaw,
                                                  const Eigen::Vector3d& v);
/// d(T(Theta) w)/dTheta (the yaw column is zero).
Eigen::Matrix3d eulerRateEulerJacobian(double roll, double pitch, const Eigen::Vector3d& w);

}  // namespace asv_estimation
