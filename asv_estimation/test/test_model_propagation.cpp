// The block-structured covariance prediction of MB3D and MBCF (Estimator::propagateModelCovariance)
// against the dense P' = F P F^T + Q that it replaced, with F = I + dt A built here from the
// filters' own dense Jacobian (derivativeJacobian, checked against numerical differences in
// test_jacobians) and the GPS offset's exact decay. Random states, covariances (correlated,
// standard deviations over four decades), step lengths and configurations (GPS offset on/off, map
// anchored or not, thrust commands or not), one step each and then many steps in a row: the two
// must agree to rounding (1e-12 of each entry's scale sqrt(P_ii P_jj), the state to 1e-12
// relative), and the structured P' must be exactly symmetric.
//
// Q is taken from the filter itself, as the step of a zero covariance: the propagation is linear
// in P, so F 0 F^T = 0 exactly and what is left is the (diagonal) process noise alone.
#include "asv_estimation/mb3d_filter.h"
#include "asv_estimation/mbcf_filter.h"
#include "asv_estimation/so3.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

namespace asv_estimation {
namespace {

constexpr double kRelativeTolerance = 1e-12;
constexpr int kRandomTrials = 300;
constexpr int kStepsInARow = 500;
/// [s] step of the many-steps tests: a power of two, so that every stamp k dt is exact and the
/// filter's steps (stamp - time) are dt to the last bit, like the reference's.
constexpr double kExactStepS = 1.0 / 128.0;

using Rng = std::mt19937;

double uniform(Rng* rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(*rng);
}

/// Symmetric positive definite, correlated, with standard deviations in [1e-3, 10] (each state's
/// own unit).
template <int Dim>
Eigen::Matrix<double, Dim, Dim> randomCovariance(Rng* rng) {
  Eigen::Matrix<double, Dim, Dim> a;
  Eigen::Matrix<double, Dim, 1> std_dev;
  for (int i = 0; i < Dim; ++i) {
    std_dev(i) = std::pow(10.0, uniform(rng, -3.0, 1.0));
    for (int j = 0; j < Dim; ++j) a(i, j) = uniform(rng, -1.0, 1.0);
  }
  const Eigen::Matrix<double, Dim, Dim> correlation =
      a * a.transpose() / Dim + 0.1 * Eigen::Matrix<double, Dim, Dim>::Identity();
  return std_dev.asDiagonal() * correlation * std_dev.asDiagonal();
}

/// max |a - b| / max |b|.
template <class Matrix>
double relativeError(const Matrix& a, const Matrix& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

/// max_ij |a_ij - b_ij| / sqrt(b_ii b_jj): each covariance entry against its own scale (the
/// states' standard deviations differ by decades, so the relative error of the whole matrix
/// would hide the small ones).
template <int Dim>
double scaledCovarianceError(const Eigen::Matrix<double, Dim, Dim>& a,
                             const Eigen::Matrix<double, Dim, Dim>& b) {
  const Eigen::Matrix<double, Dim, 1> std_dev = b.diagonal().cwiseSqrt();
  return ((a - b).cwiseAbs().array() / (std_dev * std_dev.transpose()).array()).maxCoeff();
}

/// The GPS offset's exact decay over dt (Estimator::decayGpsOffset): F's block and the state's.
double gpsOffsetDecay(const GpsOffsetParams& offset, double dt) {
  return offset.enabled ? std::exp(-dt / offset.time_constant_s) : 1.0;
}

/// Trial i's configuration: every combination of GPS offset, map anchor and thrust commands.
constexpr int kConfigurations = 8;
template <class Params>
Params configuration(int trial) {
  Params params;
  params.gps_offset.enabled = trial % 2 == 0;
  params.model.thrust_commands = (trial / 4) % 2 == 0;
  return params;
}
bool mapAnchored(int trial) {
  return (trial / 2) % 2 == 0;
}

// --- MB3D ---------------------------------------------------------------------------------------

/// Within a boat's envelope: with large roll and pitch rates the hull (inertia 5, 2, 190 kg m^2)
/// tumbles within seconds into the Euler angles' pitch singularity, where F and P blow up.
Mb3dFilter::StateVector randomMb3dState(Rng* rng) {
  Mb3dFilter::StateVector x;
  const double pi = M_PI;
  // north, east, down [m]; roll, pitch, yaw [rad]; u, v, w [m/s]; p, q, r [rad/s]; gyro bias
  // [rad/s]; environment force [N]; damping error [kg/s]; GPS and map offsets [m].
  const double lo[Mb3dFilter::kDim] = {-100, -100, -1,   -0.3,  -0.3,  -pi,   -3,  -1,  -0.3,
                                       -0.2, -0.2, -0.5, -0.02, -0.02, -0.02, -50, -50, -40,
                                       -500, -3,   -3,   -3,    -5,    -5,    -5};
  for (int i = 0; i < Mb3dFilter::kDim; ++i) x(i) = uniform(rng, lo[i], -lo[i]);
  return x;
}

/// Filter at stamp 0 with state x and covariance p (map anchored: its random walk is in Q).
void startMb3d(bool anchored, const Mb3dFilter::StateVector& x, const Mb3dFilter::Covariance& p,
               Mb3dFilter* filter) {
  if (anchored) filter->setMapOffsetPrior(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity());
  filter->initialize(0.0, x, p);
}

/// Q of one step of dt [s] from stamp 0: the step of a zero covariance.
Mb3dFilter::Covariance mb3dProcessNoise(const Mb3dParams& params, bool anchored,
                                        const Mb3dFilter::StateVector& x, double dt) {
  Mb3dFilter zero(params);
  startMb3d(anchored, x, Mb3dFilter::Covariance::Zero(), &zero);
  zero.predictTo(dt);
  return zero.covariance();
}

/// The previous, dense prediction step (no thrust: none was commanded).
void denseMb3dStep(const Mb3dParams& params, double dt, const Mb3dFilter::Covariance& q,
                   Mb3dFilter::StateVector* x, Mb3dFilter::Covariance* p) {
  using Covariance = Mb3dFilter::Covariance;
  Covariance f = Covariance::Identity() + dt * Mb3dFilter::derivativeJacobian(*x, params.model);
  *x += dt * Mb3dFilter::derivative(*x, Vector6d::Zero(), params.model);
  const double decay = gpsOffsetDecay(params.gps_offset, dt);
  x->segment<3>(Mb3dFilter::kGpsOffset) *= decay;
  f.block<3, 3>(Mb3dFilter::kGpsOffset, Mb3dFilter::kGpsOffset) =
      decay * Eigen::Matrix3d::Identity();
  (*x)(Mb3dFilter::kEuler + 2) = wrapAngle((*x)(Mb3dFilter::kEuler + 2));
  *p = f * *p * f.transpose() + q;
}

TEST(Mb3dPropagation, StructuredStepEqualsDenseProductOnRandomStates) {
  Rng rng(20);
  double worst = 0.0;
  for (int trial = 0; trial < kRandomTrials; ++trial) {
    const Mb3dParams params = configuration<Mb3dParams>(trial);
    Mb3dFilter::StateVector x = randomMb3dState(&rng);
    Mb3dFilter::Covariance p = randomCovariance<Mb3dFilter::kDim>(&rng);
    const double dt = uniform(&rng, 1e-4, params.model.integration_dt_s);  // one step
    Mb3dFilter filter(params);
    startMb3d(mapAnchored(trial), x, p, &filter);
    filter.predictTo(dt);
    denseMb3dStep(params, dt, mb3dProcessNoise(params, mapAnchored(trial), x, dt), &x, &p);
    const Mb3dFilter::Covariance& structured = filter.covariance();
    worst = std::max(worst, scaledCovarianceError(structured, p));
    ASSERT_LT(scaledCovarianceError(structured, p), kRelativeTolerance) << "trial " << trial;
    ASSERT_LT(relativeError(filter.x(), x), kRelativeTolerance) << "trial " << trial;
    ASSERT_EQ((structured - structured.transpose()).cwiseAbs().maxCoeff(), 0.0);
  }
  std::printf("[mb3d] worst scaled covariance difference of one step: %.2e\n", worst);
}

TEST(Mb3dPropagation, ManyStructuredStepsEqualTheDenseSteps) {
  Rng rng(21);
  for (int trial = 0; trial < kConfigurations; ++trial) {
    Mb3dParams params = configuration<Mb3dParams>(trial);
    const double dt = params.model.integration_dt_s = kExactStepS;
    Mb3dFilter::StateVector x = randomMb3dState(&rng);
    Mb3dFilter::Covariance p = randomCovariance<Mb3dFilter::kDim>(&rng);
    Mb3dFilter filter(params);
    startMb3d(mapAnchored(trial), x, p, &filter);
    const Mb3dFilter::Covariance q = mb3dProcessNoise(params, mapAnchored(trial), x, dt);
    for (int k = 1; k <= kStepsInARow; ++k) {
      filter.predictTo(k * dt);
      denseMb3dStep(params, dt, q, &x, &p);
    }
    // Still a boat (no tumbling): the comparison is of a meaningful, bounded covariance.
    ASSERT_LT(x.segment<2>(Mb3dFilter::kEuler).cwiseAbs().maxCoeff(), 1.0) << "trial " << trial;
    std::printf("[mb3d] %d steps, trial %d: scaled difference P %.2e, x %.2e\n", kStepsInARow,
                trial, scaledCovarianceError(filter.covariance(), p), relativeError(filter.x(), x));
    EXPECT_LT(scaledCovarianceError(filter.covariance(), p), kRelativeTolerance)
        << "trial " << trial;
    EXPECT_LT(relativeError(filter.x(), x), kRelativeTolerance) << "trial " << trial;
  }
}

// --- MBCF ---------------------------------------------------------------------------------------

MbcfFilter::StateVector randomMbcfState(Rng* rng) {
  MbcfFilter::StateVector y;
  // north, east, down [m]; u, v, w [m/s]; environment force [N]; damping error [kg/s]; GPS and
  // map offsets [m].
  const double lo[MbcfFilter::kDim] = {-100, -100, -1, -3, -1, -0.3, -50, -50,
                                       -40,  -500, -3, -3, -3, -5,   -5,  -5};
  for (int i = 0; i < MbcfFilter::kDim; ++i) y(i) = uniform(rng, lo[i], -lo[i]);
  return y;
}

/// Filter at stamp 0 with y and p, a random attitude and a random body rate (one IMU sample at
/// stamp 0 sets the rate and predicts nothing).
void startMbcf(bool anchored, const MbcfFilter::StateVector& y, const MbcfFilter::Covariance& p,
               const Eigen::Quaterniond& attitude, const Eigen::Vector3d& gyro_frd,
               MbcfFilter* filter) {
  if (anchored) filter->setMapOffsetPrior(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity());
  filter->initialize(0.0, attitude, Eigen::Vector3d::Zero(), y, p);
  ImuSample imu;
  imu.stamp = 0.0;
  imu.angular_velocity_frd = gyro_frd;
  imu.specific_force_frd = attitude.conjugate() * Eigen::Vector3d(0.0, 0.0, -9.81);
  filter->processImu(imu);
}

struct MbcfCase {
  MbcfParams params;
  bool anchored;
  Eigen::Quaterniond attitude;
  Eigen::Vector3d gyro_frd;
};

MbcfCase randomMbcfCase(int trial, Rng* rng) {
  MbcfCase c;
  c.params = configuration<MbcfParams>(trial);
  c.anchored = mapAnchored(trial);
  c.attitude = Eigen::Quaterniond(rotationFromEuler(
      uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5), uniform(rng, -M_PI, M_PI)));
  c.gyro_frd =
      Eigen::Vector3d(uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5), uniform(rng, -1.0, 1.0));
  return c;
}

MbcfFilter::Covariance mbcfProcessNoise(const MbcfCase& c, const MbcfFilter::StateVector& y,
                                        double dt) {
  MbcfFilter zero(c.params);
  startMbcf(c.anchored, y, MbcfFilter::Covariance::Zero(), c.attitude, c.gyro_frd, &zero);
  zero.predictTo(dt);
  return zero.covariance();
}

/// The previous, dense prediction step with the filter's attitude and rate (held over the step).
void denseMbcfStep(const MbcfFilter& filter, const MbcfParams& params, double dt,
                   const MbcfFilter::Covariance& q, MbcfFilter::StateVector* y,
                   MbcfFilter::Covariance* p) {
  using Covariance = MbcfFilter::Covariance;
  const Eigen::Matrix3d r_ned_frd = filter.attitude().toRotationMatrix();
  const Eigen::Vector3d omega_frd = filter.state().angular_velocity_frd;
  Covariance f = Covariance::Identity() +
                 dt * MbcfFilter::derivativeJacobian(*y, r_ned_frd, omega_frd, params.model);
  *y +=
      dt * MbcfFilter::derivative(*y, r_ned_frd, omega_frd, Eigen::Vector3d::Zero(), params.model);
  const double decay = gpsOffsetDecay(params.gps_offset, dt);
  y->segment<3>(MbcfFilter::kGpsOffset) *= decay;
  f.block<3, 3>(MbcfFilter::kGpsOffset, MbcfFilter::kGpsOffset) =
      decay * Eigen::Matrix3d::Identity();
  *p = f * *p * f.transpose() + q;
}

TEST(MbcfPropagation, StructuredStepEqualsDenseProductOnRandomStates) {
  Rng rng(22);
  double worst = 0.0;
  for (int trial = 0; trial < kRandomTrials; ++trial) {
    const MbcfCase c = randomMbcfCase(trial, &rng);
    MbcfFilter::StateVector y = randomMbcfState(&rng);
    MbcfFilter::Covariance p = randomCovariance<MbcfFilter::kDim>(&rng);
    const double dt = uniform(&rng, 1e-4, c.params.model.integration_dt_s);  // one step
    const MbcfFilter::Covariance q = mbcfProcessNoise(c, y, dt);
    MbcfFilter filter(c.params);
    startMbcf(c.anchored, y, p, c.attitude, c.gyro_frd, &filter);
    denseMbcfStep(filter, c.params, dt, q, &y, &p);
    filter.predictTo(dt);
    const MbcfFilter::Covariance& structured = filter.covariance();
    worst = std::max(worst, scaledCovarianceError(structured, p));
    ASSERT_LT(scaledCovarianceError(structured, p), kRelativeTolerance) << "trial " << trial;
    ASSERT_LT(relativeError(filter.y(), y), kRelativeTolerance) << "trial " << trial;
    ASSERT_EQ((structured - structured.transpose()).cwiseAbs().maxCoeff(), 0.0);
  }
  std::printf("[mbcf] worst scaled covariance difference of one step: %.2e\n", worst);
}

TEST(MbcfPropagation, ManyStructuredStepsEqualTheDenseSteps) {
  Rng rng(23);
  for (int trial = 0; trial < kConfigurations; ++trial) {
    MbcfCase c = randomMbcfCase(trial, &rng);
    const double dt = c.params.model.integration_dt_s = kExactStepS;
    MbcfFilter::StateVector y = randomMbcfState(&rng);
    MbcfFilter::Covariance p = randomCovariance<MbcfFilter::kDim>(&rng);
    const MbcfFilter::Covariance q = mbcfProcessNoise(c, y, dt);
    MbcfFilter filter(c.params);
    startMbcf(c.anchored, y, p, c.attitude, c.gyro_frd, &filter);
    for (int k = 1; k <= kStepsInARow; ++k) {
      denseMbcfStep(filter, c.params, dt, q, &y, &p);
      filter.predictTo(k * dt);
    }
    std::printf("[mbcf] %d steps, trial %d: scaled difference P %.2e, y %.2e\n", kStepsInARow,
                trial, scaledCovarianceError(filter.covariance(), p), relativeError(filter.y(), y));
    EXPECT_LT(scaledCovarianceError(filter.covariance(), p), kRelativeTolerance)
        << "trial " << trial;
    EXPECT_LT(relativeError(filter.y(), y), kRelativeTolerance) << "trial " << trial;
  }
}

}  // namespace
}  // namespace asv_estimation
