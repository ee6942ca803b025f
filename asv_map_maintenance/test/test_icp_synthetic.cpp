// Analytic ICP cases on ray-cast synthetic scenes with a known rigid transform.
#include "asv_map_maintenance/icp_registration.h"
#include "test_scenes.h"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include <cmath>

using namespace asv_map_maintenance;

namespace {

MapMaintenanceParams defaults() {
  MapMaintenanceParams p;  // struct defaults (as config/map_maintenance.yaml but the 1 m bound)
  return p;
}

// A map built from two sweeps of the scene (from two origins), as the mapper would.
PointMap buildMap(const asv_test::Scene& scene, const MapMaintenanceParams& p) {
  PointMap map(p.map, p.map_filters);
  asv_test::ScanPattern pattern;
  pattern.range_noise_m = 0.005f;
  for (const Eigen::Vector3f& origin :
       {Eigen::Vector3f(0.f, 0.f, 1.5f), Eigen::Vector3f(2.f, -1.f, 1.5f)}) {
    const Sweep s = asv_test::castSweep(scene, origin, origin, pattern, 0.0);
    map.addPoints(s.points, 0.0, 0.5);
    map.rebuildIndex();
  }
  return map;
}

Eigen::Isometry3d makeTransform(double yaw, double pitch, double roll, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = t;
  return T;
}

}  // namespace

TEST(IcpSynthetic, RecoversKnownTransformOnHarbourScene) {
  const MapMaintenanceParams p = defaults();
  const PointMap map = buildMap(asv_test::harbourScene(), p);
  asv_test::ScanPattern pattern;
  pattern.range_noise_m = 0.005f;
  pattern.seed = 99;
  pattern.azimuth_step_rad = 0.0123f;  // other samples than the map's
  // The boat moved 1 m during the sweep (per-point origins); the sweep is in the map frame but
  // displaced by the estimator's error T_err^-1, which ICP must find as T_err.
  Sweep sweep = asv_test::castSweep(asv_test::harbourScene(), {1.f, 1.f, 1.5f}, {2.f, 1.f, 1.5f},
                                    pattern, 10.0);
  const Eigen::Isometry3d truth = makeTransform(0.05, 0.01, -0.015, {0.4, -0.3, 0.1});
  asv_map_maintenance::transformSweep(truth.inverse(), &sweep);
  IcpRegistration icp(p.reading_filters, p.icp);
  const RegistrationResult r =
      icp.registerPoints(sweep.points, map, Eigen::Isometry3d::Identity(), {1.5, 1.0, 1.5});
  const double trans_err = (r.transform.translation() - truth.translation()).norm();
  const double rot_err =
      Eigen::AngleAxisd(r.transform.linear() * truth.linear().transpose()).angle();
  std::printf(
      "[harbour] accepted=%d it=%d overlap=%.3f rms=%.4f m min_eig=%.4f: error %.4f m, "
      "%.5f rad; sigma_x %.4f m sigma_yaw %.5f rad\n",
      r.accepted, r.iterations, r.overlap_ratio, r.residual_rms_m, r.min_eigenvalue, trans_err,
      rot_err, std::sqrt(r.covariance(0, 0)), std::sqrt(r.covariance(5, 5)));
  ASSERT_TRUE(r.accepted) << r.reason;
  EXPECT_LT(trans_err, 0.01);
  EXPECT_LT(rot_err, 0.001);
  // The covariance is positive definite, small, and consistent with the actual error.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(r.covariance);
  EXPECT_GT(eig.eigenvalues()(0), 0.0);
  EXPECT_LT(std::sqrt(r.covariance(0, 0)), 0.01);
}

TEST(IcpSynthetic, SingleWallCorrectsAlongItsNormalAndKeepsThePriorAlongIt) {
  // One plane (x = 8) constrains its normal translation and the two tilts; along the wall and
  // about its normal the geometry says nothing, so the prior is kept there with its covariance.
  const MapMaintenanceParams p = defaults();
  const PointMap map = buildMap(asv_test::singleWallScene(), p);
  asv_test::ScanPattern pattern;
  pattern.seed = 5;
  pattern.azimuth_step_rad = 0.0123f;
  Sweep sweep = asv_test::castSweep(asv_test::singleWallScene(), {0.f, 1.f, 1.5f}, {0.f, 1.f, 1.5f},
                                    pattern, 1.0);
  const Eigen::Isometry3d prior_error = makeTransform(0.0, 0.0, 0.0, {0.2, 0.5, 0.0});
  asv_map_maintenance::transformSweep(prior_error, &sweep);
  IcpRegistration icp(p.reading_filters, p.icp);
  const RegistrationResult r =
      icp.registerPoints(sweep.points, map, Eigen::Isometry3d::Identity(), Eigen::Vector3d::Zero());
  std::printf("[single wall] accepted=%d reason='%s' constrained=%d t=(%.4f %.4f %.4f)\n",
              r.accepted, r.reason.c_str(), r.constrained_directions, r.transform.translation().x(),
              r.transform.translation().y(), r.transform.translation().z());
  ASSERT_TRUE(r.accepted) << r.reason;
  EXPECT_EQ(r.constrained_directions, 3);
  EXPECT_NEAR(r.transform.translation().x(), -0.2, 0.01);  // the normal: corrected
  EXPECT_NEAR(r.transform.translation().y(), 0.0, 0.01);   // along the wall: the prior
  EXPECT_NEAR(r.transform.translation().z(), 0.0, 0.01);
  // The posterior knows the normal well and the in-plane translations as the prior does
  // (boundsPrior: the 1 m bound as one sigma).
  EXPECT_LT(std::sqrt(r.posterior_covariance(0, 0)), 0.05);
  EXPECT_NEAR(std::sqrt(r.posterior_covariance(1, 1)), 1.0, 0.05);
  EXPECT_NEAR(std::sqrt(r.posterior_covariance(2, 2)), 1.0, 0.05);
}

TEST(IcpSynthetic, NoConstrainedDirectionIsRejectedAsDegenerate) {
  const MapMaintenanceParams p = defaults();
  const PointMap map = buildMap(asv_test::singleWallScene(), p);
  asv_test::ScanPattern pattern;
  pattern.seed = 5;
  pattern.azimuth_step_rad = 0.0123f;
  const Sweep sweep = asv_test::castSweep(asv_test::singleWallScene(), {0.f, 1.f, 1.5f},
                                          {0.f, 1.f, 1.5f}, pattern, 1.0);
  MapMaintenanceParams strict = p;
  strict.icp.min_hessian_eigenvalue = 2.0;  // above every eigenvalue (at most 1 per pair)
  IcpRegistration icp(strict.reading_filters, strict.icp);
  const RegistrationResult r =
      icp.registerPoints(sweep.points, map, Eigen::Isometry3d::Identity(), Eigen::Vector3d::Zero());
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("degenerate geometry: no direction constrained"), std::string::npos)
      << r.reason;
  EXPECT_TRUE(r.transform.isApprox(Eigen::Isometry3d::Identity()));  // prior kept
}

// The harbour sweep displaced by 0.4 m: ICP finds it; whether it is right depends on the prior.
RegistrationResult registerWithPrior(double prior_sigma_m, Eigen::Isometry3d* truth) {
  const MapMaintenanceParams p = defaults();
  const PointMap map = buildMap(asv_test::harbourScene(), p);
  asv_test::ScanPattern pattern;
  pattern.range_noise_m = 0.005f;
  pattern.seed = 21;
  pattern.azimuth_step_rad = 0.0123f;
  Sweep sweep = asv_test::castSweep(asv_test::harbourScene(), {1.f, 1.f, 1.5f}, {1.f, 1.f, 1.5f},
                                    pattern, 1.0);
  *truth = makeTransform(0.0, 0.0, 0.0, {0.4, 0.0, 0.0});
  asv_map_maintenance::transformSweep(truth->inverse(), &sweep);
  IcpRegistration icp(p.reading_filters, p.icp);
  RegistrationPrior prior;
  prior.covariance.setZero();
  prior.covariance.diagonal() << Eigen::Vector3d::Constant(prior_sigma_m * prior_sigma_m),
      Eigen::Vector3d::Constant(0.01 * 0.01);
  return icp.registerPoints(sweep.points, map, Eigen::Isometry3d::Identity(), prior,
                            {1.f, 1.f, 1.5f});
}

TEST(IcpSynthetic, SolutionFarOutsideThePriorIsRefusedAsInconsistent) {
  Eigen::Isometry3d truth;
  // The prior claims 5 cm; the sweep says 0.4 m (8 sigma): an alias or a false lock.
  const RegistrationResult r = registerWithPrior(0.05, &truth);
  std::printf("[tight prior] accepted=%d reason='%s' m2=%.1f gate=%.1f\n", r.accepted,
              r.reason.c_str(), r.prior_mahalanobis_sq, r.prior_gate);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("inconsistent with the prior"), std::string::npos) << r.reason;
  EXPECT_NEAR(r.solution.translation().x(), 0.4, 0.01);  // ICP itself found it
  EXPECT_TRUE(r.transform.isApprox(Eigen::Isometry3d::Identity()));
}

TEST(IcpSynthetic, ConsistentSolutionIsFusedWithThePrior) {
  Eigen::Isometry3d truth;
  const RegistrationResult r = registerWithPrior(0.5, &truth);
  ASSERT_TRUE(r.accepted) << r.reason;
  EXPECT_LT(r.prior_mahalanobis_sq, r.prior_gate);
  EXPECT_EQ(r.constrained_directions, 6);
  // The harbour pins every direction far better than 0.5 m: the fused transform is ICP's.
  EXPECT_LT((r.transform.translation() - truth.translation()).norm(), 0.01);
  EXPECT_LT(std::sqrt(r.posterior_covariance(0, 0)), 0.05);
}

TEST(IcpSynthetic, TooLittleOverlapIsRejected) {
  const MapMaintenanceParams p = defaults();
  // The map only knows the boathouse; the sweep sees the whole harbour (mostly unknown).
  asv_test::Scene boathouse_only;
  boathouse_only.has_ground = false;
  boathouse_only.boxes.push_back(asv_test::harbourScene().boxes[0]);
  const PointMap map = buildMap(boathouse_only, p);
  asv_test::ScanPattern pattern;
  pattern.seed = 11;
  Sweep sweep = asv_test::castSweep(asv_test::harbourScene(), {-3.f, -3.f, 1.5f},
                                    {-3.f, -3.f, 1.5f}, pattern, 1.0);
  IcpRegistration icp(p.reading_filters, p.icp);
  const RegistrationResult r =
      icp.registerPoints(sweep.points, map, Eigen::Isometry3d::Identity(), Eigen::Vector3d::Zero());
  std::printf("[little overlap] accepted=%d reason='%s' overlap=%.3f\n", r.accepted,
              r.reason.c_str(), r.overlap_ratio);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("overlap"), std::string::npos) << r.reason;
  EXPECT_LT(r.overlap_ratio, p.icp.min_overlap_ratio);
}

TEST(IcpSynthetic, CorrectionBeyondBoundIsRejected) {
  MapMaintenanceParams p = defaults();
  p.icp.max_translation_correction_m = 0.2;  // the true error below is 0.5 m
  const PointMap map = buildMap(asv_test::harbourScene(), p);
  asv_test::ScanPattern pattern;
  pattern.seed = 13;
  pattern.azimuth_step_rad = 0.0123f;
  Sweep sweep = asv_test::castSweep(asv_test::harbourScene(), {1.f, 1.f, 1.5f}, {1.f, 1.f, 1.5f},
                                    pattern, 1.0);
  asv_map_maintenance::transformSweep(makeTransform(0.0, 0.0, 0.0, {0.5, 0.0, 0.0}), &sweep);
  IcpRegistration icp(p.reading_filters, p.icp);
  const RegistrationResult r =
      icp.registerPoints(sweep.points, map, Eigen::Isometry3d::Identity(), Eigen::Vector3d::Zero());
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("exceeds the bound"), std::string::npos) << r.reason;
  // ICP itself found the 0.5 m error.
  EXPECT_NEAR(r.solution.translation().x(), -0.5, 0.01);
}

TEST(IcpSynthetic, BadInputIsRejectedNotCrashing) {
  const MapMaintenanceParams p = defaults();
  IcpRegistration icp(p.reading_filters, p.icp);
  PointMap empty_map(p.map, p.map_filters);
  std::vector<Eigen::Vector3f> pts(200, Eigen::Vector3f(1.f, 2.f, 3.f));
  for (std::size_t i = 0; i < pts.size(); ++i) pts[i].x() += 0.5f * static_cast<float>(i);
  auto r =
      icp.registerPoints(pts, empty_map, Eigen::Isometry3d::Identity(), Eigen::Vector3d::Zero());
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("no indexed points"), std::string::npos);
  r = icp.registerPoints({}, empty_map, Eigen::Isometry3d::Identity(), Eigen::Vector3d::Zero());
  EXPECT_FALSE(r.accepted);
  pts[3].y() = NAN;
  r = icp.registerPoints(pts, empty_map, Eigen::Isometry3d::Identity(), Eigen::Vector3d::Zero(),
                         false);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("non-finite"), std::string::npos);
}
