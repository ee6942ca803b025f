// Dynamic probability: the ICRA 2014 rule on hand-computed pairs, the persistence rule on
// hand-computed records, and whole scenes with known truth (static structure seen repeatedly, a
// boat that left between sessions, occluded points).
#include "asv_map_maintenance/dynamic_probability.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace asv_map_maintenance;

namespace {
constexpr float kEps = 1e-4f;

// Map of `scene` from one sweep at `origin`, normals computed.
PointMap mapOf(const asv_test::Scene& scene, const Eigen::Vector3f& origin,
               const MapMaintenanceParams& p, double stamp_s) {
  PointMap map(p.map, p.map_filters);
  asv_test::ScanPattern pattern;
  const Sweep s = asv_test::castSweep(scene, origin, origin, pattern, stamp_s);
  map.addPoints(s.points, stamp_s, p.dynamic.prior_dynamic);
  map.rebuildIndex();
  return map;
}
}  // namespace

TEST(DynamicRule, ConfirmedPointBecomesStaticByHand) {
  DynamicParams p;  // defaults of config/map_maintenance.yaml
  bool updated = false, confirmed = false;
  // Reading exactly on a surface facing the sensor: w_v = w_d1 = 1, w_d2 = eps, w_p2 = 1.
  const float q = updatedDynamicProbability(p, 0.5f, {10.f, 0.f, 0.f}, {10.f, 0.f, 0.f}, 0.f,
                                            {-1.f, 0.f, 0.f}, &updated, &confirmed);
  const float w_d1 = kEps + (1.f - kEps);
  const float w_v = kEps + (1.f - kEps);
  const float c2 = w_v * w_d1, c1 = 1.f - c2;
  const float dyn = c1 * 0.5f + c2 * kEps * (0.01f * 0.5f + 0.99f * 0.5f);
  const float stat = c1 * 0.5f + c2 * 1.f * (0.99f * 0.5f + 0.01f * 0.5f);
  EXPECT_TRUE(updated);
  EXPECT_TRUE(confirmed);
  EXPECT_NEAR(q, dyn / (dyn + stat), 1e-6);
  EXPECT_LT(q, 1e-3f);
}

TEST(DynamicRule, SeenThroughPointBecomesDynamicAndLatches) {
  DynamicParams p;
  bool updated = false, confirmed = false;
  // The ray passes the map point at 10 m and hits something at 20 m: w_d2 = 1, w_p2 = eps.
  float q = updatedDynamicProbability(p, 0.5f, {20.f, 0.f, 0.f}, {10.f, 0.f, 0.f}, 0.f,
                                      {-1.f, 0.f, 0.f}, &updated, &confirmed);
  const float dyn = 1.f * (0.01f * 0.5f + 0.99f * 0.5f);
  const float stat = kEps * (0.99f * 0.5f + 0.01f * 0.5f);
  EXPECT_TRUE(updated);
  EXPECT_FALSE(confirmed);
  EXPECT_NEAR(q, dyn / (dyn + stat), 1e-5);
  // Above max_dynamic the value is latched at max_dynamic, even if the point is confirmed later.
  q = updatedDynamicProbability(p, q, {10.f, 0.f, 0.f}, {10.f, 0.f, 0.f}, 0.f, {-1.f, 0.f, 0.f},
                                &updated, &confirmed);
  EXPECT_FLOAT_EQ(q, static_cast<float>(p.max_dynamic));
}

TEST(DynamicRule, OccludedPointIsNotUpdatedAndGrazingViewWeighsLittle) {
  DynamicParams p;
  bool updated = true, confirmed = true;
  // The map point lies 5 m behind the reading (beyond eps_d + d_max = 0.02 + 0.5 m).
  const float q = updatedDynamicProbability(p, 0.3f, {10.f, 0.f, 0.f}, {15.f, 0.f, 0.f}, 0.f,
                                            {-1.f, 0.f, 0.f}, &updated, &confirmed);
  EXPECT_FALSE(updated);
  EXPECT_EQ(q, 0.3f);
  // At the angular limit w_d1 = eps: the evidence barely moves P.
  const float edge = updatedDynamicProbability(p, 0.5f, {20.f, 0.f, 0.f}, {10.f, 0.f, 0.f},
                                               static_cast<float>(p.max_angle_rad),
                                               {-1.f, 0.f, 0.f}, &updated, &confirmed);
  EXPECT_NEAR(edge, 0.5f, 1e-3f);
}

// The persistence rule on hand-computed records (defaults: change_prior 0.01, porosity_prior 0.1;
// P(gone) = pi / (pi + (1 - pi) L), L = prod_k (b + k) / (a + b + k), a = hits + 1,
// b = misses + porosity_prior).
namespace {
double goneProbability(double hits, double misses, int run) {
  double l = 1.0;
  for (int k = 0; k < run; ++k) l *= (misses + 0.1 + k) / (hits + 1.0 + misses + 0.1 + k);
  return 0.01 / (0.01 + 0.99 * l);
}
}  // namespace

TEST(PersistenceRule, ASolidPointIsDynamicAfterTwoMissesAndStaticAgainWhenHit) {
  const MapMaintenanceParams p;
  PointEvidence e{10.f, 0.f, 0.f, 9.f};  // hit 9 times since the sweep that created it
  EXPECT_NEAR(persistenceDynamicProbability(p.dynamic, p.map, e), 0.01, 1e-9);  // static
  addPersistenceObservation(0.f, 1.f, &e);
  const double one = persistenceDynamicProbability(p.dynamic, p.map, e);
  EXPECT_NEAR(one, goneProbability(10, 0, 1), 1e-6);
  EXPECT_GT(one, 0.4);  // unknown: one miss of a solid point is not yet change
  EXPECT_LT(one, 0.6);
  addPersistenceObservation(0.f, 1.f, &e);
  const double two = persistenceDynamicProbability(p.dynamic, p.map, e);
  EXPECT_NEAR(two, goneProbability(10, 0, 2), 1e-6);
  EXPECT_GT(two, 0.9);  // dynamic
  // Hit again: the misses become the surface's own, the point is static, nothing latched.
  addPersistenceObservation(1.f, 0.f, &e);
  EXPECT_FLOAT_EQ(e.misses, 2.f);
  EXPECT_FLOAT_EQ(e.miss_run, 0.f);
  EXPECT_FLOAT_EQ(e.hits, 11.f);
  EXPECT_NEAR(persistenceDynamicProbability(p.dynamic, p.map, e), 0.01, 1e-9);
}

TEST(PersistenceRule, APointNoSweepHitAgainIsUnknownUntilItsMissesSayItHasGone) {
  const MapMaintenanceParams p;
  PointEvidence e;  // created: one hit
  EXPECT_EQ(persistenceDynamicProbability(p.dynamic, p.map, e), p.dynamic.prior_dynamic);
  for (int run = 1; run <= 3; ++run) {
    addPersistenceObservation(0.f, 1.f, &e);
    EXPECT_LT(goneProbability(1, 0, run), 0.6);
    EXPECT_EQ(persistenceDynamicProbability(p.dynamic, p.map, e), p.dynamic.prior_dynamic) << run;
  }
  addPersistenceObservation(0.f, 1.f, &e);  // the fourth miss in a row
  EXPECT_NEAR(persistenceDynamicProbability(p.dynamic, p.map, e), goneProbability(1, 0, 4), 1e-6);
  EXPECT_GE(persistenceDynamicProbability(p.dynamic, p.map, e), 0.6);
  // A weak hit ends only its share of the run; below a quarter weight a point is not yet seen
  // again (static).
  PointEvidence glanced{1.f, 0.f, 2.f};
  addPersistenceObservation(0.1f, 0.f, &glanced);
  EXPECT_FLOAT_EQ(glanced.miss_run, 1.8f);
  EXPECT_FLOAT_EQ(glanced.misses, 0.2f);
  PointEvidence weak;
  addPersistenceObservation(0.2f, 0.f, &weak);
  EXPECT_EQ(persistenceDynamicProbability(p.dynamic, p.map, weak), p.dynamic.prior_dynamic);
  addPersistenceObservation(0.2f, 0.f, &weak);
  EXPECT_LT(persistenceDynamicProbability(p.dynamic, p.map, weak), 0.4);
}

// A point known from an earlier session is static until this session observes it; then it must be
// hit in this session too: glanced at only, it is unknown, not "still there".
TEST(PersistenceRule, StaticAcrossSessionsNeedsAHitInTheSessionThatObservesIt) {
  const MapMaintenanceParams p;
  PointEvidence e{10.f, 0.f, 0.f, -1.f};  // an earlier session's point, not yet observed
  EXPECT_NEAR(persistenceDynamicProbability(p.dynamic, p.map, e), 0.01, 1e-9);
  addPersistenceObservation(0.1f, 0.05f, &e);  // a glancing look
  EXPECT_EQ(persistenceDynamicProbability(p.dynamic, p.map, e), p.dynamic.prior_dynamic);
  addPersistenceObservation(0.5f, 0.f, &e);  // hit in this session
  EXPECT_LT(persistenceDynamicProbability(p.dynamic, p.map, e), 0.4);
  PointMap map(p.map, p.map_filters);
  map.appendRaw(Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitZ(), 0.01f, 10, 0.0, 0.0,
                PointEvidence{10.f, 0.f, 0.f, 3.f});
  map.beginSession();
  EXPECT_EQ(map.evidence()[0].session_hits, -1.f);
}

// Foliage hit by one ray in six (the simulator's bare willow): under the reference rule the first
// ray through latches it dynamic; under the persistence rule it reads dynamic in 4.4 % of its
// observations (a run of misses long for its record; seed 7).
TEST(PersistenceRule, APorousSurfaceIsNotChangeAndASurfaceThatWentIs) {
  const MapMaintenanceParams p;
  std::mt19937 rng(7);
  std::bernoulli_distribution hit(0.15);
  std::size_t porous_dynamic = 0, observations = 0;
  for (int point = 0; point < 200; ++point) {
    PointEvidence e;
    float reference = 0.5f;
    bool updated = false, confirmed = false;
    for (int k = 0; k < 60; ++k) {
      const bool h = hit(rng);
      addPersistenceObservation(h ? 1.f : 0.f, h ? 0.f : 1.f, &e);
      reference = updatedDynamicProbability(
          p.dynamic, reference,
          h ? Eigen::Vector3f(10.f, 0.f, 0.f) : Eigen::Vector3f(20.f, 0.f, 0.f), {10.f, 0.f, 0.f},
          0.f, {-1.f, 0.f, 0.f}, &updated, &confirmed);
      if (k < 20) continue;  // its porosity shows after a few hits
      ++observations;
      porous_dynamic += persistenceDynamicProbability(p.dynamic, p.map, e) >= 0.6 ? 1 : 0;
    }
    EXPECT_FLOAT_EQ(reference, static_cast<float>(p.dynamic.max_dynamic));
  }
  std::printf("[porous] dynamic in %zu of %zu observations\n", porous_dynamic, observations);
  EXPECT_LT(porous_dynamic, observations / 12);
  // Its record (hit 9 times of 60), then the surface is gone for good: dynamic within 45 misses
  // (36: the price of knowing it porous).
  PointEvidence e{9.f, 51.f, 0.f};
  int misses = 0;
  while (persistenceDynamicProbability(p.dynamic, p.map, e) < 0.6 && misses < 100) {
    addPersistenceObservation(0.f, 1.f, &e);
    ++misses;
  }
  std::printf("[porous] gone: dynamic after %d misses\n", misses);
  EXPECT_LE(misses, 45);
}

TEST(DynamicScene, StaticSceneSeenRepeatedlyEndsStatic) {
  MapMaintenanceParams p;
  const asv_test::Scene scene = asv_test::harbourScene();
  PointMap map = mapOf(scene, {0.f, 0.f, 1.5f}, p, 0.0);
  DynamicProbabilityUpdater updater(p.dynamic);
  asv_test::ScanPattern pattern;
  pattern.azimuth_step_rad = 0.0107f;  // other samples than the map's
  pattern.range_noise_m = 0.005f;
  for (int k = 0; k < 6; ++k) {
    pattern.seed = 100 + k;
    const Eigen::Vector3f start(0.3f * k, -0.2f * k, 1.5f), end(0.3f * k + 1.f, -0.2f * k, 1.5f);
    const Sweep s = asv_test::castSweep(scene, start, end, pattern, 10.0 * (k + 1));
    const DynamicUpdateStats st = updater.update(s, &map);
    EXPECT_GT(st.chunks, 1u);  // the origin moved during the sweep
    EXPECT_GT(st.updated, map.size() / 2);
  }
  // Ground seen at grazing incidence far away is the rule's known weak spot (neighbouring rays
  // land metres apart, w_v is small): P creeps just above 0.5 there. Within 15 m every surface
  // is seen at a useful incidence and must end static; nowhere may a point become clearly dynamic.
  std::size_t in_view = 0, confirmed = 0, near = 0, near_static = 0, clearly_dynamic = 0;
  double mean_p = 0.0;
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (map.pDynamic()[i] == 0.5f) continue;  // never in view of a later sweep
    ++in_view;
    if (map.lastSeen()[i] > 0.0) ++confirmed;
    mean_p += map.pDynamic()[i];
    if (map.pDynamic()[i] > 0.9f) ++clearly_dynamic;
    if ((map.positions()[i] - Eigen::Vector3f(0.f, 0.f, 1.5f)).norm() < 15.f) {
      ++near;
      if (map.pDynamic()[i] < 0.5f) ++near_static;
    }
  }
  mean_p /= std::max<std::size_t>(1, in_view);
  const double near_static_fraction =
      static_cast<double>(near_static) / std::max<std::size_t>(1, near);
  const double clearly_dynamic_fraction =
      static_cast<double>(clearly_dynamic) / std::max<std::size_t>(1, in_view);
  std::printf(
      "[static scene] %zu of %zu map points in view (%zu confirmed within eps_d); within "
      "15 m %.4f static; P > 0.9: %.4f; mean P %.4f\n",
      in_view, map.size(), confirmed, near_static_fraction, clearly_dynamic_fraction, mean_p);
  EXPECT_GT(in_view, map.size() * 3 / 4);
  EXPECT_GT(confirmed, map.size() / 4);
  EXPECT_GT(near, map.size() / 4);
  EXPECT_GT(near_static_fraction, 0.98);
  EXPECT_LT(clearly_dynamic_fraction, 0.01);
  EXPECT_LT(mean_p, 0.25);
}

TEST(DynamicScene, BoatThatLeftEndsDynamicOccludedPointsUntouched) {
  MapMaintenanceParams p;
  // Session 1: a moored boat (box) in front of the boathouse wall.
  asv_test::Scene with_boat = asv_test::harbourScene();
  const asv_test::Box boat{{3.f, 3.5f, 0.f}, {5.f, 7.5f, 1.2f}};
  with_boat.boxes.push_back(boat);
  // Session 1 also passed behind the boathouse, so its far wall (x = 16) is in the map.
  PointMap map(p.map, p.map_filters);
  for (const Eigen::Vector3f& o :
       {Eigen::Vector3f(-2.f, 5.f, 1.5f), Eigen::Vector3f(20.f, 6.f, 1.5f)}) {
    const Sweep s = asv_test::castSweep(with_boat, o, o, asv_test::ScanPattern(), 0.0);
    map.addPoints(s.points, 0.0, p.dynamic.prior_dynamic);
    map.rebuildIndex();
  }
  // Session 2 (months later): the boat is gone; sweeps from nearby origins see the wall behind.
  DynamicProbabilityUpdater updater(p.dynamic);
  asv_test::ScanPattern pattern;
  pattern.azimuth_step_rad = 0.0107f;
  const Eigen::Vector3f origin(-1.5f, 4.5f, 1.5f);
  const auto onBoat = [&](const Eigen::Vector3f& q) {
    return (q.array() >= boat.min.array() - 0.01f).all() &&
           (q.array() <= boat.max.array() + 0.01f).all();
  };
  // Map points that session 2 cannot see: the far wall (x = 16) behind the near wall (x = 6).
  const auto hidden = [](const Eigen::Vector3f& q) {
    return q.x() > 15.9f && q.y() > 3.1f && q.y() < 8.9f && q.z() > 0.05f;
  };
  std::vector<float> hidden_before;
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (hidden(map.positions()[i])) hidden_before.push_back(map.pDynamic()[i]);
  }
  // Eight sweeps: the persistence rule wants about four misses of a point seen once.
  for (int k = 0; k < 8; ++k) {
    pattern.seed = 200 + k;
    const Eigen::Vector3f o = origin + Eigen::Vector3f(0.f, 0.2f * k, 0.f);
    updater.update(
        asv_test::castSweep(asv_test::harbourScene(), o, o + Eigen::Vector3f(0.5f, 0.f, 0.f),
                            pattern, 1e7 + 10.0 * k),
        &map);
  }
  std::size_t boat_points = 0, boat_dynamic = 0, wall_points = 0, wall_static = 0;
  std::vector<float> hidden_after;
  for (std::size_t i = 0; i < map.size(); ++i) {
    const Eigen::Vector3f& q = map.positions()[i];
    if (hidden(q)) hidden_after.push_back(map.pDynamic()[i]);
    if (onBoat(q)) {
      if (map.pDynamic()[i] == 0.5f) continue;  // never in view of session 2
      ++boat_points;
      if (map.pDynamic()[i] > 0.5f) ++boat_dynamic;
    } else if (std::fabs(q.x() - 6.f) < 0.01f && q.z() > 0.1f && map.lastSeen()[i] > 1e6) {
      ++wall_points;  // the boathouse's near wall, re-observed in session 2
      if (map.pDynamic()[i] < 0.5f) ++wall_static;
    }
  }
  std::printf(
      "[boat left] boat points in view %zu, dynamic %zu; wall points %zu, static %zu; "
      "hidden points %zu\n",
      boat_points, boat_dynamic, wall_points, wall_static, hidden_after.size());
  ASSERT_GT(boat_points, 100u);
  EXPECT_GT(static_cast<double>(boat_dynamic) / boat_points, 0.9);
  ASSERT_GT(wall_points, 50u);
  EXPECT_GT(static_cast<double>(wall_static) / wall_points, 0.95);
  ASSERT_FALSE(hidden_before.empty());
  EXPECT_EQ(hidden_before, hidden_after);  // occluded: not a single bit changed
}

TEST(DynamicScene, EmptyInputsAreNoOps) {
  MapMaintenanceParams p;
  PointMap map(p.map, p.map_filters);
  DynamicProbabilityUpdater updater(p.dynamic);
  Sweep empty;
  EXPECT_EQ(updater.update(empty, &map).updated, 0u);
}

// The indexed update() skips (chunk, voxel) pairs that provably hold no ray within the search
// angle; on a random scene it must give bit-identical probabilities, counts, times and stats
// to the exhaustive reference, sweep after sweep (so that differences would also compound).
TEST(DynamicScene, IndexedUpdateEqualsExhaustiveReferenceOnRandomScene) {
  MapMaintenanceParams p;
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> uni(-1.f, 1.f);
  asv_test::Scene scene = asv_test::harbourScene();
  for (int b = 0; b < 25; ++b) {  // random clutter: crates, posts, hulls
    const Eigen::Vector3f c(25.f * uni(rng), 25.f * uni(rng), 0.f);
    const Eigen::Vector3f half(0.3f + 1.5f * std::fabs(uni(rng)), 0.3f + 1.5f * std::fabs(uni(rng)),
                               0.5f + 2.f * std::fabs(uni(rng)));
    scene.boxes.push_back({c - Eigen::Vector3f(half.x(), half.y(), 0.f), c + half});
  }
  PointMap indexed_map(p.map, p.map_filters);
  const Sweep first =
      asv_test::castSweep(scene, {0.f, 0.f, 1.5f}, {0.f, 0.f, 1.5f}, asv_test::ScanPattern(), 0.0);
  indexed_map.addPoints(first.points, 0.0, p.dynamic.prior_dynamic);
  // Random points in the air and on the ground: seen through, occluded or never in view.
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3f q(35.f * uni(rng), 35.f * uni(rng), 2.5f + 2.5f * uni(rng));
    const Eigen::Vector3f n = Eigen::Vector3f(uni(rng), uni(rng), uni(rng)).normalized();
    indexed_map.appendRaw(q, i % 3 ? n : Eigen::Vector3f::Constant(NAN), 0.5f + 0.4f * uni(rng), 1,
                          0.0, 0.0);
  }
  indexed_map.rebuildIndex();
  // Points added after the tree build ("pending") take the indexed path's linear branch.
  for (int i = 0; i < 3000; ++i) {
    indexed_map.appendRaw(Eigen::Vector3f(30.f * uni(rng), 30.f * uni(rng), 3.f + 3.f * uni(rng)),
                          Eigen::Vector3f::Constant(NAN), 0.5f, 1, 0.0, 0.0);
  }
  ASSERT_LT(indexed_map.indexedCount(), indexed_map.size());
  PointMap reference_map = indexed_map;
  DynamicProbabilityUpdater indexed(p.dynamic), reference(p.dynamic);
  std::size_t updated = 0, occluded = 0;
  for (int k = 0; k < 4; ++k) {
    asv_test::ScanPattern pattern;
    pattern.seed = 300 + k;
    pattern.azimuth_step_rad = 0.0113f;
    pattern.range_noise_m = 0.01f;
    // A sensor moving 1.5 m (several origin chunks) from a random start, turning scene
    // (the chunks see the map from different places).
    const Eigen::Vector3f start(6.f * uni(rng), 6.f * uni(rng), 1.2f + 0.5f * uni(rng));
    const Eigen::Vector3f end = start + Eigen::Vector3f(1.5f * uni(rng), 1.5f, 0.1f * uni(rng));
    const Sweep s = asv_test::castSweep(scene, start, end, pattern, 10.0 * (k + 1));
    const DynamicUpdateStats a = indexed.update(s, &indexed_map);
    const DynamicUpdateStats b = reference.updateExhaustive(s, &reference_map);
    EXPECT_EQ(a.chunks, b.chunks);
    EXPECT_EQ(a.matched, b.matched);
    EXPECT_EQ(a.updated, b.updated);
    EXPECT_EQ(a.occluded, b.occluded);
    EXPECT_EQ(a.confirmed, b.confirmed);
    EXPECT_EQ(a.latched, b.latched);
    EXPECT_GT(a.chunks, 3u);
    updated += a.updated;
    occluded += a.occluded;
  }
  std::size_t differing = 0;
  for (std::size_t i = 0; i < indexed_map.size(); ++i) {
    differing += indexed_map.pDynamic()[i] != reference_map.pDynamic()[i] ||
                 indexed_map.observations()[i] != reference_map.observations()[i] ||
                 indexed_map.lastSeen()[i] != reference_map.lastSeen()[i];
  }
  std::printf("[indexed vs exhaustive] %zu map points, %zu updates, %zu occluded, %zu differ\n",
              indexed_map.size(), updated, occluded, differing);
  EXPECT_GT(updated, indexed_map.size());  // the scenes overlap: the comparison is not vacuous
  EXPECT_GT(occluded, 100u);
  EXPECT_EQ(differing, 0u);
}
