#include "asv_estimation/mb3d_filter.h"

#include "asv_estimation/so3.h"
#include "asv_estimation/vessel_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace asv_estimation {

namespace {
using Eigen::Matrix3d;
using Eigen::Vector3d;
}  // namespace

Matrix3d rotatedVectorEulerJacobian(double roll, double pitch, double yaw, const Vector3d& v) {
  // R = Rz Ry Rx; dRx/droll = Rx S(e1), dRy/dpitch = Ry S(e2), dRz/dyaw = S(e3) Rz.
  const Matrix3d rx = Eigen::AngleAxisd(roll, Vector3d::UnitX()).toRotationMatrix();
  const Matrix3d ry = Eigen::AngleAxisd(pitch, Vector3d::UnitY()).toRotationMatrix();
  const Matrix3d rz = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  Matrix3d j;
  j.col(0) = rz * ry * rx * skew(Vector3d::UnitX()) * v;
  j.col(1) = rz * ry * skew(Vector3d::UnitY()) * rx * v;
  j.col(2) = skew(Vector3d::UnitZ()) * rz * ry * rx * v;
  return j;
}

// d(R^T v)/d(roll, pitch, yaw) for R = Rz Ry Rx: (dR/dtheta_i)^T v with dRx/droll = Rx S(e1),
// dRy/dpitch = Ry S(e2), dRz/dyaw = S(e3) Rz, and S^T = -S.
Matrix3d inverseRotatedVectorEulerJacobian(double roll, double pitch, double yaw,
                                           const Vector3d& v) {
  const Matrix3d rx = Eigen::AngleAxisd(roll, Vector3d::UnitX()).toRotationMatrix();
  const Matrix3d ry = Eigen::AngleAxisd(pitch, Vector3d::UnitY()).toRotationMatrix();
  const Matrix3d rz = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  const Matrix3d rt = (rz * ry * rx).transpose();
  Matrix3d j;
  j.col(0) = -skew(Vector3d::UnitX()) * rt * v;
  j.col(1) = -rx.transpose() * skew(Vector3d::UnitY()) * ry.transpose() * rz.transpose() * v;
  j.col(2) = -rt * skew(Vector3d::UnitZ()) * v;
  return j;
}

Matrix3d eulerRateEulerJacobian(double roll, double pitch, const Vector3d& w) {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch), tp = std::tan(pitch);
  Matrix3d dt_droll, dt_dpitch;
  dt_droll << 0.0, cr * tp, -sr * tp, 0.0, -sr, -cr, 0.0, cr / cp, -sr / cp;
  dt_dpitch << 0.0, sr / (cp * cp), cr / (cp * cp), 0.0, 0.0, 0.0, 0.0, sr * sp / (cp * cp),
      cr * sp / (cp * cp);
  Matrix3d j = Matrix3d::Zero();
  j.col(0) = dt_droll * w;
  j.col(1) = dt_dpitch * w;
  return j;
}

Mb3dFilter::Mb3dFilter(const Mb3dParams& params)
    : Estimator(params.frontend), params_(params), thrust_(params.model.command_timeout_s) {
  carryUnknownThrustInEnvironmentForce(&params_.model, &params_.environment_force);
  enableMapFixes(params.map_fix, params.gps_offset);
}

void Mb3dFilter::reset() {
  initialized_ = false;
  have_gps_ = have_compass_ = have_imu_ = false;
  thrust_.clear();
}

void Mb3dFilter::initialize(double stamp, const StateVector& x, const Covariance& p) {
  time_ = stamp;
  x_ = x;
  covariance_ = p;
  initialized_ = true;
}

Mb3dFilter::StateVector Mb3dFilter::derivative(const StateVector& x, const Vector6d& tau,
                                               const BoatModelParams& m) {
  // Eq. 1-4 (vessel_model.h) with the model-error states: the environment force enters as
  // tau + R^T (b_e, 0) and the damping error as D_x + dD_x, D_y + dD_y.
  FossenModel<double> model = fossenModelOf(m);
  model.linear_damping_kgps += Vector3d(x(kDampingError), x(kDampingError + 1), 0.0);
  const Vector3d environment_ned(x(kEnvForce), x(kEnvForce + 1), 0.0);
  StateVector xdot = StateVector::Zero();
  xdot.head<kCoreDim>() =
      fossenStateDerivative<double>(model, x.head<kCoreDim>(), tau, &environment_ned);
  return xdot;
}

Estimator::ModelJacobian<Mb3dFilter::kCoreDim> Mb3dFilter::modelJacobian(const StateVector& x,
                                                                         const BoatModelParams& m) {
  const double roll = x(kEuler), pitch = x(kEuler + 1), yaw = x(kEuler + 2);
  const Vector3d v = x.segment<3>(kLinVel);
  const Vector3d w = x.segment<3>(kAngVel);
  const Matrix3d inertia = m.inertia_kgm2.asDiagonal();
  const Matrix3d inertia_inv = m.inertia_kgm2.cwiseInverse().asDiagonal();
  ModelJacobian<kCoreDim> jac;
  CoreMatrix& a = jac.core_wrt_core;  // the core starts at state 0: same indices as the state
  a.setZero();
  a.block<3, 3>(kPos, kEuler) = rotatedVectorEulerJacobian(roll, pitch, yaw, v);
  a.block<3, 3>(kPos, kLinVel) = rotationFromEuler(roll, pitch, yaw);
  a.block<3, 3>(kEuler, kEuler) = eulerRateEulerJacobian(roll, pitch, w);
  a.block<3, 3>(kEuler, kAngVel) = eulerRateTransform(roll, pitch);
  a(kLinVel + 2, kPos + 2) = -m.restoring_z / m.mass_kg;
  const Vector3d environment_ned(x(kEnvForce), x(kEnvForce + 1), 0.0);
  a.block<3, 3>(kLinVel, kEuler) =
      inverseRotatedVectorEulerJacobian(roll, pitch, yaw, environment_ned) / m.mass_kg;
  // d(nu_1_dot)/d(b_e, dD): columns b_e north, east, then dD_x, dD_y.
  Eigen::Matrix<double, 3, 4>& a_model_error = jac.velocity_wrt_model_error;
  a_model_error.setZero();
  a_model_error.leftCols<2>() =
      rotationFromEuler(roll, pitch, yaw).transpose().leftCols<2>() / m.mass_kg;
  // d(-w x v)/dv = -[w]x, d(-w x v)/dw = [v]x.
  const Vector3d linear_damping =
      m.damping.head<3>() + Vector3d(x(kDampingError), x(kDampingError + 1), 0.0);
  a.block<3, 3>(kLinVel, kLinVel) = -skew(w) - Matrix3d(linear_damping.asDiagonal()) / m.mass_kg;
  a_model_error(0, 2) = -v.x() / m.mass_kg;
  a_model_error(1, 3) = -v.y() / m.mass_kg;
  a.block<3, 3>(kLinVel, kAngVel) = skew(v);
  a(kAngVel, kEuler) = -m.restoring_roll / m.inertia_kgm2.x();
  a(kAngVel + 1, kEuler + 1) = -m.restoring_pitch / m.inertia_kgm2.y();
  // d(w x I w)/dw = [w]x I - [I w]x.
  a.block<3, 3>(kAngVel, kAngVel) = -inertia_inv * (skew(w) * inertia - skew(inertia * w) +
                                                    Matrix3d(m.damping.tail<3>().asDiagonal()));
  return jac;
}

Mb3dFilter::Covariance Mb3dFilter::derivativeJacobian(const StateVector& x,
                                                      const BoatModelParams& m) {
  const ModelJacobian<kCoreDim> jac = modelJacobian(x, m);
  Covariance a = Covariance::Zero();
  a.topLeftCorner<kCoreDim, kCoreDim>() = jac.core_wrt_core;
  a.block<3, 4>(kLinVel, kEnvForce) = jac.velocity_wrt_model_error;
  return a;
}

Vector3d Mb3dFilter::predictGps(const StateVector& x, const Vector3d& lever_frd) {
  return x.segment<3>(kPos) +
         rotationFromEuler(x(kEuler), x(kEuler + 1), x(kEuler + 2)) * lever_frd +
         x.segment<3>(kGpsOffset);
}

Eigen::Matrix<double, 3, Mb3dFilter::kDim> Mb3dFilter::gpsJacobian(const StateVector& x,
                                                                   const Vector3d& lever_frd) {
  Eigen::Matrix<double, 3, kDim> h = Eigen::Matrix<double, 3, kDim>::Zero();
  h.block<3, 3>(0, kPos).setIdentity();
  h.block<3, 3>(0, kGpsOffset).setIdentity();
  h.block<3, 3>(0, kEuler) =
      rotatedVectorEulerJacobian(x(kEuler), x(kEuler + 1), x(kEuler + 2), lever_frd);
  return h;
}

Vector3d Mb3dFilter::predictGyro(const StateVector& x) {
  return x.segment<3>(kAngVel) + x.segment<3>(kBias);
}

Eigen::Matrix<double, 3, Mb3dFilter::kDim> Mb3dFilter::gyroJacobian() {
  Eigen::Matrix<double, 3, kDim> h = Eigen::Matrix<double, 3, kDim>::Zero();
  h.block<3, 3>(0, kAngVel).setIdentity();
  h.block<3, 3>(0, kBias).setIdentity();
  return h;
}

Eigen::Matrix<double, 1, Mb3dFilter::kDim> Mb3dFilter::headingJacobian() {
  Eigen::Matrix<double, 1, kDim> h = Eigen::Matrix<double, 1, kDim>::Zero();
  h(0, kEuler + 2) = 1.0;
  return h;
}

void Mb3dFilter::step(double dt) {
  const BoatModelParams& m = params_.model;
  const Vector6d tau = thrust_.at(time_);
  const ModelJacobian<kCoreDim> a = modelJacobian(x_, m);  // at the state before the step
  const StateVector xdot = derivative(x_, tau, m);
  x_ += dt * xdot;
  recordMotion(dt * xdot.segment<3>(kPos));
  const double offset_decay = decayGpsOffset<kDim>(params_.gps_offset, dt, kGpsOffset, &x_);
  x_(kEuler + 2) = wrapAngle(x_(kEuler + 2));
  // F = I + dt A: only eta and nu are coupled densely; the gyro bias, the model-error states
  // and the map offset keep identity rows and columns (the model-error states feed nu_1 through
  // the 3x4 block) and the GPS offset decays. See Estimator::propagateModelCovariance.
  const CoreMatrix f_core = CoreMatrix::Identity() + dt * a.core_wrt_core;
  const Eigen::Matrix<double, 3, 4> f_linvel_model_error = dt * a.velocity_wrt_model_error;
  propagateModelCovariance<kDim, kCoreDim>(f_core, f_linvel_model_error, kLinVel, kEnvForce,
                                           kGpsOffset, offset_decay, &covariance_);
  addProcessNoise(dt, offset_decay);  // diagonal: P stays exactly symmetric
  time_ += dt;
}

void Mb3dFilter::addProcessNoise(double dt, double gps_offset_decay) {
  const BoatModelParams& m = params_.model;
  // tau_e as white force/torque noise, gyro bias as a random walk.
  const double qf = m.force_noise_density * m.force_noise_density * dt / (m.mass_kg * m.mass_kg);
  covariance_.diagonal().segment<3>(kLinVel).array() += qf;
  const double qt = m.torque_noise_density * m.torque_noise_density * dt;
  covariance_.diagonal().segment<3>(kAngVel) +=
      qt * m.inertia_kgm2.cwiseProduct(m.inertia_kgm2).cwiseInverse();
  if (!m.thrust_commands) {  // the unknown yaw moment of differential thrust
    const double q_yaw = m.unknown_thrust_yaw_accel_noise_radps2_per_sqrt_hz;
    covariance_(kAngVel + 2, kAngVel + 2) += q_yaw * q_yaw * dt;
  }
  covariance_.diagonal().segment<3>(kBias).array() +=
      params_.gyro_bias_random_walk * params_.gyro_bias_random_walk * dt;
  addModelErrorNoise<kDim>(params_.environment_force, params_.damping_error, params_.gps_offset,
                           gps_offset_decay, dt, {kEnvForce, kDampingError, kGpsOffset, kMapOffset},
                           &covariance_);
}

void Mb3dFilter::predictTo(double stamp) {
  const double dt_fixed = params_.model.integration_dt_s;
  // Fixed steps; the remainder (< dt) is one shorter step so that updates happen at their stamp.
  while (stamp - time_ > 1e-9) {
    const double dt = std::min(dt_fixed, stamp - time_);
    step(dt);
  }
  time_ = std::max(time_, stamp);
}

template <int N>
void Mb3dFilter::applyUpdate(const Eigen::Matrix<double, N, 1>& innovation,
                             const Eigen::Matrix<double, N, kDim>& h,
                             const Eigen::Matrix<double, N, N>& r) {
  // Closed-form fixed-size inverse (N <= 3) is exact enough and avoids a GCC 12 false
  // array-bounds warning inside Eigen's LDLT on transposed products.
  const Eigen::Matrix<double, kDim, N> pht = covariance_ * h.transpose();
  const Eigen::Matrix<double, N, N> s = h * pht + r;
  const Eigen::Matrix<double, kDim, N> k = pht * s.inverse();
  x_ += k * innovation;
  x_(kEuler + 2) = wrapAngle(x_(kEuler + 2));
  clampDampingError();
  // Joseph form (I - KH) P (I - KH)^T + K R K^T, expanded into rank-N terms: exact for any
  // gain and O(n^2 N) instead of O(n^3).
  covariance_ += -k * pht.transpose() - pht * k.transpose() + (k * s) * k.transpose();
  covariance_ = 0.5 * (covariance_ + covariance_.transpose());
}

void Mb3dFilter::clampDampingError() {
  const double keep = params_.damping_error.min_damping_fraction;
  for (int axis = 0; axis < 2; ++axis)
    x_(kDampingError + axis) =
        std::max(x_(kDampingError + axis), -(1.0 - keep) * params_.model.damping(axis));
}

void Mb3dFilter::tryInitialize(double stamp) {
  if (!have_gps_ || !have_compass_) return;
  StateVector x = StateVector::Zero();
  if (have_imu_) {
    const Vector3d f = last_imu_.specific_force_frd;
    x(kEuler) = std::atan2(-f.y(), -f.z());
    x(kEuler + 1) = std::atan2(f.x(), std::hypot(f.y(), f.z()));
    x.segment<3>(kAngVel) = last_imu_.angular_velocity_frd;
  }
  x(kEuler + 2) = wrapAngle(init_compass_.heading);
  x.segment<3>(kPos) =
      init_gps_.antenna_position_ned -
      rotationFromEuler(x(kEuler), x(kEuler + 1), x(kEuler + 2)) * frontend_.gps_lever_arm_frd;
  const Mb3dParams& q = params_;
  // Disabled: zero prior and no random walk keep the force at zero, the paper's model.
  const double force_std = q.environment_force.enabled ? q.environment_force.initial_std_n : 0.0;
  const Eigen::Vector2d damping_std =
      q.damping_error.enabled ? q.damping_error.initial_std_kgps : Eigen::Vector2d::Zero();
  // Horizontal, vertical; the first fix carries the offset too.
  const Eigen::Vector2d offset_std =
      q.gps_offset.enabled
          ? Eigen::Vector2d(q.gps_offset.horizontal_std_m, q.gps_offset.vertical_std_m)
          : Eigen::Vector2d::Zero();
  const Covariance p = initialCovariance<kDim>({{kPos, 3, q.initial_position_std_m},
                                                {kEuler, 2, q.initial_roll_pitch_std_rad},
                                                {kEuler + 2, 1, q.initial_yaw_std_rad},
                                                {kLinVel, 3, q.initial_velocity_std_mps},
                                                {kAngVel, 3, q.initial_angular_rate_std_radps},
                                                {kBias, 3, q.initial_gyro_bias_std_radps},
                                                {kEnvForce, 2, force_std},
                                                {kDampingError, 1, damping_std.x()},
                                                {kDampingError + 1, 1, damping_std.y()},
                                                {kGpsOffset, 2, offset_std.x()},
                                                {kGpsOffset + 2, 1, offset_std.y()},
                                                {kMapOffset, 3, kUnanchoredMapStdM}});
  initialize(stamp, x, p);
  applyMapOffsetPrior();
}

void Mb3dFilter::applyMapOffsetPrior() {
  if (initialized_ && mapOffsetPrior().known)
    setMapOffsetState<kDim>(mapOffsetPrior(), kMapOffset, &x_, &covariance_);
}

bool Mb3dFilter::anchorMapToCurrentEstimate(const Vector3d& map_minus_own_estimate_ned) {
  if (!initialized_) return false;
  anchorMapOffsetToPosition<kDim>(kPos, kMapOffset, map_minus_own_estimate_ned, &x_, &covariance_);
  return true;
}

void Mb3dFilter::processMapFix(const MapFixSample& fix, const Vector3d& motion_since_fix_ned,
                               double delay_s) {
  if (!mapFixUsable(initialized_)) return;
  if (fix.stamp > time_) predictTo(fix.stamp);
  Vector3d innovation;
  Eigen::Matrix<double, 3, kDim> h;
  Matrix3d r;
  if (mapFixUpdate<kDim>(fix, motion_since_fix_ned, delay_s, x_, covariance_, kPos, kMapOffset,
                         &innovation, &h, &r))
    applyUpdate<3>(innovation, h, r);
}

void Mb3dFilter::processImu(const ImuSample& imu) {
  last_imu_ = imu;
  have_imu_ = true;
  if (!initialized_) {
    ++mutableCounters(Sensor::kImu).accepted;
    return;
  }
  predictTo(imu.stamp);
  const Vector3d innovation = imu.angular_velocity_frd - predictGyro(x_);
  const Eigen::Matrix<double, 3, kDim> h = gyroJacobian();
  const double var = params_.gyro_measurement_std_radps * params_.gyro_measurement_std_radps;
  const Eigen::Matrix3d r = Eigen::Matrix3d::Identity() * var;
  const Eigen::Matrix3d s = h * covariance_ * h.transpose() + r;
  // The gyro is not gated (a fast roll is real); the chi^2 bound is infinite.
  gateAndRecord<3>(Sensor::kImu, innovation, s, std::numeric_limits<double>::infinity());
  applyUpdate<3>(innovation, h, r);
}

void Mb3dFilter::processGps(const GpsSample& gps) {
  if (!initialized_) {
    ++mutableCounters(Sensor::kGps).accepted;
    init_gps_ = gps;
    have_gps_ = true;
    tryInitialize(gps.stamp);
    return;
  }
  predictTo(gps.stamp);
  const Vector3d innovation =
      gps.antenna_position_ned - predictGps(x_, frontend_.gps_lever_arm_frd);
  const Eigen::Matrix<double, 3, kDim> h = gpsJacobian(x_, frontend_.gps_lever_arm_frd);
  Eigen::Matrix3d r;
  if (!gateGps<kDim>(gps, innovation, h, kPos, &covariance_, &r)) return;
  applyUpdate<3>(innovation, h, r);
}

void Mb3dFilter::processCompass(const CompassSample& compass) {
  if (!initialized_) {
    ++mutableCounters(Sensor::kCompass).accepted;
    init_compass_ = compass;
    have_compass_ = true;
    tryInitialize(compass.stamp);
    return;
  }
  predictTo(compass.stamp);
  const double variance = compass.variance > 0.0 ? compass.variance
                                                 : frontend_.compass_default_std_rad *
                                                       frontend_.compass_default_std_rad;
  Eigen::Matrix<double, 1, 1> innovation(wrapAngle(compass.heading - x_(kEuler + 2)));
  const Eigen::Matrix<double, 1, kDim> h = headingJacobian();
  const Eigen::Matrix<double, 1, 1> r(variance);
  const Eigen::Matrix<double, 1, 1> s = h * covariance_ * h.transpose() + r;
  if (!gateAndRecord<1>(Sensor::kCompass, innovation, s, frontend_.compass_gate_chi2)) return;
  applyUpdate<1>(innovation, h, r);
}

void Mb3dFilter::processThrust(const ThrustSample& thrust) {
  ++mutableCounters(Sensor::kThrusters).accepted;
  if (initialized_) predictTo(thrust.stamp);  // the old command acts up to the new one
  thrust_.set(thrust.stamp, thrusterWrench(params_.model.thrusters, thrust.thrust));
}

NavState Mb3dFilter::state() const {
  NavState s;
  s.stamp = time_;
  const double roll = x_(kEuler), pitch = x_(kEuler + 1), yaw = x_(kEuler + 2);
  const Matrix3d r = rotationFromEuler(roll, pitch, yaw);
  s.position_ned = x_.segment<3>(kPos);
  s.orientation_ned_frd = Eigen::Quaterniond(r);
  s.velocity_frd = x_.segment<3>(kLinVel);
  s.angular_velocity_frd = x_.segment<3>(kAngVel);
  s.gyro_bias_frd = x_.segment<3>(kBias);
  // World-frame attitude error of Euler errors: dtheta_world = R T(Theta)^-1 dTheta.
  Eigen::Matrix<double, 6, kDim> j = Eigen::Matrix<double, 6, kDim>::Zero();
  j.block<3, 3>(0, kPos).setIdentity();
  j.block<3, 3>(3, kEuler) = r * eulerRateTransform(roll, pitch).inverse();
  s.pose_covariance = j * covariance_ * j.transpose();
  s.twist_covariance = covariance_.block<6, 6>(kLinVel, kLinVel);
  s.gps_offset_ned = x_.segment<3>(kGpsOffset);
  s.gps_offset_variance_ned = covariance_.diagonal().segment<3>(kGpsOffset);
  s.map_offset_known = mapOffsetPrior().known;
  s.map_offset_ned = x_.segment<3>(kMapOffset);
  s.map_offset_variance_ned = covariance_.diagonal().segment<3>(kMapOffset);
  return s;
}

}  // namespace asv_estimation
