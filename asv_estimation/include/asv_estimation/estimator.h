// Common front end of the three filters: validation, reorder buffer and per-sensor counters.
//
// Measurements are queued with add*(); they are released to the filter in stamp order once the
// newest stamp seen is reorder_buffer_s ahead of them. Invalid values (NaN/Inf, absurd
// magnitudes, non-positive GPS covariance, NO_FIX), measurements older than what was already
// released and duplicate stamps of one sensor are rejected and counted, never fused. A stamp more
// than frontend.max_time_jump_s off the current timeline (ahead of the newest stamp or behind the
// released one) is rejected as out of order unless kTimelineConfirmations consecutive
// measurements confirm the new timeline (bag loop, clock step, pause): the filter then restarts.
#pragma once

#include "asv_estimation/params.h"
#include "asv_estimation/types.h"

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <initializer_list>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace asv_estimation {

class Estimator {
 public:
  explicit Estimator(const FrontendParams& frontend);
  virtual ~Estimator() = default;

  /// Queue a measurement. Returns false when it was rejected (and counted) on entry.
  bool addImu(const ImuSample& imu);
  bool addGps(const GpsSample& gps);
  bool addCompass(const CompassSample& compass);
  bool addThrust(const ThrustSample& thrust);
  /// A registration of a laser sweep to the shore map (beyond the paper; MB3D and MBCF, with
  /// map_fix.enabled). It measures position + map offset, while GPS measures position + GPS
  /// offset: against a well-anchored map the GPS offset becomes observable. A sweep is
  /// registered after it ended, so fixes come late: one behind the filter by up to
  /// map_fix.max_delay_s is fused at once, its innovation taken at its own stamp with the
  /// filter's predicted motion since then (model/IMU motion, not the updates) and that motion's
  /// error (map_fix.delay_motion_std_mps per second) added to its covariance. Refused (and
  /// counted) when invalid, older than that or than the last fix, ahead of the timeline, before
  /// the filter is initialized, without a map anchor (anchorMapToCurrentEstimate /
  /// setMapOffsetPrior), or by a filter that does not fuse map fixes (IC: it has no GPS-offset
  /// state).
  bool addMapFix(const MapFixSample& fix);
  /// True when addMapFix can fuse (the filter has the states and map_fix.enabled).
  bool fusesMapFixes() const { return has_map_offset_state_ && map_fix_.enabled; }
  /// The map was just started from this filter's own poses: its offset is this filter's position
  /// error now (the offset state becomes a copy of the position error, correlations included).
  /// When another filter's poses built it, `map_minus_own_estimate_ned` [m] is that filter's
  /// position minus this one's, added to the offset. Returns false before the filter is
  /// initialized (nothing is anchored then).
  virtual bool anchorMapToCurrentEstimate(
      const Eigen::Vector3d& map_minus_own_estimate_ned = Eigen::Vector3d::Zero()) {
    (void)map_minus_own_estimate_ned;
    return false;
  }
  /// The map comes from earlier sessions: prior of its offset (map = world + offset), NED [m],
  /// [m^2], e.g. asv_map_anchoring's anchor. Kept across restarts; applied at initialization.
  void setMapOffsetPrior(const Eigen::Vector3d& offset_ned, const Eigen::Matrix3d& covariance_ned);
  /// A map of earlier sessions without an anchor: it was built from GPS-based poses, so its
  /// offset is as uncertain as the GPS offset (gps_offset's stationary standard deviations).
  void setMapOffsetPriorFromGpsStatistics();
  /// Releases every buffered measurement (end of a recording).
  void flush();

  virtual const char* name() const = 0;
  virtual bool initialized() const = 0;
  /// Estimate at the stamp of the last released measurement.
  virtual NavState state() const = 0;

  const SensorCounters& counters(Sensor sensor) const {
    return counters_[static_cast<std::size_t>(sensor)];
  }
  /// Restarts on another timeline (a forward or backward stamp jump beyond
  /// frontend.max_time_jump_s confirmed by kTimelineConfirmations consecutive measurements).
  std::uint64_t resets() const { return resets_; }
  /// A divergence: the state passed a bound of the front end's (non-finite state or covariance,
  /// speed above frontend.max_speed_mps, position standard deviation above
  /// frontend.max_position_std_m, frontend.max_consecutive_gated compass readings or map fixes
  /// gated in a row; a stuck compass, repeating one reading, does not count). The filter was reset
  /// there and initializes again from the next fixes.
  struct Divergence {
    double stamp = 0.0;  // [s] of the measurement after which it was detected
    std::string reason;
  };
  std::uint64_t divergences() const { return divergences_; }
  /// Why the IMU is refused ("" while it is not): the start-up gravity check failed (see
  /// FrontendParams::gravity_check_s); every IMU sample is then counted invalid.
  const std::string& imuRefusal() const { return imu_refusal_; }
  /// The first kDivergencesLogged divergences (the count goes on).
  const std::vector<Divergence>& divergenceLog() const { return divergence_log_; }
  static constexpr std::size_t kDivergencesLogged = 20;
  /// The state is checked after every GPS, compass or map fix and every this many IMU samples.
  static constexpr int kImuSamplesPerHealthCheck = 100;
  static constexpr int kTimelineConfirmations = 10;
  /// Consecutive gated GPS fixes after which the next one is fused anyway (see gateGps).
  static constexpr int kGpsReacquireAfterGated = 10;
  /// Stamp [s] of the last measurement handed to the filter (NaN before the first).
  double releasedUntil() const { return released_until_; }
  std::size_t buffered() const { return buffer_.size(); }
  const FrontendParams& frontend() const { return frontend_; }
  /// Antenna position [m] relative to the CoG in FRD (the ROS wrapper sets it from TF).
  void setGpsLeverArm(const Eigen::Vector3d& lever_arm_frd) {
    frontend_.gps_lever_arm_frd = lever_arm_frd;
  }

  // Direct, unbuffered processing: used by the buffer and by benchmarks. Inputs must be valid and
  // in stamp order.
  virtual void processImu(const ImuSample& imu) = 0;
  virtual void processGps(const GpsSample& gps) = 0;
  virtual void processCompass(const CompassSample& compass) = 0;
  virtual void processThrust(const ThrustSample& thrust) = 0;
  /// `motion_since_fix_ned`: the filter's predicted motion from the fix's stamp to now [m];
  /// `delay_s`: how far the fix is behind the filter (0 for a fix fused in stamp order).
  virtual void processMapFix(const MapFixSample& fix, const Eigen::Vector3d& motion_since_fix_ned,
                             double delay_s);

 protected:
  /// Derived filters with map-offset states call this with their parameters.
  void enableMapFixes(const MapFixParams& params, const GpsOffsetParams& gps_offset) {
    map_fix_ = params;
    gps_offset_ = gps_offset;
    has_map_offset_state_ = true;
  }
  /// Predicted (model/IMU) motion of a step, accumulated to bridge late map fixes.
  void recordMotion(const Eigen::Vector3d& delta_ned) { motion_ned_ += delta_ned; }
  struct MapOffsetPrior {
    bool known = false;
    Eigen::Vector3d mean_ned = Eigen::Vector3d::Zero();            // [m]
    Eigen::Matrix3d covariance_ned = Eigen::Matrix3d::Identity();  // [m^2]
  };
  const MapOffsetPrior& mapOffsetPrior() const { return map_offset_prior_; }
  /// Derived filters apply a newly set prior to their state (when initialized).
  virtual void applyMapOffsetPrior() {}

  /// Map-offset states of MB3D and MBCF: position at `pos`, map offset at `off` (NED, 3 each).
  /// The prior replaces the offset block and its correlations.
  template <int Dim>
  static void setMapOffsetState(const MapOffsetPrior& prior, int off,
                                Eigen::Matrix<double, Dim, 1>* x,
                                Eigen::Matrix<double, Dim, Dim>* p) {
    x->template segment<3>(off) = prior.mean_ned;
    p->template middleRows<3>(off).setZero();
    p->template middleCols<3>(off).setZero();
    p->template block<3, 3>(off, off) = prior.covariance_ned;
  }
  /// The map started now from the estimate: offset = estimate - truth = -(position error), so
  /// its mean is `shift_ned` (see anchorMapToCurrentEstimate), its covariance the position's and
  /// its correlations the position's negated. (Rows first, then columns: the (off, off) block
  /// becomes (-1)(-1) P_pos,pos.) Remembered as the prior of a restart, which loses the
  /// correlations.
  template <int Dim>
  void anchorMapOffsetToPosition(int pos, int off, const Eigen::Vector3d& shift_ned,
                                 Eigen::Matrix<double, Dim, 1>* x,
                                 Eigen::Matrix<double, Dim, Dim>* p) {
    x->template segment<3>(off) = shift_ned;
    p->template middleRows<3>(off) = -p->template middleRows<3>(pos);
    p->template middleCols<3>(off) = -p->template middleCols<3>(pos);
    map_offset_prior_.known = true;
    map_offset_prior_.mean_ned = shift_ned;
    map_offset_prior_.covariance_ned = p->template block<3, 3>(off, off);
  }
  /// False (and counted) for a fix the filter cannot use yet: not initialized or not anchored.
  bool mapFixUsable(bool initialized) {
    if (initialized && map_offset_prior_.known) return true;
    ++mutableCounters(Sensor::kMapFix).rejected_invalid;
    return false;
  }
  /// Map-fix update skeleton: z = fix + motion since its stamp, predicted position + offset,
  /// covariance floored and widened by the delay, chi-squared gate. True when it may be fused
  /// with *innovation, *h and *r.
  template <int Dim>
  bool mapFixUpdate(const MapFixSample& fix, const Eigen::Vector3d& motion_since_fix_ned,
                    double delay_s, const Eigen::Matrix<double, Dim, 1>& x,
                    const Eigen::Matrix<double, Dim, Dim>& p, int pos, int off,
                    Eigen::Vector3d* innovation, Eigen::Matrix<double, 3, Dim>* h,
                    Eigen::Matrix3d* r) {
    *innovation = fix.position_ned + motion_since_fix_ned - x.template segment<3>(pos) -
                  x.template segment<3>(off);
    h->setZero();
    h->template block<3, 3>(0, pos).setIdentity();
    h->template block<3, 3>(0, off).setIdentity();
    *r = 0.5 * (fix.covariance_ned + fix.covariance_ned.transpose());
    r->diagonal() = r->diagonal().cwiseMax(map_fix_.min_variance_m2);
    const double motion_std = map_fix_.delay_motion_std_mps * delay_s;
    r->diagonal().array() += motion_std * motion_std;
    const Eigen::Matrix3d s = *h * p * h->transpose() + *r;
    return gateAndRecord<3>(Sensor::kMapFix, *innovation, s, map_fix_.gate_chi2);
  }
  /// Offsets of the model-error states that MB3D and MBCF share (3 for each offset, 2 else).
  struct ModelErrorStates {
    int environment_force, damping_error, gps_offset, map_offset;
  };
  /// Exact discretization of the GPS offset's b_dot = -b / tau over dt in the state; returns the
  /// decay factor (1 when the state is disabled): F's GPS-offset block is decay I (see
  /// propagateModelCovariance).
  template <int Dim>
  static double decayGpsOffset(const GpsOffsetParams& offset, double dt, int at,
                               Eigen::Matrix<double, Dim, 1>* x) {
    if (!offset.enabled) return 1.0;
    const double decay = std::exp(-dt / offset.time_constant_s);
    x->template segment<3>(at) *= decay;
    return decay;
  }
  /// The non-zero blocks of the model Jacobian A = d(xdot)/dx of MB3D and MBCF: the model core
  /// (the states [0, Core) that Fossen's model couples densely: position, attitude, velocities)
  /// and the velocity rows' dependence on the four model-error states (environment force north,
  /// east, damping error surge, sway), which is how those enter the model (Eq. 2). Every other
  /// entry of A is zero (see propagateModelCovariance).
  template <int Core>
  struct ModelJacobian {
    Eigen::Matrix<double, Core, Core> core_wrt_core;
    Eigen::Matrix<double, 3, 4> velocity_wrt_model_error;
  };
  /// P <- F P F^T for the Euler-step transition F = I + dt A of MB3D and MBCF, by blocks instead
  /// of two dense Dim^3 products. With the core c = [0, Core) and the rest o = [Core, Dim):
  ///   F = [F_cc F_co; 0 S],  F_co = dt A_co non-zero only in its 3x4 block (velocity rows at
  ///   `velocity`, model-error columns at `model_error`),  S = diagonal.
  /// A's rows of the rest are zero: the gyro bias, model-error and map-offset states are random
  /// walks (their F block is I, their noise is added after) and the GPS offset is Gauss-Markov,
  /// discretized exactly as decay I (`gps_decay`, at `gps_offset`). A's columns of the rest are
  /// zero but for the model-error states: the gyro bias enters only the gyro measurement and the
  /// offsets only the fixes. Hence, exactly (the dense product's terms, summed in another order):
  ///   W = F_c. P = F_cc P_c. + F_co P_o.            (Core x Dim)
  ///   P'_cc = W_.c F_cc^T + W_.o F_co^T,  P'_co = W_.o S,  P'_oc = P'_co^T,  P'_oo = S P_oo S.
  /// For MB3D (25 states, core 12) 5.8k multiplications instead of the dense 31k.
  /// P' is exactly symmetric (P'_oc is written as P'_co^T, P'_cc and P'_oo are averaged with
  /// their transposes, which also drops the rounding asymmetry an update may have left in P_oo).
  /// Fixed-size temporaries only: no heap allocation.
  template <int Dim, int Core>
  static void propagateModelCovariance(const Eigen::Matrix<double, Core, Core>& f_core,
                                       const Eigen::Matrix<double, 3, 4>& f_velocity_model_error,
                                       int velocity, int model_error, int gps_offset,
                                       double gps_decay, Eigen::Matrix<double, Dim, Dim>* p) {
    constexpr int kRest = Dim - Core;
    // lazyProduct: coefficient-wise products, faster than GEMM's packing at these sizes.
    Eigen::Matrix<double, Core, Dim> w = f_core.lazyProduct(p->template topRows<Core>());
    w.template middleRows<3>(velocity).noalias() +=
        f_velocity_model_error * p->template middleRows<4>(model_error);
    Eigen::Matrix<double, Core, Core> p_core =
        w.template leftCols<Core>().lazyProduct(f_core.transpose());
    p_core.template middleCols<3>(velocity).noalias() +=
        w.template middleCols<4>(model_error) * f_velocity_model_error.transpose();
    Eigen::Matrix<double, kRest, kRest> p_rest = p->template bottomRightCorner<kRest, kRest>();
    if (gps_decay != 1.0) {  // S: the GPS-offset columns of W_.o, rows and columns of P_oo
      w.template middleCols<3>(gps_offset) *= gps_decay;
      p_rest.template middleRows<3>(gps_offset - Core) *= gps_decay;
      p_rest.template middleCols<3>(gps_offset - Core) *= gps_decay;
    }
    p->template topRightCorner<Core, kRest>() = w.template rightCols<kRest>();
    p->template bottomLeftCorner<kRest, Core>() = w.template rightCols<kRest>().transpose();
    p->template topLeftCorner<Core, Core>() = 0.5 * (p_core + p_core.transpose());
    p->template bottomRightCorner<kRest, kRest>() = 0.5 * (p_rest + p_rest.transpose());
  }
  /// Process noise of those states over dt, added after F P F^T: random walks of the force and
  /// the damping error, the Gauss-Markov driving noise of the GPS offset (`decay` from
  /// decayGpsOffset) and the map offset's walk once a map is anchored.
  template <int Dim>
  void addModelErrorNoise(const EnvironmentForceParams& env, const DampingErrorParams& damping,
                          const GpsOffsetParams& offset, double decay, double dt,
                          const ModelErrorStates& at, Eigen::Matrix<double, Dim, Dim>* p) const {
    if (env.enabled)
      p->diagonal().template segment<2>(at.environment_force).array() +=
          env.random_walk_n_per_sqrt_s * env.random_walk_n_per_sqrt_s * dt;
    if (damping.enabled)
      p->diagonal().template segment<2>(at.damping_error) +=
          damping.random_walk_kgps_per_sqrt_s.cwiseProduct(damping.random_walk_kgps_per_sqrt_s) *
          dt;
    if (offset.enabled) {
      const double keep = 1.0 - decay * decay;
      p->diagonal().template segment<2>(at.gps_offset).array() +=
          offset.horizontal_std_m * offset.horizontal_std_m * keep;
      (*p)(at.gps_offset + 2, at.gps_offset + 2) +=
          offset.vertical_std_m * offset.vertical_std_m * keep;
    }
    if (map_offset_prior_.known)
      p->diagonal().template segment<3>(at.map_offset).array() += mapOffsetProcessVariance(dt);
  }
  /// Standard deviation [m] of the map-offset states before a map is anchored. Unobserved and
  /// uncorrelated, they change no other state; a covariance without zero blocks stays
  /// positive definite.
  static constexpr double kUnanchoredMapStdM = 10.0;
  /// Process noise of the map offset per step (it may differ by region of the map).
  double mapOffsetProcessVariance(double dt) const {
    const double q = map_fix_.map_offset_random_walk_m_per_sqrt_s;
    return q * q * dt;
  }

  /// Number of thrust values expected per command; a negative value means commands are ignored.
  virtual int expectedThrusterCount() const = 0;
  virtual double maxThrust() const { return 0.0; }
  /// Back to the uninitialized state (after a forward time jump).
  virtual void reset() = 0;

  SensorCounters& mutableCounters(Sensor sensor) {
    return counters_[static_cast<std::size_t>(sensor)];
  }
  /// Result of one chi-squared-gated EKF update; returns true when it may be fused.
  template <int N>
  bool gateAndRecord(Sensor sensor, const Eigen::Matrix<double, N, 1>& innovation,
                     const Eigen::Matrix<double, N, N>& innovation_covariance, double gate_chi2) {
    SensorCounters& c = mutableCounters(sensor);
    const double nis = innovation.dot(innovation_covariance.inverse() * innovation);
    c.last_innovation.assign(innovation.data(), innovation.data() + N);
    c.last_nis = nis;
    if (!(nis <= gate_chi2)) {  // also catches NaN
      ++c.rejected_gate;
      // A compass repeating one reading bit for bit is stuck: the sensor, not the state, is off
      // (its readings stay gated, they say nothing about divergence).
      if (!(sensor == Sensor::kCompass && compass_repeats_))
        ++consecutive_gated_[static_cast<std::size_t>(sensor)];
      return false;
    }
    ++c.accepted;
    consecutive_gated_[static_cast<std::size_t>(sensor)] = 0;
    return true;
  }

  /// One block of a diagonal initial covariance: `size` error-state entries from `offset` with
  /// standard deviation `std_dev` (in the units of those states).
  struct InitialStd {
    int offset;
    int size;
    double std_dev;
  };
  /// Initial covariance set-up of the three filters: diagonal, zero outside the named blocks.
  template <int Dim>
  static Eigen::Matrix<double, Dim, Dim> initialCovariance(
      std::initializer_list<InitialStd> blocks) {
    Eigen::Matrix<double, Dim, Dim> p = Eigen::Matrix<double, Dim, Dim>::Zero();
    for (const InitialStd& b : blocks)
      p.diagonal().segment(b.offset, b.size).setConstant(b.std_dev * b.std_dev);
    return p;
  }

  /// GPS update skeleton of the three filters: measurement covariance (symmetrized, variances
  /// floored at frontend.gps_min_variance_m2), innovation covariance and chi-squared gate.
  /// Returns true when the fix may be fused with *r (the caller applies its own update, with
  /// H P H^T + R recomputed from *covariance). A run of kGpsReacquireAfterGated consecutive
  /// gated fixes means the filter, not the receiver, is off (it dead-reckoned through an outage
  /// on a model that missed the wind or the current, and its covariance did not grow enough):
  /// the position block at `position_offset` of *covariance is then inflated by the squared
  /// innovation and the fix is fused (counted accepted), instead of locking the GPS out for good.
  template <int Dim>
  bool gateGps(const GpsSample& gps, const Eigen::Vector3d& innovation,
               const Eigen::Matrix<double, 3, Dim>& h, int position_offset,
               Eigen::Matrix<double, Dim, Dim>* covariance, Eigen::Matrix3d* r) {
    *r = 0.5 * (gps.covariance_ned + gps.covariance_ned.transpose());
    r->diagonal() = r->diagonal().cwiseMax(frontend_.gps_min_variance_m2);
    const Eigen::Matrix3d s = h * *covariance * h.transpose() + *r;
    SensorCounters& c = mutableCounters(Sensor::kGps);
    const double nis = innovation.dot(s.inverse() * innovation);
    c.last_innovation.assign(innovation.data(), innovation.data() + 3);
    c.last_nis = nis;
    if (nis <= frontend_.gps_gate_chi2) {
      consecutive_gps_gated_ = 0;
      ++c.accepted;
      return true;
    }
    if (!std::isfinite(nis) || ++consecutive_gps_gated_ < kGpsReacquireAfterGated) {
      ++c.rejected_gate;
      return false;
    }
    consecutive_gps_gated_ = 0;
    // The whole covariance is scaled (not only the position block): the velocity, the biases and
    // any force state drifted with the position, and keeping the correlations lets this fix
    // correct them too. Scaled by NIS / gate, the fix lies on the gate; the position block is
    // then inflated by the squared innovation once more so that the fix dominates.
    *covariance *= nis / frontend_.gps_gate_chi2;
    covariance->template block<3, 3>(position_offset, position_offset).diagonal().array() +=
        innovation.squaredNorm();
    ++c.accepted;
    return true;
  }
  FrontendParams frontend_;

 private:
  struct Pending {
    Sensor sensor = Sensor::kImu;
    ImuSample imu;
    GpsSample gps;
    CompassSample compass;
    ThrustSample thrust;
    MapFixSample map_fix;
  };
  /// Predicted motion accumulated up to a released stamp (for late map fixes).
  struct MotionSample {
    double stamp;
    Eigen::Vector3d motion_ned;
  };
  bool admit(Sensor sensor, double stamp, bool valid);
  /// Back to uninitialized with what the filter's state implied (late-fix motion, gated runs);
  /// after a new timeline, a divergence or a refused IMU.
  void restartFilter();
  /// The divergence test of a released measurement (see Divergence); resets the filter.
  void checkHealth(Sensor sensor, double stamp);
  /// Start-up gravity check of one valid IMU sample; false once the IMU is refused.
  bool gravityCheck(const ImuSample& imu);
  /// Why the current state has diverged, or "" (see Divergence).
  std::string divergenceReason() const;
  void enqueue(double stamp, Pending&& pending);
  void release(double up_to_stamp);
  void dispatch(const Pending& pending);

  std::array<SensorCounters, kSensorCount> counters_;
  bool has_map_offset_state_ = false;  // false: this filter does not fuse map fixes (IC)
  MapFixParams map_fix_;
  GpsOffsetParams gps_offset_;  // its statistics are the prior of a map without an anchor
  MapOffsetPrior map_offset_prior_;
  Eigen::Vector3d motion_ned_ = Eigen::Vector3d::Zero();  // [m] sum of recordMotion()
  std::deque<MotionSample> motion_history_;               // covers the last max_delay_s
  // Ordered by stamp, then by sensor (equal stamps are fused in a fixed order, whatever their
  // arrival order), then by arrival.
  std::map<std::tuple<double, std::size_t, std::uint64_t>, Pending> buffer_;
  std::array<double, kSensorCount> last_stamp_;  // last stamp admitted per sensor
  std::uint64_t sequence_ = 0;
  std::uint64_t resets_ = 0;
  std::uint64_t divergences_ = 0;
  std::vector<Divergence> divergence_log_;
  int imu_since_health_check_ = 0;
  std::array<int, kSensorCount> consecutive_gated_{};  // gated in a row per sensor
  std::string imu_refusal_;
  bool gravity_checked_ = false;
  double gravity_check_from_s_ = 0.0;  // [s] stamp of the first IMU sample of the check
  Eigen::Vector3d gravity_sum_frd_ = Eigen::Vector3d::Zero();  // [m/s^2] sum of specific forces
  int gravity_samples_ = 0;
  bool compass_repeats_ = false;  // the released compass reading equals the previous one
  double last_released_compass_heading_ = 0.0;  // [rad] the previous released compass reading
  int consecutive_gps_gated_ = 0;               // GPS fixes gated in a row (see gateGps)
  int timeline_candidates_ = 0;                 // consecutive measurements off the current timeline
  double timeline_candidate_stamp_ = 0.0;       // [s] stamp of the last of them
  double newest_stamp_;
  double released_until_;
};

bool isFinite(const Eigen::MatrixXd& m);

}  // namespace asv_estimation
