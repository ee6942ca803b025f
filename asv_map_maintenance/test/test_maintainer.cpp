// The whole per-sweep chain: map from the first sweep, later sweeps assembled with a wrong prior
// are corrected to the simulated truth, bad stamps/points are refused or counted, modes behave.
#include "asv_map_maintenance/map_maintainer.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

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
  asv_map_maintenance::transformSweep(prior * truth.inverse(), &s);
  return s;
}
// An earlier session's map: three sweeps at the truth along the harbour, saved to `path`.
::testing::AssertionResult saveEarlierSessionMap(const MapMaintenanceParams& p,
                                                 const std::string& path) {
  MapMaintainer first(p);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Isometry3d truth = pose(0.05 * k, {1.0 * k, 0.5 * k, 0});
    const SweepOutcome out = first.processSweep(assembledSweep(truth, truth, 1.0 + k, k), truth);
    if (!out.processed) return ::testing::AssertionFailure() << "sweep " << k << ": " << out.error;
  }
  first.saveMap(path);
  return ::testing::AssertionSuccess();
}
}  // namespace

TEST(MapMaintainer, CorrectsAWrongPriorToTheTruth) {
  MapMaintenanceParams p;
  // This pose source jumps by 0.3 m and 1.7 deg within a second: its error model says so (the
  // shipped one, measured on the project's estimators, would refuse the jump as inconsistent).
  p.pose_graph.source.walk_translation_m_per_sqrt_s = 0.5;
  p.pose_graph.source.walk_rotation_rad_per_sqrt_s = 0.05;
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
  // A pose whose rotation came from a quaternion of norm sqrt(2) is refused; the correction stays.
  Eigen::Isometry3d stretched = pose(0.0, {1.3, 0.0, 0.0});
  stretched.linear() = Eigen::Quaterniond(1.0, 1.0, 0.0, 0.0).toRotationMatrix();
  EXPECT_THROW(mm.correctPose(stretched, prior), std::invalid_argument);
  EXPECT_TRUE(mm.correction().isApprox(I));
  // ...until an operator tells where the boat is (to 0.3 m).
  mm.correctPose(pose(0.0, {1.3, 0.0, 0.0}), prior);
  out = mm.processSweep(assembledSweep(truth, prior, 3.0, 3), prior);
  ASSERT_TRUE(out.registration.accepted) << out.registration.reason;
  EXPECT_LT((out.corrected_pose.translation() - truth.translation()).norm(), 0.02);
}

// A boat moored with open water behind it leaves between two sessions. Water returns nothing, so
// the reference rule never sees its old points through (no reading behind them) and they keep
// the prior; the rays without return (dynamic.use_no_return_rays) see them through. The rays
// never enter the map and leave the static structure static.
TEST(MapMaintainer, RaysWithoutReturnSeeThroughABoatThatLeftOpenWater) {
  asv_test::Scene harbour = asv_test::harbourScene();
  harbour.has_ground = false;  // water
  asv_test::Scene with_boat = harbour;
  const asv_test::Box boat{{0.f, 12.f, 0.f}, {2.f, 15.f, 1.2f}};  // nothing behind it to the north
  with_boat.boxes.push_back(boat);
  asv_test::ScanPattern pattern;
  pattern.azimuth_step_rad = 0.0107f;
  pattern.keep_misses = true;
  const auto sweepFrom = [&](const asv_test::Scene& scene, const Eigen::Vector3f& o, double stamp,
                             unsigned seed) {
    pattern.seed = seed;
    return asv_test::castSweep(scene, o, o + Eigen::Vector3f(0.3f, 0.f, 0.f), pattern, stamp);
  };
  const auto run = [&](bool use_rays, std::size_t* boat_points, std::size_t* boat_dynamic,
                       std::size_t* wall_points, std::size_t* wall_static) {
    MapMaintenanceParams p;
    p.dynamic.use_no_return_rays = use_rays;
    MapMaintainer mm(p);
    const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
    for (int k = 0; k < 3; ++k) {  // session 1: the boat is there
      const SweepOutcome out = mm.processSweep(
          sweepFrom(with_boat, Eigen::Vector3f(-1.f + k, 4.f, 1.5f), 1.0 + k, k), identity);
      EXPECT_TRUE(out.processed) << out.error;
    }
    for (int k = 0; k < 6; ++k) {  // session 2, months later: gone
      const SweepOutcome out = mm.processSweep(
          sweepFrom(harbour, Eigen::Vector3f(-1.f + 0.5f * k, 4.5f, 1.5f), 1e7 + k, 100 + k),
          identity);
      EXPECT_TRUE(out.processed) << out.error;
      EXPECT_TRUE(out.registration.accepted) << out.registration.reason;
      EXPECT_EQ(out.no_return_rays > 0, use_rays);
    }
    const PointMap& map = mm.map();
    *boat_points = *boat_dynamic = *wall_points = *wall_static = 0;
    for (std::size_t i = 0; i < map.size(); ++i) {
      const Eigen::Vector3f& q = map.positions()[i];
      const bool on_boat = (q.array() >= boat.min.array() - 0.05f).all() &&
                           (q.array() <= boat.max.array() + 0.05f).all();
      if (on_boat) {
        ++*boat_points;
        *boat_dynamic += map.pDynamic()[i] >= 0.5f ? 1 : 0;
      } else if (std::fabs(q.x() - 6.f) < 0.05f && q.z() > 0.1f) {
        ++*wall_points;  // the boathouse's near wall, seen in both sessions
        *wall_static += map.pDynamic()[i] < 0.5f ? 1 : 0;
      }
    }
    return map.size();
  };
  std::size_t boat_points = 0, boat_dynamic = 0, wall = 0, wall_static = 0;
  const std::size_t size_with = run(true, &boat_points, &boat_dynamic, &wall, &wall_static);
  std::size_t ref_boat = 0, ref_dynamic = 0, ref_wall = 0, ref_static = 0;
  const std::size_t size_without = run(false, &ref_boat, &ref_dynamic, &ref_wall, &ref_static);
  std::printf(
      "[no return] boat points %zu: dynamic %zu with the rays, %zu without; wall %zu: static %zu "
      "with, %zu without; map %zu / %zu points\n",
      boat_points, boat_dynamic, ref_dynamic, wall, wall_static, ref_static, size_with,
      size_without);
  ASSERT_GT(boat_points, 100u);
  EXPECT_GE(static_cast<double>(boat_dynamic) / boat_points, 0.9);
  // Without the rays only the few boat points with the boathouse behind them are seen through.
  EXPECT_LE(static_cast<double>(ref_dynamic) / ref_boat, 0.2);
  ASSERT_GT(wall, 100u);
  EXPECT_GE(static_cast<double>(wall_static) / wall, 0.95);
  // The rays end beyond it; only a ray passing its silhouette can be a point's nearest reading.
  EXPECT_GE(wall_static, ref_static * 99 / 100);
  EXPECT_EQ(size_with, size_without);  // the rays are never map points
}

TEST(MapMaintainer, RaysWithoutReturnAreSanitisedAndCheckedForSize) {
  Sweep s;
  s.points = {Eigen::Vector3f(5.f, 0.f, 0.f)};
  s.origins = {Eigen::Vector3f::Zero()};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  s.no_return_ends = {Eigen::Vector3f(30.f, 0.f, 0.f), Eigen::Vector3f(nan, 0.f, 0.f),
                      Eigen::Vector3f(0.f, 30.f, 0.f)};
  s.no_return_origins = {Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero(),
                         Eigen::Vector3f(0.f, nan, 0.f)};
  const SweepRejections r = sanitizeSweep(&s, 0.1, 80.0);
  EXPECT_EQ(r.no_return_non_finite, 2u);
  ASSERT_EQ(s.no_return_ends.size(), 1u);
  EXPECT_EQ(s.no_return_ends[0], Eigen::Vector3f(30.f, 0.f, 0.f));
  EXPECT_EQ(s.no_return_origins.size(), 1u);
  s.no_return_origins.clear();
  EXPECT_THROW(sanitizeSweep(&s, 0.1, 80.0), std::invalid_argument);
}

// A session months later: its GPS offsets are not the map's, so its prior is 4.3 m off, beyond
// ICP's 2 m correspondence distance and bound. The search over shifted priors finds the place;
// after that the correction carries the offset and the next sweep registers directly.
TEST(MapMaintainer, RelocalizesASessionWhosePriorIsMetresOff) {
  MapMaintenanceParams p;
  const std::string path = ::testing::TempDir() + "asv_relocalization_map.pcd";
  ASSERT_TRUE(saveEarlierSessionMap(p, path));
  const Eigen::Vector3d offset(3.7, -2.2, 0.1);  // [m] this session's GPS offset against the map
  for (const bool enabled : {true, false}) {
    MapMaintenanceParams q = p;
    q.relocalization.enabled = enabled;
    MapMaintainer mm(q);
    mm.loadMap(path);
    EXPECT_TRUE(mm.relocalizing());
    const Eigen::Isometry3d truth = pose(0.1, {1.5, 0.8, 0});
    const Eigen::Isometry3d prior = pose(0.1, truth.translation() + offset);
    const SweepOutcome out = mm.processSweep(assembledSweep(truth, prior, 1e7, 50), prior);
    ASSERT_TRUE(out.processed) << out.error;
    const double err_m = (out.corrected_pose.translation() - truth.translation()).norm();
    std::printf("[relocalization %s] accepted %d, relocalized %d, pose error %.3f m; %s\n",
                enabled ? "on" : "off", out.registration.accepted, out.relocalized, err_m,
                out.registration.reason.c_str());
    if (!enabled) {
      EXPECT_FALSE(out.registration.accepted);  // the prior is kept: 4.3 m off
      EXPECT_TRUE(mm.relocalizing());
      continue;
    }
    ASSERT_TRUE(out.registration.accepted) << out.registration.reason;
    EXPECT_TRUE(out.relocalized);
    EXPECT_LT(err_m, 0.03);
    EXPECT_FALSE(mm.relocalizing());
    EXPECT_EQ(mm.counters().relocalizations, 1u);
    // Same offset on the next sweep: the correction carries it, no search.
    const Eigen::Isometry3d truth2 = pose(0.12, {2.5, 1.1, 0});
    const Eigen::Isometry3d prior2 = pose(0.12, truth2.translation() + offset);
    const SweepOutcome next = mm.processSweep(assembledSweep(truth2, prior2, 1e7 + 2, 51), prior2);
    ASSERT_TRUE(next.registration.accepted) << next.registration.reason;
    EXPECT_FALSE(next.relocalized);
    EXPECT_LT((next.corrected_pose.translation() - truth2.translation()).norm(), 0.03);
  }
  std::remove(path.c_str());
}

// A row of identical posts 8 m apart (longer than the laser's reach), the prior 4 m off: the posts
// on either side fit alike.
// The search refuses rather than pick one, and the prior is kept.
TEST(MapMaintainer, RelocalizationRefusesAnAmbiguousPlace) {
  asv_test::Scene posts;
  posts.ground_half_extent_m = 1000.f;  // no edge of the ground in view to tell the places apart
  for (int i = -8; i <= 8; ++i) {
    const float x = 8.f * static_cast<float>(i);
    posts.boxes.push_back({{x - 0.15f, 6.f, 0.f}, {x + 0.15f, 6.3f, 2.f}});
    posts.boxes.push_back({{x - 0.15f, -6.3f, 0.f}, {x + 0.15f, -6.f, 2.f}});
  }
  asv_test::ScanPattern pattern;
  pattern.azimuth_step_rad = 0.005f;
  pattern.elevation_step_rad = 0.005f;
  const auto sweepAt = [&](const Eigen::Vector3d& truth, const Eigen::Vector3d& prior, double t) {
    const Eigen::Vector3f o = (truth + Eigen::Vector3d(0, 0, 1.5)).cast<float>();
    asv_map_maintenance::Sweep s = asv_test::castSweep(posts, o, o, pattern, t);
    Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
    shift.translation() = prior - truth;
    asv_map_maintenance::transformSweep(shift, &s);
    return s;
  };
  MapMaintenanceParams p;
  const std::string path = ::testing::TempDir() + "asv_relocalization_posts.pcd";
  {
    MapMaintainer first(p);
    const Eigen::Isometry3d at_origin = Eigen::Isometry3d::Identity();
    ASSERT_TRUE(first.processSweep(sweepAt({0, 0, 0}, {0, 0, 0}, 1.0), at_origin).processed);
    first.saveMap(path);
  }
  MapMaintainer mm(p);
  mm.loadMap(path);
  const Eigen::Vector3d truth(0.5, 0.0, 0.0), prior(4.5, 0.0, 0.0);
  const SweepOutcome out = mm.processSweep(sweepAt(truth, prior, 1e7), pose(0.0, prior));
  ASSERT_TRUE(out.processed) << out.error;
  std::printf("[relocalization posts] accepted %d; %s; ambiguous %zu\n", out.registration.accepted,
              out.registration.reason.c_str(), mm.counters().relocalizations_ambiguous);
  EXPECT_FALSE(out.registration.accepted);
  EXPECT_EQ(mm.counters().relocalizations_ambiguous, 1u);
  EXPECT_NE(out.registration.reason.find("ambiguous"), std::string::npos);
  EXPECT_TRUE(mm.relocalizing());
  EXPECT_LT((out.corrected_pose.translation() - prior).norm(), 1e-9);  // the prior is kept
  std::remove(path.c_str());
}

// Three states: what a second sweep re-observes becomes static, what lies beyond its reach keeps
// the prior and is unknown, never change; the band's edges are the configured thresholds.
TEST(MapMaintainer, PointsNotReobservedAreUnknownNeverChange) {
  MapMaintenanceParams p;
  MapMaintainer mm(p);
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  asv_test::ScanPattern pattern;
  pattern.azimuth_step_rad = 0.0111f;
  pattern.seed = 1;
  const Eigen::Vector3f origin(0.f, 0.f, 1.5f);
  const SweepOutcome first = mm.processSweep(
      asv_test::castSweep(asv_test::harbourScene(), origin, origin, pattern, 1.0), identity);
  ASSERT_TRUE(first.map_initialised);
  EXPECT_EQ(mm.map().unknownIndices().size(), mm.map().size());  // nothing re-observed yet
  pattern.max_range_m = 12.f;
  pattern.seed = 2;
  const SweepOutcome second = mm.processSweep(
      asv_test::castSweep(asv_test::harbourScene(), origin, origin, pattern, 2.0), identity);
  ASSERT_TRUE(second.registration.accepted) << second.registration.reason;
  const PointMap& map = mm.map();
  std::size_t near = 0, near_static = 0, near_dynamic = 0, far = 0, far_unknown = 0;
  for (std::size_t i = 0; i < map.size(); ++i) {
    const float range_m = (map.positions()[i] - origin).norm();
    const PointState state = map.state(i);
    if (range_m < 10.f) {
      ++near;
      near_static += state == PointState::kStatic ? 1 : 0;
      near_dynamic += state == PointState::kDynamic ? 1 : 0;
    } else if (range_m > 14.f) {
      ++far;
      far_unknown += state == PointState::kUnknown ? 1 : 0;
    }
  }
  std::printf(
      "[states] within 10 m: %zu points, %zu static, %zu dynamic; beyond 14 m: %zu, %zu unknown\n",
      near, near_static, near_dynamic, far, far_unknown);
  ASSERT_GT(near, 500u);
  ASSERT_GT(far, 500u);
  EXPECT_GE(near_static, near / 2);
  EXPECT_LE(near_dynamic, near / 100);
  EXPECT_EQ(far_unknown, far);
  EXPECT_EQ(map.staticIndices().size() + map.dynamicIndices().size() + map.unknownIndices().size(),
            map.size());

  PointMap edges(p.map, p.map_filters);
  for (const float p_dynamic : {0.1f, 0.4f, 0.5f, 0.6f, 0.9f})
    edges.appendRaw(Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitZ(), p_dynamic, 0, 0.0, 0.0);
  EXPECT_EQ(edges.state(0), PointState::kStatic);
  EXPECT_EQ(edges.state(1), PointState::kUnknown);
  EXPECT_EQ(edges.state(2), PointState::kUnknown);
  EXPECT_EQ(edges.state(3), PointState::kDynamic);
  EXPECT_EQ(edges.state(4), PointState::kDynamic);
  EXPECT_STREQ(pointStateName(edges.state(1)), "unknown");
}

// A session continued on an earlier map with the pose graph on: its sweeps, assembled with a
// drifting prior, are re-inserted at optimised poses that match the truth; the earlier map is the
// start of the rebuilt one; nothing held, or a refused sweep, leaves the map as it is.
TEST(MapMaintainer, PoseGraphRebuildsTheSessionAtOptimisedPoses) {
  MapMaintenanceParams p;
  const std::string path = ::testing::TempDir() + "asv_pose_graph_map.pcd";
  ASSERT_TRUE(saveEarlierSessionMap(p, path));
  MapMaintenanceParams q = p;
  q.pose_graph.enabled = true;
  MapMaintainer mm(q);
  mm.loadMap(path);
  const std::size_t earlier_size = mm.map().size();
  EXPECT_FALSE(mm.optimiseSession().optimised);  // nothing held yet
  EXPECT_EQ(mm.map().size(), earlier_size);
  std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>> truths;
  for (int k = 0; k < 5; ++k) {
    const Eigen::Isometry3d truth = pose(0.04 * k, {0.8 * k, 0.4 * k, 0});
    // The GPS/compass error drifts: 0.4 m, growing 5 cm per sweep, and 1.2 deg of yaw.
    const Eigen::Isometry3d prior =
        pose(0.04 * k + 0.02, truth.translation() + Eigen::Vector3d(0.4 + 0.05 * k, -0.3, 0));
    truths.push_back(truth);
    ASSERT_TRUE(
        mm.processSweep(assembledSweep(truth, prior, 100.0 + 2 * k, 20 + k), prior).processed);
  }
  Eigen::Isometry3d nan_pose = Eigen::Isometry3d::Identity();
  nan_pose.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(
      mm.processSweep(assembledSweep(truths[0], truths[0], 120.0, 40), nan_pose).processed);
  EXPECT_EQ(mm.heldSweeps(), 5u);  // the refused sweep is not held
  const std::size_t online_size = mm.map().size();

  const SessionOptimisation report = mm.optimiseSession();
  ASSERT_TRUE(report.optimised) << report.error;
  std::printf(
      "[pose graph] %zu sweeps; kept %zu of %zu map and %zu of %zu sweep registrations; "
      "change median %.4f m, max %.4f m; map %zu -> %zu points\n",
      report.sweeps, report.map_registrations_kept, report.map_registrations,
      report.sweep_registrations_kept, report.sweep_registrations, report.median_change_m,
      report.max_change_m, online_size, mm.map().size());
  EXPECT_EQ(report.sweeps, 5u);
  EXPECT_GE(report.map_registrations_kept, 4u);
  ASSERT_EQ(report.corrected_poses.size(), truths.size());
  for (std::size_t k = 0; k < truths.size(); ++k) {
    const Eigen::Isometry3d& found = report.corrected_poses[k];
    EXPECT_LT((found.translation() - truths[k].translation()).norm(), 0.03) << "sweep " << k;
    EXPECT_LT(Eigen::AngleAxisd(found.linear() * truths[k].linear().transpose()).angle(), 0.003);
  }
  EXPECT_GE(mm.map().size(), earlier_size);
  EXPECT_LT(std::abs(static_cast<double>(mm.map().size()) - static_cast<double>(online_size)),
            0.2 * static_cast<double>(online_size));
  EXPECT_EQ(mm.heldSweeps(), 0u);
  const SessionOptimisation again = mm.optimiseSession();
  EXPECT_FALSE(again.optimised);
  EXPECT_NE(again.error.find("no sweep"), std::string::npos) << again.error;
  std::remove(path.c_str());
}

TEST(MapMaintainer, PoseGraphReinsertsOnlyWhatEnteredTheMapOnline) {
  // A session that never finds the earlier map (its prior 25 m off, no relocalisation search):
  // online nothing of it enters the map, and the rebuild at the graph's poses must not put it in
  // either (it re-inserted every held sweep, points and see-throughs, at the pose source's poses).
  MapMaintenanceParams p;
  const std::string path = ::testing::TempDir() + "asv_pose_graph_unlocalised.pcd";
  ASSERT_TRUE(saveEarlierSessionMap(p, path));
  MapMaintenanceParams q = p;
  q.pose_graph.enabled = true;
  q.relocalization.enabled = false;
  MapMaintainer mm(q);
  mm.loadMap(path);
  const std::vector<float> earlier_p = mm.map().pDynamic();
  for (int k = 0; k < 4; ++k) {
    const Eigen::Isometry3d truth = pose(0.04 * k, {0.8 * k, 0.4 * k, 0});
    const Eigen::Isometry3d prior = pose(0.04 * k, truth.translation() + Eigen::Vector3d(25, 0, 0));
    const SweepOutcome out =
        mm.processSweep(assembledSweep(truth, prior, 100.0 + 2 * k, 50 + k), prior);
    ASSERT_TRUE(out.processed);
    EXPECT_FALSE(out.registration.accepted);
  }
  EXPECT_EQ(mm.map().pDynamic(), earlier_p);
  mm.optimiseSession();
  EXPECT_EQ(mm.map().size(), earlier_p.size());
  EXPECT_EQ(mm.map().pDynamic(), earlier_p) << "P(dynamic) of the earlier map changed";
  std::remove(path.c_str());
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
