// Complementary attitude filter + reduced model-based EKF (paper Section 2.3).
//
// Attitude: Mahony's passive complementary filter on q_hat = R_ned_frd and gyro bias b_hat:
//   omega_c = -vex(sum_i k_i/2 (v_i v_hat_i^T - v_hat_i v_i^T)),  v_hat_i = R_hat^T v0_i
//   q_hat_dot = 1/2 q_hat (x) (omega - b_hat + k_P omega_c),   b_hat_dot = -k_I omega_c
// with two directions: gravity (v0 = down) from the accelerometer after removing the
// acceleration the model predicts from the thrust and its velocity state, and north (v0 = (1,0,0))
// from the 1-D compass (the measured heading combined with the current roll and pitch). The
// gravity correction is applied with each IMU sample over its interval; the compass correction is
// held from its sample over the compass interval and integrated by the IMU steps it covers, as
// omega_c enters the attitude ODE above (not as one jump per compass sample).
//
// Translation: EKF on y (16) = [p (NED) [m], nu_1 = (u, v, w) (FRD) [m/s], b_e (north, east) [N],
// dD (surge, sway) [kg/s], b_gps (NED) [m], b_map (NED) [m]] with the translational part of
// Fossen's model (Eq. 2) driven by the CF attitude and rate:
//   p_dot = R_hat nu_1,
//   m nu_1_dot = tau_1 + R_hat^T (b_e, 0) - m omega x nu_1 - (D_1 + diag(dD, 0)) nu_1
//                - (0, 0, G_z (down - eq)),
// b_e the environmental force (wind, current, wave drift) as a random walk (EnvironmentForceParams;
// zero and frozen when disabled), dD the error of Table 1's surge and sway damping as random walks
// (DampingErrorParams; zero and frozen when disabled), b_gps the slowly varying GPS error as a
// first-order Gauss-Markov process added to the predicted fix (GpsOffsetParams), b_map the shore
// map's offset (map minus world), added to the predicted map fix and frozen until a map is
// anchored (Estimator::addMapFix).
// GPS (with lever arm) updates it. Yaw rate comes from the gyro through the CF.
//
// Beyond the paper: a horizontal accelerometer bias b_a is indistinguishable from a tilt for
// the CF (and for GPS: both are fixed in the body), so a 0.1 m/s^2 bias would sit in roll as a
// constant 0.6 deg. The model's restoring moments (G_phi, G_theta of Eq. 1) hold the hull level
// on average, so the slow mean of the measured horizontal gravity direction is the bias:
//   b_a_dot(x,y) = -(g_meas(x,y)) / tau,  g_meas = a_model - (f_meas - b_a),
// with tau (cf.accel_bias_time_constant_s) long against the rocking (seconds), 0 = off.
#pragma once

#include "asv_estimation/boat_model.h"
#include "asv_estimation/estimator.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace asv_estimation {

class MbcfFilter : public Estimator {
 public:
  static constexpr int kDim = 16;
  static constexpr int kPos = 0, kVel = 3, kEnvForce = 6, kDampingError = 8, kGpsOffset = 10,
                       kMapOffset = 13;
  /// p and nu_1: the states the model couples densely (the core of propagateModelCovariance).
  static constexpr int kCoreDim = 6;
  using StateVector = Eigen::Matrix<double, kDim, 1>;
  using Covariance = Eigen::Matrix<double, kDim, kDim>;

  explicit MbcfFilter(const MbcfParams& params);

  const char* name() const override { return "mbcf"; }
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

  void initialize(double stamp, const Eigen::Quaterniond& attitude,
                  const Eigen::Vector3d& gyro_bias, const StateVector& y, const Covariance& p);
  const Eigen::Quaterniond& attitude() const { return attitude_; }
  const Eigen::Vector3d& gyroBias() const { return gyro_bias_; }
  const Eigen::Vector3d& accelBias() const { return accel_bias_; }  // [m/s^2] FRD, z stays 0
  const StateVector& y() const { return y_; }
  const Covariance& covariance() const { return covariance_; }
  void predictTo(double stamp);

  // Model pieces exposed for tests.
  static StateVector derivative(const StateVector& y, const Eigen::Matrix3d& r_ned_frd,
                                const Eigen::Vector3d& omega_frd, const Eigen::Vector3d& force_frd,
                                const BoatModelParams& model);
  /// Dense A = d(ydot)/dy (16 x 16) of the non-zero blocks of modelJacobian.
  static Covariance derivativeJacobian(const StateVector& y, const Eigen::Matrix3d& r_ned_frd,
                                       const Eigen::Vector3d& omega_frd,
                                       const BoatModelParams& model);
  static Eigen::Vector3d predictGps(const StateVector& y, const Eigen::Matrix3d& r_ned_frd,
                                    const Eigen::Vector3d& lever_frd);
  static Eigen::Matrix<double, 3, kDim> gpsJacobian();
  /// Mahony correction omega_c for measured directions v and estimates v_hat (body frame).
  static Eigen::Vector3d correction(const Eigen::Vector3d& v, const Eigen::Vector3d& v_hat,
                                    double weight);
  /// Specific force [m/s^2] (FRD) the model predicts, without gravity:
  /// (tau_1 + R^T b_e - (D_1 + dD) nu_1 - g_z) / m.
  static Eigen::Vector3d modelAcceleration(const StateVector& y, const Eigen::Matrix3d& r_ned_frd,
                                           const Eigen::Vector3d& force_frd,
                                           const BoatModelParams& model);

 protected:
  int expectedThrusterCount() const override {
    return params_.model.thrust_commands ? static_cast<int>(params_.model.thrusters.size()) : -1;
  }
  double maxThrust() const override { return params_.model.max_thrust_n; }
  void reset() override;
  void applyMapOffsetPrior() override;

 private:
  template <int N>
  void applyUpdate(const Eigen::Matrix<double, N, 1>& innovation,
                   const Eigen::Matrix<double, N, kDim>& h, const Eigen::Matrix<double, N, N>& r);
  /// The non-zero blocks of d(ydot)/dy (see Estimator::ModelJacobian).
  static ModelJacobian<kCoreDim> modelJacobian(const StateVector& y,
                                               const Eigen::Matrix3d& r_ned_frd,
                                               const Eigen::Vector3d& omega_frd,
                                               const BoatModelParams& model);
  void step(double dt);
  /// Keeps D + dD >= min_damping_fraction D (a negative damping would make the model unstable).
  void clampDampingError();
  void applyCorrection(const Eigen::Vector3d& omega_c, double hold_s);
  void tryInitialize(double stamp);

  static constexpr int kMaxConsecutiveCompassGated = 10;
  int consecutive_compass_gated_ = 0;
  MbcfParams params_;
  ThrustInput thrust_;
  bool initialized_ = false;
  double time_ = 0.0;
  Eigen::Quaterniond attitude_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_ = Eigen::Vector3d::Zero();  // [m/s^2] FRD
  Eigen::Vector3d omega_ = Eigen::Vector3d::Zero();       // bias-corrected rate [rad/s]
  StateVector y_ = StateVector::Zero();
  Covariance covariance_ = Covariance::Identity();
  double last_imu_stamp_ = 0.0;
  double last_compass_stamp_ = 0.0;
  // Compass part of omega_c and the interval [from, until] [s] over which it is applied.
  Eigen::Vector3d compass_correction_ = Eigen::Vector3d::Zero();
  double compass_correction_from_ = 0.0, compass_correction_until_ = 0.0;
  double last_compass_heading_ = 0.0;  // [rad] last reading, to tell a stuck compass
  bool have_compass_stamp_ = false;
  bool have_gps_ = false, have_compass_ = false, have_imu_ = false;
  GpsSample init_gps_;
  CompassSample init_compass_;
  ImuSample last_imu_;
};

}  // namespace asv_estimation
