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

TEST(IcpSynthetic, SingleWallIsRejectedAsDegenerate) {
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
  std::printf("[single wall] accepted=%d reason='%s' min_eig=%.2e\n", r.accepted, r.reason.c_str(),
              r.min_eigenvalue);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("degenerate"), std::string::npos) << r.reason;
  EXPECT_TRUE(r.transform.isApprox(Eigen::Isometry3d::Identity()));  // prior kept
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
