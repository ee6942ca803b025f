// IMU-centric error-state EKF (paper Section 2.1; Leutenegger & Siegwart 2012, Trawny &
// Roumeliotis 2005). The IMU is the prediction input; GPS position (with the antenna lever arm)
// and compass heading are updates.
//
// Nominal state: position p (NED) [m], attitude q = R_ned_frd, velocity v (NED) [m/s], gyro bias
// b_g [rad/s], accelerometer bias b_a [m/s^2]. Error state (15): [dp, dtheta, dv, db_g, db_a] with
// the multiplicative world-frame attitude error R_true = Exp(dtheta) R_est.
#pragma once

#include "asv_estimation/estimator.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace asv_estimation {

struct IcNominalState {
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // R_ned_frd
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();
};

class IcFilter : public Estimator {
 public:
  static constexpr int kDim = 15;
  using ErrorVector = Eigen::Matrix<double, kDim, 1>;
  using Covariance = Eigen::Matrix<double, kDim, kDim>;
  // Offsets of the error-state blocks.
  static constexpr int kP = 0, kTheta = 3, kV = 6, kBg = 9, kBa = 12;
  // IMU gaps: once no sample has come for kImuStaleAfterIntervals of the IMU's own measured
  // interval (any rate, 10-400 Hz), the held input is uncertain by these (rocking rate and
  // acceleration of a boat in waves; see predictTo).
  static constexpr double kImuStaleAfterIntervals = 2.5;  // [-] one missed sample and a half
  static constexpr double kHeldGyroStdRadps = 0.1;        // [rad/s]
  static constexpr double kHeldAccelStdMps2 = 1.0;        // [m/s^2]

  explicit IcFilter(const IcParams& params);

  const char* name() const override { return "ic"; }
  bool initialized() const override { return initialized_; }
  NavState state() const override;

  void processImu(const ImuSample& imu) override;
  void processGps(const GpsSample& gps) override;
  void processCompass(const CompassSample& compass) override;
  void processThrust(const ThrustSample&) override {}

  /// Starts the filter at a known state (tests, or a restart from a saved state).
  void initialize(double stamp, const IcNominalState& nominal, const Covariance& covariance);
  const IcNominalState& nominal() const { return nominal_; }
  const Covariance& covariance() const { return covariance_; }
  double time() const { return time_; }

  // The model, exposed for the Jacobian tests.
  /// One step of the IMU-driven kinematics with the IMU reading held over dt.
  static IcNominalState propagate(const IcNominalState& x, const Eigen::Vector3d& gyro,
                                  const Eigen::Vector3d& specific_force, double dt, double gravity);
  /// Exact Jacobian d(error after)/d(error before) of propagate().
  static Covariance transitionJacobian(const IcNominalState& x, const Eigen::Vector3d& gyro,
                                       const Eigen::Vector3d& specific_force, double dt);
  /// F P F^T with F = transitionJacobian(...), using the block sparsity of F (5x fewer flops).
  static Covariance propagateCovariance(const Covariance& p, const IcNominalState& x,
                                        const Eigen::Vector3d& gyro,
                                        const Eigen::Vector3d& specific_force, double dt);
  static IcNominalState boxplus(const IcNominalState& x, const ErrorVector& dx);
  /// Error dx with boxplus(b, dx) = a.
  static ErrorVector boxminus(const IcNominalState& a, const IcNominalState& b);
  static Eigen::Vector3d predictGps(const IcNominalState& x, const Eigen::Vector3d& lever_frd);
  static Eigen::Matrix<double, 3, kDim> gpsJacobian(const IcNominalState& x,
                                                    const Eigen::Vector3d& lever_frd);
  static double predictHeading(const IcNominalState& x);
  static Eigen::Matrix<double, 1, kDim> headingJacobian(const IcNominalState& x);

 protected:
  int expectedThrusterCount() const override { return -1; }
  void reset() override;

 private:
  void predictTo(double stamp, const Eigen::Vector3d& gyro, const Eigen::Vector3d& specific_force);
  void tryInitialize(double stamp);
  template <int N>
  void applyUpdate(const Eigen::Matrix<double, N, 1>& innovation,
                   const Eigen::Matrix<double, N, kDim>& h, const Eigen::Matrix<double, N, N>& r);

  IcParams params_;
  bool initialized_ = false;
  double time_ = 0.0;
  IcNominalState nominal_;
  Covariance covariance_ = Covariance::Identity();
  bool have_imu_ = false;
  ImuSample last_imu_;
  double imu_interval_s_ = 0.0;  // [s] between the last two IMU samples, 0 while unknown
  /// [s] the IMU's nominal sample interval: a running mean of the intervals that are not gaps
  /// (shorter than kImuStaleAfterIntervals of it), 0 while unknown.
  double imu_nominal_interval_s_ = 0.0;
  void learnImuInterval(double interval_s);
  // Pending initialization data.
  bool have_gps_ = false, have_compass_ = false;
  GpsSample init_gps_;
  CompassSample init_compass_;
};

}  // namespace asv_estimation
