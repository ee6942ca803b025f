#include "asv_estimation/mbcf_filter.h"

#include "asv_estimation/so3.h"
#include "asv_estimation/vessel_model.h"

#include <algorithm>
#include <cmath>

namespace asv_estimation {

namespace {
using Eigen::Matrix3d;
using Eigen::Vector3d;

/// Table 1's D_x, D_y, D_z plus the damping-error states (surge, sway) [kg/s].
Vector3d linearDamping(const MbcfFilter::StateVector& y, const BoatModelParams& m) {
  return m.damping.head<3>() +
         Vector3d(y(MbcfFilter::kDampingError), y(MbcfFilter::kDampingError + 1), 0.0);
}
}  // namespace

MbcfFilter::MbcfFilter(const MbcfParams& params)
    : Estimator(params.frontend), params_(params), thrust_(params.model.command_timeout_s) {
  carryUnknownThrustInEnvironmentForce(&params_.model, &params_.environment_force);
  enableMapFixes(params.map_fix, params.gps_offset);
}

void MbcfFilter::reset() {
  initialized_ = false;
  have_gps_ = have_compass_ = have_imu_ = have_compass_stamp_ = false;
  compass_correction_.setZero();
  compass_correction_from_ = compass_correction_until_ = 0.0;
  thrust_.clear();
}

void MbcfFilter::initialize(double stamp, const Eigen::Quaterniond& attitude,
                            const Vector3d& gyro_bias, const StateVector& y, const Covariance& p) {
  time_ = stamp;
  last_imu_stamp_ = stamp;
  attitude_ = attitude.normalized();
  gyro_bias_ = gyro_bias;
  accel_bias_.setZero();
  y_ = y;
  covariance_ = p;
  initialized_ = true;
}

MbcfFilter::StateVector MbcfFilter::derivative(const StateVector& y, const Matrix3d& r,
                                               const Vector3d& omega, const Vector3d& force,
                                               const BoatModelParams& m) {
  StateVector ydot = StateVector::Zero();
  const Vector3d v = y.segment<3>(kVel);
  ydot.segment<3>(kPos) = r * v;
  // The translational rows of Eq. 2-4 (vessel_model.h); the attitude and rate are the IMU's.
  FossenModel<double> model = fossenModelOf(m);
  model.linear_damping_kgps = linearDamping(y, m);
  const Vector3d environment_frd = r.transpose() * Vector3d(y(kEnvForce), y(kEnvForce + 1), 0.0);
  ydot.segment<3>(kVel) =
      linearAcceleration<double>(model, v, omega, force + environment_frd, y(kPos + 2));
  return ydot;
}

Estimator::ModelJacobian<MbcfFilter::kCoreDim> MbcfFilter::modelJacobian(const StateVector& y,
                                                                         const Matrix3d& r,
                                                                         const Vector3d& omega,
                                                                         const BoatModelParams& m) {
  ModelJacobian<kCoreDim> jac;
  Eigen::Matrix<double, kCoreDim, kCoreDim>& a = jac.core_wrt_core;  // same indices as y
  a.setZero();
  a.block<3, 3>(kPos, kVel) = r;
  a(kVel + 2, kPos + 2) = -m.restoring_z / m.mass_kg;
  a.block<3, 3>(kVel, kVel) = -skew(omega) - Matrix3d(linearDamping(y, m).asDiagonal()) / m.mass_kg;
  // d(nu_1_dot)/d(b_e, dD): columns b_e north, east, then dD_x, dD_y.
  Eigen::Matrix<double, 3, 4>& a_model_error = jac.velocity_wrt_model_error;
  a_model_error.setZero();
  a_model_error.leftCols<2>() = r.transpose().leftCols<2>() / m.mass_kg;
  a_model_error(0, 2) = -y(kVel) / m.mass_kg;
  a_model_error(1, 3) = -y(kVel + 1) / m.mass_kg;
  return jac;
}

MbcfFilter::Covariance MbcfFilter::derivativeJacobian(const StateVector& y, const Matrix3d& r,
                                                      const Vector3d& omega,
                                                      const BoatModelParams& m) {
  const ModelJacobian<kCoreDim> jac = modelJacobian(y, r, omega, m);
  Covariance a = Covariance::Zero();
  a.topLeftCorner<kCoreDim, kCoreDim>() = jac.core_wrt_core;
  a.block<3, 4>(kVel, kEnvForce) = jac.velocity_wrt_model_error;
  return a;
}

Vector3d MbcfFilter::predictGps(const StateVector& y, const Matrix3d& r, const Vector3d& lever) {
  return y.segment<3>(kPos) + r * lever + y.segment<3>(kGpsOffset);
}

Eigen::Matrix<double, 3, MbcfFilter::kDim> MbcfFilter::gpsJacobian() {
  Eigen::Matrix<double, 3, kDim> h = Eigen::Matrix<double, 3, kDim>::Zero();
  h.block<3, 3>(0, kPos).setIdentity();
  h.block<3, 3>(0, kGpsOffset).setIdentity();
  return h;
}

Vector3d MbcfFilter::correction(const Vector3d& v, const Vector3d& v_hat, double weight) {
  const Matrix3d m = 0.5 * weight * (v * v_hat.transpose() - v_hat * v.transpose());
  return -vex(m);
}

Vector3d MbcfFilter::modelAcceleration(const StateVector& y, const Matrix3d& r,
                                       const Vector3d& force, const BoatModelParams& m) {
  // The accelerometer senses every non-gravitational force: thrust, damping and the part of
  // buoyancy that is not balancing gravity (the restoring force G_z eta_z).
  const Vector3d restoring = restoringForce<double>(fossenModelOf(m), y(kPos + 2));
  const Vector3d environment_frd = r.transpose() * Vector3d(y(kEnvForce), y(kEnvForce + 1), 0.0);
  return (force + environment_frd - linearDamping(y, m).cwiseProduct(y.segment<3>(kVel)) -
          restoring) /
         m.mass_kg;
}

void MbcfFilter::step(double dt) {
  const BoatModelParams& m = params_.model;
  const Matrix3d r = attitude_.toRotationMatrix();
  const Vector3d force = thrust_.at(time_).head<3>();
  const ModelJacobian<kCoreDim> a = modelJacobian(y_, r, omega_, m);  // before the step
  const StateVector ydot = derivative(y_, r, omega_, force, m);
  y_ += dt * ydot;
  recordMotion(dt * ydot.segment<3>(kPos));
  const double offset_decay = decayGpsOffset<kDim>(params_.gps_offset, dt, kGpsOffset, &y_);
  // F = I + dt A: only p and nu_1 are coupled densely; the model-error states and the map offset
  // keep identity rows and columns (the model-error states feed nu_1 through the 3x4 block) and
  // the GPS offset decays. See Estimator::propagateModelCovariance.
  using CoreMatrix = Eigen::Matrix<double, kCoreDim, kCoreDim>;
  const CoreMatrix f_core = CoreMatrix::Identity() + dt * a.core_wrt_core;
  const Eigen::Matrix<double, 3, 4> f_velocity_model_error = dt * a.velocity_wrt_model_error;
  propagateModelCovariance<kDim, kCoreDim>(f_core, f_velocity_model_error, kVel, kEnvForce,
                                           kGpsOffset, offset_decay, &covariance_);
  // Q is diagonal: P stays exactly symmetric.
  covariance_.diagonal().segment<3>(kVel).array() +=
      m.force_noise_density * m.force_noise_density * dt / (m.mass_kg * m.mass_kg);
  addModelErrorNoise<kDim>(params_.environment_force, params_.damping_error, params_.gps_offset,
                           offset_decay, dt, {kEnvForce, kDampingError, kGpsOffset, kMapOffset},
                           &covariance_);
  time_ += dt;
}

void MbcfFilter::predictTo(double stamp) {
  const double dt_fixed = params_.model.integration_dt_s;
  while (stamp - time_ > 1e-9) step(std::min(dt_fixed, stamp - time_));
  time_ = std::max(time_, stamp);
}

void MbcfFilter::clampDampingError() {
  const double keep = params_.damping_error.min_damping_fraction;
  for (int axis = 0; axis < 2; ++axis)
    y_(kDampingError + axis) =
        std::max(y_(kDampingError + axis), -(1.0 - keep) * params_.model.damping(axis));
}

void MbcfFilter::applyCorrection(const Vector3d& omega_c, double hold_s) {
  attitude_ = (attitude_ * quatExp(params_.k_p * omega_c * hold_s)).normalized();
  gyro_bias_ -= params_.k_i * omega_c * hold_s;
}

void MbcfFilter::tryInitialize(double stamp) {
  if (!have_gps_ || !have_compass_) return;
  double roll = 0.0, pitch = 0.0;
  if (have_imu_) {
    const Vector3d f = last_imu_.specific_force_frd;
    roll = std::atan2(-f.y(), -f.z());
    pitch = std::atan2(f.x(), std::hypot(f.y(), f.z()));
  }
  const Matrix3d r = rotationFromEuler(roll, pitch, init_compass_.heading);
  StateVector y = StateVector::Zero();
  y.segment<3>(kPos) = init_gps_.antenna_position_ned - r * frontend_.gps_lever_arm_frd;
  // Disabled: zero prior and no random walk keep the force at zero, the paper's model.
  const EnvironmentForceParams& env = params_.environment_force;
  const DampingErrorParams& damping = params_.damping_error;
  const GpsOffsetParams& offset = params_.gps_offset;
  const Eigen::Vector2d damping_std =
      damping.enabled ? damping.initial_std_kgps : Eigen::Vector2d::Zero();
  const Covariance p =
      initialCovariance<kDim>({{kPos, 3, params_.initial_position_std_m},
                               {kVel, 3, params_.initial_velocity_std_mps},
                               {kEnvForce, 2, env.enabled ? env.initial_std_n : 0.0},
                               {kDampingError, 1, damping_std.x()},
                               {kDampingError + 1, 1, damping_std.y()},
                               {kGpsOffset, 2, offset.enabled ? offset.horizontal_std_m : 0.0},
                               {kGpsOffset + 2, 1, offset.enabled ? offset.vertical_std_m : 0.0},
                               {kMapOffset, 3, kUnanchoredMapStdM}});
  initialize(stamp, Eigen::Quaterniond(r), Vector3d::Zero(), y, p);
  applyMapOffsetPrior();
}

void MbcfFilter::applyMapOffsetPrior() {
  if (initialized_ && mapOffsetPrior().known)
    setMapOffsetState<kDim>(mapOffsetPrior(), kMapOffset, &y_, &covariance_);
}

bool MbcfFilter::anchorMapToCurrentEstimate(const Vector3d& map_minus_own_estimate_ned) {
  if (!initialized_) return false;
  anchorMapOffsetToPosition<kDim>(kPos, kMapOffset, map_minus_own_estimate_ned, &y_, &covariance_);
  return true;
}

void MbcfFilter::processMapFix(const MapFixSample& fix, const Vector3d& motion_since_fix_ned,
                               double delay_s) {
  if (!mapFixUsable(initialized_)) return;
  if (fix.stamp > time_) predictTo(fix.stamp);
  Vector3d innovation;
  Eigen::Matrix<double, 3, kDim> h;
  Matrix3d r;
  if (mapFixUpdate<kDim>(fix, motion_since_fix_ned, delay_s, y_, covariance_, kPos, kMapOffset,
                         &innovation, &h, &r))
    applyUpdate<3>(innovation, h, r);
}

template <int N>
void MbcfFilter::applyUpdate(const Eigen::Matrix<double, N, 1>& innovation,
                             const Eigen::Matrix<double, N, kDim>& h,
                             const Eigen::Matrix<double, N, N>& r) {
  const Eigen::Matrix<double, N, N> s = h * covariance_ * h.transpose() + r;
  const Eigen::Matrix<double, kDim, N> pht = covariance_ * h.transpose();
  const Eigen::Matrix<double, kDim, N> k = pht * s.inverse();
  y_ += k * innovation;
  clampDampingError();
  // Joseph form expanded into rank-N terms (see IcFilter::applyUpdate).
  covariance_ += -k * pht.transpose() - pht * k.transpose() + (k * s) * k.transpose();
  covariance_ = 0.5 * (covariance_ + covariance_.transpose());
}

void MbcfFilter::processImu(const ImuSample& imu) {
  ++mutableCounters(Sensor::kImu).accepted;
  last_imu_ = imu;
  have_imu_ = true;
  if (!initialized_) return;
  // The EKF moves with the attitude and rate that held over the interval, then the CF integrates.
  predictTo(imu.stamp);
  const double dt = imu.stamp - last_imu_stamp_;
  const double previous_imu_stamp = last_imu_stamp_;
  last_imu_stamp_ = imu.stamp;
  const Vector3d previous_omega = omega_;
  omega_ = imu.angular_velocity_frd - gyro_bias_;
  Vector3d omega_c = Vector3d::Zero();
  const Vector3d model_accel =
      params_.compensate_model_acceleration
          ? modelAcceleration(y_, attitude_.toRotationMatrix(), thrust_.at(imu.stamp).head<3>(),
                              params_.model)
          : Vector3d::Zero();
  // = R^T (0, 0, g) once the bias is right
  const Vector3d gravity_frd = model_accel - (imu.specific_force_frd - accel_bias_);
  const double hold = std::min(std::max(dt, 0.0), params_.max_correction_interval_s);
  if (std::abs(gravity_frd.norm() - params_.gravity_mps2) <= params_.max_accel_deviation_mps2) {
    const Vector3d v_hat = attitude_.conjugate() * Vector3d::UnitZ();
    omega_c = correction(gravity_frd.normalized(), v_hat, params_.k_accel);
    if (params_.accel_bias_time_constant_s > 0.0) {
      // Level on average: what remains of the horizontal gravity components over tau is bias.
      const double gain = std::min(hold / params_.accel_bias_time_constant_s, 1.0);
      const double limit = params_.max_accel_bias_mps2;
      for (int axis = 0; axis < 2; ++axis)
        accel_bias_(axis) =
            std::max(-limit, std::min(limit, accel_bias_(axis) - gain * gravity_frd(axis)));
    }
  }
  if (dt > params_.max_correction_interval_s) {
    // An IMU gap: the boat kept turning, so the whole gap is integrated with the mean of the
    // rates at both ends (a steady turn comes out right); only the correction stays capped.
    attitude_ = (attitude_ * quatExp(0.5 * (previous_omega + omega_) * dt)).normalized();
  } else {
    attitude_ = (attitude_ * quatExp(omega_ * hold)).normalized();
  }
  applyCorrection(omega_c, hold);
  // The compass term of omega_c, held from its sample until the next one is due, enters the
  // attitude ODE with the gyro over the part of this IMU interval that it covers.
  const double covered = std::min(imu.stamp, compass_correction_until_) -
                         std::max(previous_imu_stamp, compass_correction_from_);
  if (covered > 0.0) applyCorrection(compass_correction_, covered);
}

void MbcfFilter::processCompass(const CompassSample& compass) {
  const double variance = compass.variance > 0.0 ? compass.variance
                                                 : frontend_.compass_default_std_rad *
                                                       frontend_.compass_default_std_rad;
  if (!initialized_) {
    ++mutableCounters(Sensor::kCompass).accepted;
    init_compass_ = compass;
    have_compass_ = true;
    tryInitialize(compass.stamp);
    last_compass_heading_ = compass.heading;
    last_compass_stamp_ = compass.stamp;
    have_compass_stamp_ = true;
    return;
  }
  predictTo(compass.stamp);
  const Matrix3d r = attitude_.toRotationMatrix();
  const Vector3d euler = eulerFromRotation(r);
  const double residual = wrapAngle(compass.heading - euler.z());
  // The CF has no covariance: the gate uses the compass noise plus the reported attitude accuracy.
  // A run of gated headings means the CF itself is off (e.g. after a compass outage): it is then
  // accepted again so that the filter re-converges instead of locking the compass out for good.
  SensorCounters& counters = mutableCounters(Sensor::kCompass);
  const double s = variance + params_.reported_attitude_std_rad * params_.reported_attitude_std_rad;
  counters.last_innovation.assign(1, residual);
  counters.last_nis = residual * residual / s;
  const bool passes_gate = counters.last_nis <= frontend_.compass_gate_chi2;
  // A noisy compass never repeats a reading bit for bit while the boat moves enough to fail the
  // gate: a repeated gated reading is a stuck (frozen) compass, never a reason to re-acquire.
  const bool repeated = have_compass_stamp_ && compass.heading == last_compass_heading_;
  last_compass_heading_ = compass.heading;
  if (passes_gate) consecutive_compass_gated_ = 0;
  if (!passes_gate && (repeated || consecutive_compass_gated_ < kMaxConsecutiveCompassGated)) {
    ++counters.rejected_gate;
    if (!repeated) ++consecutive_compass_gated_;
    return;
  }
  ++counters.accepted;  // within the gate, or re-acquiring until a heading passes it again
  // The compass gives only the heading: the measured north direction shares the current roll
  // and pitch, so the correction acts about the world vertical only.
  const Matrix3d r_measured = rotationFromEuler(euler.x(), euler.y(), compass.heading);
  const Vector3d v = r_measured.transpose() * Vector3d::UnitX();
  const Vector3d v_hat = r.transpose() * Vector3d::UnitX();
  const double hold = have_compass_stamp_ ? std::min(compass.stamp - last_compass_stamp_,
                                                     params_.max_correction_interval_s)
                                          : params_.max_correction_interval_s;
  last_compass_stamp_ = compass.stamp;
  have_compass_stamp_ = true;
  // Applied by the IMU steps up to the next compass sample (see processImu): at 10 Hz a single
  // step of a whole interval's correction would be a jump in the attitude (Eq. 9) every 0.1 s.
  compass_correction_ = correction(v, v_hat, params_.k_compass);
  compass_correction_from_ = compass.stamp;
  compass_correction_until_ = compass.stamp + std::max(hold, 0.0);
}

void MbcfFilter::processGps(const GpsSample& gps) {
  if (!initialized_) {
    ++mutableCounters(Sensor::kGps).accepted;
    init_gps_ = gps;
    have_gps_ = true;
    tryInitialize(gps.stamp);
    return;
  }
  predictTo(gps.stamp);
  const Matrix3d r_att = attitude_.toRotationMatrix();
  const Vector3d innovation =
      gps.antenna_position_ned - predictGps(y_, r_att, frontend_.gps_lever_arm_frd);
  const Eigen::Matrix<double, 3, kDim> h = gpsJacobian();
  Eigen::Matrix3d r;
  if (!gateGps<kDim>(gps, innovation, h, 0, &covariance_, &r)) return;
  applyUpdate<3>(innovation, h, r);
}

void MbcfFilter::processThrust(const ThrustSample& thrust) {
  ++mutableCounters(Sensor::kThrusters).accepted;
  if (initialized_) predictTo(thrust.stamp);
  thrust_.set(thrust.stamp, thrusterWrench(params_.model.thrusters, thrust.thrust));
}

NavState MbcfFilter::state() const {
  NavState s;
  s.stamp = time_;
  s.position_ned = y_.segment<3>(kPos);
  s.orientation_ned_frd = attitude_;
  s.velocity_frd = y_.segment<3>(kVel);
  s.angular_velocity_frd = omega_;
  s.gyro_bias_frd = gyro_bias_;
  s.pose_covariance.setZero();
  s.pose_covariance.block<3, 3>(0, 0) = covariance_.block<3, 3>(kPos, kPos);
  // The CF carries no covariance; the configured attitude accuracy is reported instead.
  s.pose_covariance.diagonal().tail<3>().setConstant(params_.reported_attitude_std_rad *
                                                     params_.reported_attitude_std_rad);
  s.twist_covariance.setZero();
  s.twist_covariance.block<3, 3>(0, 0) = covariance_.block<3, 3>(kVel, kVel);
  s.twist_covariance.diagonal().tail<3>().setConstant(params_.reported_angular_rate_std_radps *
                                                      params_.reported_angular_rate_std_radps);
  s.gps_offset_ned = y_.segment<3>(kGpsOffset);
  s.gps_offset_variance_ned = covariance_.diagonal().segment<3>(kGpsOffset);
  s.map_offset_known = mapOffsetPrior().known;
  s.map_offset_ned = y_.segment<3>(kMapOffset);
  s.map_offset_variance_ned = covariance_.diagonal().segment<3>(kMapOffset);
  return s;
}

}  // namespace asv_estimation
