// The whole per-sweep chain: map from the first sweep, later sweeps assembled with a wrong prior
// are corrected to the simulated truth, bad stamps/points are refused or counted, modes behave.
#include "asv_map_maintenance/map_maintainer.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace asv_map_maintenance;

namespace {
Eigen::Isometry3d pose(double yaw, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = t;
  return T;
}
// A sweep taken at base pose `truth` but assembled with the estimator's `prior`: the points in
// map are prior * truth^-1 * (true points).
Sweep assembledSweep(const Eigen::Isometry3d& truth, const Eigen::Isometry3d& prior, double stamp,
                     unsigned seed) {
  asv_test::ScanPattern pattern;
  pattern.seed = seed;
  pattern.azimuth_step_rad = 0.0111f;
  pattern.range_noise_m = 0.005f;
  const Eigen::Vector3f o = (truth * Eigen::Vector3d(0, 0, 1.5)).cast<float>();
  Sweep s = asv_test::castSweep(asv_test::harbourScene(), o, o, pattern, stamp);
  asv_test::transformSweep(prior * truth.inverse(), &s);
  return s;
}
}  // namespace

TEST(MapMaintainer, CorrectsAWrongPriorToTheTruth) {
  MapMaintenanceParams p;
  MapMaintainer mm(p);
  const Eigen::Isometry3d truth0 = pose(0.0, {0, 0, 0});
  SweepOutcome out = mm.processSweep(assembledSweep(truth0, truth0, 1.0, 1), truth0);
  ASSERT_TRUE(out.processed) << out.error;
  EXPECT_TRUE(out.map_initialised);
  EXPECT_EQ(mm.map().metadata().sessions_seen, 1u);
  const std::size_t initial_size = mm.map().size();

  for (int k = 1; k <= 3; ++k) {
    const Eigen::Isometry3d truth = pose(0.1 * k, {1.0 * k, 0.5 * k, 0});
    // Estimator error: 0.3 m and 1.7 deg, as a drifting GPS/compass would give.
    const Eigen::Isometry3d prior = pose(0.1 * k + 0.03, {1.0 * k + 0.3, 0.5 * k - 0.2, 0});
    out = mm.processSweep(assembledSweep(truth, prior, 1.0 + k, 10 + k), prior);
    ASSERT_TRUE(out.processed) << out.error;
    ASSERT_TRUE(out.registration.accepted) << out.registration.reason;
    const double err_m = (out.corrected_pose.translation() - truth.translation()).norm();
    const double err_rad =
        Eigen::AngleAxisd(out.corrected_pose.linear() * truth.linear().transpose()).angle();
    std::printf("[maintainer] sweep %d: corrected pose error %.4f m %.5f rad, added %zu points\n",
                k, err_m, err_rad, out.added.added);
    EXPECT_LT(err_m, 0.02);
    EXPECT_LT(err_rad, 0.002);
  }
  EXPECT_GT(mm.map().size(), initial_size);  // new viewpoints added structure
  EXPECT_LE(mm.map().size(), p.map.max_points);

  // Localization mode: the map does not change.
  mm.setMode(Mode::kLocalization);
  const std::size_t size_before = mm.map().size();
  const std::vector<float> p_before = mm.map().pDynamic();
  const Eigen::Isometry3d truth = pose(0.5, {4.0, 2.5, 0});
  out = mm.processSweep(assembledSweep(truth, truth, 10.0, 50), truth);
  ASSERT_TRUE(out.registration.accepted) << out.registration.reason;
  EXPECT_EQ(mm.map().size(), size_before);
  EXPECT_EQ(mm.map().pDynamic(), p_before);
}

TEST(MapMaintainer, BadStampsAndPointsAreRefusedOrCounted) {
  MapMaintenanceParams p;
  MapMaintainer mm(p);
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  Sweep s = assembledSweep(I, I, 5.0, 1);
  s.points[0].x() = NAN;
  s.origins[1].y() = INFINITY;
  s.points[2] = s.origins[2];  // range 0: below min_range_m
  SweepOutcome out = mm.processSweep(s, I);
  ASSERT_TRUE(out.processed);
  EXPECT_EQ(out.rejected_points.non_finite, 2u);
  EXPECT_EQ(out.rejected_points.out_of_range, 1u);
  out = mm.processSweep(assembledSweep(I, I, 5.0, 2), I);
  EXPECT_FALSE(out.processed);
  EXPECT_NE(out.error.find("duplicate"), std::string::npos);
  out = mm.processSweep(assembledSweep(I, I, 4.0, 3), I);
  EXPECT_FALSE(out.processed);
  EXPECT_NE(out.error.find("older"), std::string::npos);
  Sweep empty;
  empty.stamp_s = 6.0;
  EXPECT_FALSE(mm.processSweep(empty, I).processed);
  Sweep malformed = assembledSweep(I, I, 7.0, 4);
  malformed.origins.pop_back();
  out = mm.processSweep(malformed, I);
  EXPECT_FALSE(out.processed);
  EXPECT_NE(out.error.find("origins"), std::string::npos);
  Eigen::Isometry3d nan_prior = I;
  nan_prior.translation().x() = NAN;
  EXPECT_FALSE(mm.processSweep(assembledSweep(I, I, 8.0, 5), nan_prior).processed);
  EXPECT_EQ(mm.counters().refused_sweeps, 5u);

  // reset empties the map; localization on an empty map is refused.
  mm.reset();
  EXPECT_TRUE(mm.map().empty());
  mm.setMode(Mode::kLocalization);
  EXPECT_FALSE(mm.processSweep(assembledSweep(I, I, 9.0, 6), I).processed);
  Mode m;
  EXPECT_TRUE(parseMode("mapping", &m));
  EXPECT_EQ(m, Mode::kMapping);
  EXPECT_FALSE(parseMode("Mapping ", &m));
}

TEST(MapMaintainer, CorrectPoseSeedsTheNextRegistration) {
  MapMaintenanceParams p;
  MapMaintainer mm(p);
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  ASSERT_TRUE(mm.processSweep(assembledSweep(I, I, 1.0, 1), I).processed);
  // The estimator is now off by 2 m (beyond the 1 m bound): ICP alone must reject it...
  const Eigen::Isometry3d truth = pose(0.0, {1.0, 0.0, 0.0});
  const Eigen::Isometry3d prior = pose(0.0, {3.0, 0.0, 0.0});
  SweepOutcome out = mm.processSweep(assembledSweep(truth, prior, 2.0, 2), prior);
  EXPECT_FALSE(out.registration.accepted);
  EXPECT_TRUE(out.corrected_pose.isApprox(prior));  // prior kept
  // ...until an operator tells where the boat is (to 0.3 m).
  mm.correctPose(pose(0.0, {1.3, 0.0, 0.0}), prior);
  out = mm.processSweep(assembledSweep(truth, prior, 3.0, 3), prior);
  ASSERT_TRUE(out.registration.accepted) << out.registration.reason;
  EXPECT_LT((out.corrected_pose.translation() - truth.translation()).norm(), 0.02);
}

TEST(PointMap, SearchStructureKeptUntilEnoughChangeAndSizeBounded) {
  MapMaintenanceParams p;
  p.map.max_points = 3000;
  p.map.rebuild_fraction = 0.1;
  PointMap map(p.map, p.map_filters);
  std::vector<Eigen::Vector3f> grid;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 50; ++j) grid.emplace_back(0.2f * i, 0.2f * j, 0.f);  // 2000 points
  EXPECT_EQ(map.addPoints(grid, 1.0, 0.5).added, 2000u);
  map.rebuildIndex();
  ASSERT_EQ(map.indexedCount(), 2000u);
  // Points closer than new_point_distance (0.1 m) to the map are not added.
  std::vector<Eigen::Vector3f> near = grid;
  for (auto& q : near) q.z() += 0.05f;
  EXPECT_EQ(map.addPoints(near, 2.0, 0.5).added, 0u);
  // 100 new points (5 %): pending, tree kept; a duplicate of a pending point is refused.
  std::vector<Eigen::Vector3f> wall;
  for (int i = 0; i < 100; ++i) wall.emplace_back(0.2f * i, -1.f, 1.f);
  EXPECT_EQ(map.addPoints(wall, 3.0, 0.5).added, 100u);
  EXPECT_EQ(map.addPoints({wall[0] + Eigen::Vector3f(0.01f, 0.f, 0.f)}, 3.5, 0.5).added, 0u);
  EXPECT_FALSE(map.rebuildIndexIfStale());
  EXPECT_EQ(map.indexedCount(), 2000u);
  EXPECT_EQ(map.indicesWithin(wall[5], 0.05).size(), 1u);  // pending points are still found
  // 200 more (15 % in total): rebuilt, normals computed for the new points.
  std::vector<Eigen::Vector3f> more;
  for (int i = 0; i < 200; ++i) more.emplace_back(0.2f * (i % 50), -2.f - 0.2f * (i / 50), 2.f);
  EXPECT_EQ(map.addPoints(more, 4.0, 0.5).added, 200u);
  EXPECT_TRUE(map.rebuildIndexIfStale());
  EXPECT_EQ(map.indexedCount(), 2300u);
  EXPECT_NEAR(std::fabs(map.normals()[2100].z()), 1.f, 1e-3f);  // on the z = 2 patch
  // The size bound: the rest is refused and counted.
  std::vector<Eigen::Vector3f> far;
  for (int i = 0; i < 1000; ++i) far.emplace_back(100.f + 0.5f * i, 0.f, 0.f);
  const AddPointsResult r = map.addPoints(far, 5.0, 0.5);
  EXPECT_EQ(r.added, 700u);
  EXPECT_EQ(r.map_full, 300u);
  EXPECT_EQ(map.size(), 3000u);
  std::vector<Eigen::Vector3f> bad = {Eigen::Vector3f(NAN, 0.f, 0.f)};
  EXPECT_THROW(map.addPoints(bad, 6.0, 0.5), std::invalid_argument);
}
