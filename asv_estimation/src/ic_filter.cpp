#include "asv_estimation/ic_filter.h"

#include "asv_estimation/so3.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace asv_estimation {

namespace {
using Eigen::Matrix3d;
using Eigen::Vector3d;

/// Roll and pitch [rad] of a body at rest from its specific force (FRD, (0,0,-g) when level).
Vector3d tiltFromSpecificForce(const Vector3d& f) {
  return Vector3d(std::atan2(-f.y(), -f.z()), std::atan2(f.x(), std::hypot(f.y(), f.z())), 0.0);
}
}  // namespace

IcFilter::IcFilter(const IcParams& params) : Estimator(params.frontend), params_(params) {}

void IcFilter::reset() {
  initialized_ = false;
  have_imu_ = have_gps_ = have_compass_ = false;
}

void IcFilter::initialize(double stamp, const IcNominalState& nominal,
                          const Covariance& covariance) {
  time_ = stamp;
  nominal_ = nominal;
  covariance_ = covariance;
  initialized_ = true;
}

IcNominalState IcFilter::propagate(const IcNominalState& x, const Vector3d& gyro,
                                   const Vector3d& specific_force, double dt, double gravity) {
  IcNominalState out = x;
  const Matrix3d r = x.attitude.toRotationMatrix();
  const Vector3d accel_ned = r * (specific_force - x.accel_bias) + Vector3d(0.0, 0.0, gravity);
  out.position_ned = x.position_ned + x.velocity_ned * dt + 0.5 * accel_ned * dt * dt;
  out.velocity_ned = x.velocity_ned + accel_ned * dt;
  out.attitude = (x.attitude * quatExp((gyro - x.gyro_bias) * dt)).normalized();
  return out;
}

IcFilter::Covariance IcFilter::transitionJacobian(const IcNominalState& x, const Vector3d& gyro,
                                                  const Vector3d& specific_force, double dt) {
  // Derivation (world-frame attitude error, R = Exp(dtheta) R_est):
  //   a = Exp(dtheta) R (f - b_a - db_a) + g  =>  da = -[R (f - b_a)]x dtheta - R db_a
  //   R' = Exp(dtheta) R Exp((w - b_g - db_g) dt)
  //      = Exp(dtheta) Exp(-R' Jr(w dt) dt db_g) R'   =>  dtheta' = dtheta - R' Jr dt db_g
  const Matrix3d r = x.attitude.toRotationMatrix();
  const Vector3d rotation = (gyro - x.gyro_bias) * dt;
  const Matrix3d r_next = r * quatExp(rotation).toRotationMatrix();
  const Matrix3d da_dtheta = -skew(r * (specific_force - x.accel_bias));
  const Matrix3d da_dba = -r;
  Covariance f = Covariance::Identity();
  f.block<3, 3>(kP, kV) = Matrix3d::Identity() * dt;
  f.block<3, 3>(kP, kTheta) = 0.5 * dt * dt * da_dtheta;
  f.block<3, 3>(kP, kBa) = 0.5 * dt * dt * da_dba;
  f.block<3, 3>(kV, kTheta) = dt * da_dtheta;
  f.block<3, 3>(kV, kBa) = dt * da_dba;
  f.block<3, 3>(kTheta, kBg) = -r_next * rightJacobianSO3(rotation) * dt;
  return f;
}

IcFilter::Covariance IcFilter::propagateCovariance(const Covariance& p, const IcNominalState& x,
                                                   const Vector3d& gyro,
                                                   const Vector3d& specific_force, double dt) {
  // The non-identity blocks of F (see transitionJacobian).
  const Matrix3d r = x.attitude.toRotationMatrix();
  const Vector3d rotation = (gyro - x.gyro_bias) * dt;
  const Matrix3d r_next = r * quatExp(rotation).toRotationMatrix();
  const Matrix3d da_dtheta = -skew(r * (specific_force - x.accel_bias));
  const Matrix3d dtheta_dbg = -r_next * rightJacobianSO3(rotation) * dt;
  // Rows of F * M for any M: only the p, theta and v block rows differ from M.
  auto apply_f = [&](const Covariance& m) {
    Covariance out = m;
    const Eigen::Matrix<double, 3, kDim> da =
        da_dtheta * m.middleRows<3>(kTheta) - r * m.middleRows<3>(kBa);
    out.middleRows<3>(kP) += dt * m.middleRows<3>(kV) + 0.5 * dt * dt * da;
    out.middleRows<3>(kV) += dt * da;
    out.middleRows<3>(kTheta) += dtheta_dbg * m.middleRows<3>(kBg);
    return out;
  };
  const Covariance fp = apply_f(p);
  return apply_f(fp.transpose()).transpose();  // F (F P)^T = F P^T F^T, transposed back
}

IcNominalState IcFilter::boxplus(const IcNominalState& x, const ErrorVector& dx) {
  IcNominalState out = x;
  out.position_ned += dx.segment<3>(kP);
  out.attitude = (quatExp(dx.segment<3>(kTheta)) * x.attitude).normalized();
  out.velocity_ned += dx.segment<3>(kV);
  out.gyro_bias += dx.segment<3>(kBg);
  out.accel_bias += dx.segment<3>(kBa);
  return out;
}

IcFilter::ErrorVector IcFilter::boxminus(const IcNominalState& a, const IcNominalState& b) {
  ErrorVector dx;
  dx.segment<3>(kP) = a.position_ned - b.position_ned;
  dx.segment<3>(kTheta) = quatLog(a.attitude * b.attitude.conjugate());
  dx.segment<3>(kV) = a.velocity_ned - b.velocity_ned;
  dx.segment<3>(kBg) = a.gyro_bias - b.gyro_bias;
  dx.segment<3>(kBa) = a.accel_bias - b.accel_bias;
  return dx;
}

Vector3d IcFilter::predictGps(const IcNominalState& x, const Vector3d& lever_frd) {
  return x.position_ned + x.attitude * lever_frd;
}

Eigen::Matrix<double, 3, IcFilter::kDim> IcFilter::gpsJacobian(const IcNominalState& x,
                                                               const Vector3d& lever_frd) {
  Eigen::Matrix<double, 3, kDim> h = Eigen::Matrix<double, 3, kDim>::Zero();
  h.block<3, 3>(0, kP).setIdentity();
  h.block<3, 3>(0, kTheta) = -skew(x.attitude * lever_frd);
  return h;
}

double IcFilter::predictHeading(const IcNominalState& x) {
  return headingOf(x.attitude.toRotationMatrix());
}

Eigen::Matrix<double, 1, IcFilter::kDim> IcFilter::headingJacobian(const IcNominalState& x) {
  Eigen::Matrix<double, 1, kDim> h = Eigen::Matrix<double, 1, kDim>::Zero();
  h.block<1, 3>(0, kTheta) = headingJacobianWorldError(x.attitude.toRotationMatrix());
  return h;
}

void IcFilter::predictTo(double stamp, const Vector3d& gyro, const Vector3d& specific_force) {
  const double dt = stamp - time_;
  if (dt <= 0.0) return;
  covariance_ = propagateCovariance(covariance_, nominal_, gyro, specific_force, dt);
  nominal_ = propagate(nominal_, gyro, specific_force, dt, params_.gravity_mps2);
  // Discrete process noise of the white-noise densities (first order in dt).
  const double qg = params_.gyro_noise_density * params_.gyro_noise_density * dt;
  const double qa = params_.accel_noise_density * params_.accel_noise_density * dt;
  const double qbg = params_.gyro_bias_random_walk * params_.gyro_bias_random_walk * dt;
  const double qba = params_.accel_bias_random_walk * params_.accel_bias_random_walk * dt;
  covariance_.diagonal().segment<3>(kP).array() += qa * dt * dt / 3.0;
  covariance_.diagonal().segment<3>(kTheta).array() += qg;
  covariance_.diagonal().segment<3>(kV).array() += qa;
  covariance_.diagonal().segment<3>(kBg).array() += qbg;
  covariance_.diagonal().segment<3>(kBa).array() += qba;
  if (have_imu_) {
    // Across an IMU gap the input is a held (or averaged) sample: its error is not white noise
    // but as large as the motion the gap hides (waves rock the boat at ~0.1 rad/s), and it acts
    // over the whole gap, so the attitude and velocity variances grow with the square of the
    // stale time s: sigma^2 (s(stamp)^2 - s(time)^2) per interval. Without it the filter
    // trusts a tilt integrated blind and needs minutes to correct it through the GPS.
    // Stale from kImuStaleAfterIntervals of the IMU's own interval on (unknown: not yet).
    const double stale_after_s = imu_nominal_interval_s_ > 0.0
                                     ? kImuStaleAfterIntervals * imu_nominal_interval_s_
                                     : std::numeric_limits<double>::infinity();
    auto stale = [&](double t) { return std::max(0.0, t - last_imu_.stamp - stale_after_s); };
    const double growth = stale(stamp) * stale(stamp) - stale(time_) * stale(time_);
    if (growth > 0.0) {
      covariance_.diagonal().segment<3>(kTheta).array() +=
          kHeldGyroStdRadps * kHeldGyroStdRadps * growth;
      covariance_.diagonal().segment<3>(kV).array() +=
          kHeldAccelStdMps2 * kHeldAccelStdMps2 * growth;
    }
  }
  covariance_ = 0.5 * (covariance_ + covariance_.transpose());
  time_ = stamp;
}

template <int N>
void IcFilter::applyUpdate(const Eigen::Matrix<double, N, 1>& innovation,
                           const Eigen::Matrix<double, N, kDim>& h,
                           const Eigen::Matrix<double, N, N>& r) {
  // Closed-form fixed-size inverse (N <= 3) is exact enough and avoids a GCC 12 false
  // array-bounds warning inside Eigen's LDLT on transposed products.
  const Eigen::Matrix<double, kDim, N> pht = covariance_ * h.transpose();
  const Eigen::Matrix<double, N, N> s = h * pht + r;
  const Eigen::Matrix<double, kDim, N> k = pht * s.inverse();
  const ErrorVector dx = k * innovation;
  // Joseph form (I - KH) P (I - KH)^T + K R K^T, expanded into rank-N terms: exact for any
  // gain and O(n^2 N) instead of O(n^3).
  covariance_ += -k * pht.transpose() - pht * k.transpose() + (k * s) * k.transpose();
  covariance_ = 0.5 * (covariance_ + covariance_.transpose());
  nominal_ = boxplus(nominal_, dx);
}

void IcFilter::tryInitialize(double stamp) {
  if (!have_gps_ || !have_compass_) return;
  IcNominalState x;
  const Vector3d tilt =
      have_imu_ ? tiltFromSpecificForce(last_imu_.specific_force_frd) : Vector3d::Zero();
  const Matrix3d r = rotationFromEuler(tilt.x(), tilt.y(), init_compass_.heading);
  x.attitude = Eigen::Quaterniond(r);
  x.position_ned = init_gps_.antenna_position_ned - r * frontend_.gps_lever_arm_frd;
  const IcParams& q = params_;
  const Covariance p = initialCovariance<kDim>({{kP, 3, q.initial_position_std_m},
                                                {kTheta, 2, q.initial_roll_pitch_std_rad},
                                                {kTheta + 2, 1, q.initial_yaw_std_rad},
                                                {kV, 3, q.initial_velocity_std_mps},
                                                {kBg, 3, q.initial_gyro_bias_std_radps},
                                                {kBa, 3, q.initial_accel_bias_std_mps2}});
  initialize(stamp, x, p);
}

void IcFilter::processImu(const ImuSample& imu) {
  ++mutableCounters(Sensor::kImu).accepted;
  if (initialized_ && have_imu_) {
    // Trapezoidal input: the mean of the readings at both ends of the interval.
    predictTo(imu.stamp, 0.5 * (last_imu_.angular_velocity_frd + imu.angular_velocity_frd),
              0.5 * (last_imu_.specific_force_frd + imu.specific_force_frd));
  } else if (initialized_) {
    predictTo(imu.stamp, imu.angular_velocity_frd, imu.specific_force_frd);
  }
  if (have_imu_) {
    imu_interval_s_ = imu.stamp - last_imu_.stamp;
    learnImuInterval(imu_interval_s_);
  }
  last_imu_ = imu;
  have_imu_ = true;
}

void IcFilter::learnImuInterval(double interval_s) {
  if (!(interval_s > 0.0)) return;
  if (imu_nominal_interval_s_ <= 0.0 || interval_s < 0.5 * imu_nominal_interval_s_) {
    // The first interval, or a much faster IMU than learnt (the first interval was a gap).
    imu_nominal_interval_s_ = interval_s;
  } else if (interval_s < kImuStaleAfterIntervals * imu_nominal_interval_s_) {
    // Jitter is averaged; a gap must not teach the filter a slower IMU.
    imu_nominal_interval_s_ += 0.05 * (interval_s - imu_nominal_interval_s_);
  }
}

void IcFilter::processGps(const GpsSample& gps) {
  if (!initialized_) {
    ++mutableCounters(Sensor::kGps).accepted;
    init_gps_ = gps;
    have_gps_ = true;
    tryInitialize(gps.stamp);
    return;
  }
  if (have_imu_) predictTo(gps.stamp, last_imu_.angular_velocity_frd, last_imu_.specific_force_frd);
  const Vector3d innovation =
      gps.antenna_position_ned - predictGps(nominal_, frontend_.gps_lever_arm_frd);
  const Eigen::Matrix<double, 3, kDim> h = gpsJacobian(nominal_, frontend_.gps_lever_arm_frd);
  Eigen::Matrix3d r;
  if (!gateGps<kDim>(gps, innovation, h, kP, &covariance_, &r)) return;
  applyUpdate<3>(innovation, h, r);
}

void IcFilter::processCompass(const CompassSample& compass) {
  const double variance = compass.variance > 0.0 ? compass.variance
                                                 : frontend_.compass_default_std_rad *
                                                       frontend_.compass_default_std_rad;
  if (!initialized_) {
    ++mutableCounters(Sensor::kCompass).accepted;
    init_compass_ = compass;
    have_compass_ = true;
    tryInitialize(compass.stamp);
    return;
  }
  if (have_imu_) {
    predictTo(compass.stamp, last_imu_.angular_velocity_frd, last_imu_.specific_force_frd);
  }
  Eigen::Matrix<double, 1, 1> innovation(wrapAngle(compass.heading - predictHeading(nominal_)));
  const Eigen::Matrix<double, 1, kDim> h = headingJacobian(nominal_);
  const Eigen::Matrix<double, 1, 1> r(variance);
  const Eigen::Matrix<double, 1, 1> s = h * covariance_ * h.transpose() + r;
  if (!gateAndRecord<1>(Sensor::kCompass, innovation, s, frontend_.compass_gate_chi2)) return;
  applyUpdate<1>(innovation, h, r);
}

NavState IcFilter::state() const {
  NavState s;
  s.stamp = time_;
  s.position_ned = nominal_.position_ned;
  s.orientation_ned_frd = nominal_.attitude;
  const Matrix3d r = nominal_.attitude.toRotationMatrix();
  s.velocity_frd = r.transpose() * nominal_.velocity_ned;
  const Vector3d gyro = have_imu_ ? last_imu_.angular_velocity_frd : Vector3d::Zero();
  s.angular_velocity_frd = gyro - nominal_.gyro_bias;
  s.gyro_bias_frd = nominal_.gyro_bias;
  s.pose_covariance.block<3, 3>(0, 0) = covariance_.block<3, 3>(kP, kP);
  s.pose_covariance.block<3, 3>(0, 3) = covariance_.block<3, 3>(kP, kTheta);
  s.pose_covariance.block<3, 3>(3, 0) = covariance_.block<3, 3>(kTheta, kP);
  s.pose_covariance.block<3, 3>(3, 3) = covariance_.block<3, 3>(kTheta, kTheta);
  // v_body = R^T v_ned with R = Exp(dtheta) R_est: dv_body = R^T [v]x dtheta + R^T dv.
  Eigen::Matrix<double, 6, kDim> j = Eigen::Matrix<double, 6, kDim>::Zero();
  j.block<3, 3>(0, kTheta) = r.transpose() * skew(nominal_.velocity_ned);
  j.block<3, 3>(0, kV) = r.transpose();
  j.block<3, 3>(3, kBg) = -Matrix3d::Identity();
  s.twist_covariance = j * covariance_ * j.transpose();
  // The reported rate is one raw gyro sample: add its white noise (density^2 / sample interval).
  if (imu_interval_s_ > 0.0) {
    s.twist_covariance.diagonal().segment<3>(3).array() +=
        params_.gyro_noise_density * params_.gyro_noise_density / imu_interval_s_;
  }
  return s;
}

}  // namespace asv_estimation
