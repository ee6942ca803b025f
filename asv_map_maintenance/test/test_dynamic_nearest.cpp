// The indexed nearest-ray search of DynamicProbabilityUpdater against a brute-force reference of
// the documented rule (every ray of every origin chunk tried for every map point, chords in
// double precision): the probabilities, counts and times must agree point for point, apart
// from near-ties that float rounding may resolve either way.
#include "asv_map_maintenance/dynamic_probability.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

using namespace asv_map_maintenance;

namespace {

struct ReferenceChunk {
  Eigen::Vector3f origin;  // [m] mean sensor origin
  float spread_m = 0.f;    // [m] farthest origin from the mean
  float max_range_m = 0.f;
  std::vector<int> readings;
};

// The header's rule, written out without any index: chunks of consecutive readings whose origins
// lie within origin_chunk_m of the chunk's first; per chunk the ray nearest in angle about the
// mean origin among those within bin + spread / range; the best chunk by the angle from the
// reading's own origin; then updatedDynamicProbability().
DynamicUpdateStats referenceUpdate(const DynamicParams& p, const Sweep& s, PointMap* map) {
  std::vector<ReferenceChunk> chunks;
  for (std::size_t i = 0; i < s.points.size();) {
    ReferenceChunk c;
    const Eigen::Vector3f first = s.origins[i];
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    const std::size_t begin = i;
    while (i < s.points.size() && (s.origins[i] - first).norm() <= p.origin_chunk_m) {
      sum += s.origins[i].cast<double>();
      ++i;
    }
    c.origin = (sum / static_cast<double>(i - begin)).cast<float>();
    for (std::size_t j = begin; j < i; ++j) {
      c.spread_m = std::max(c.spread_m, (s.origins[j] - c.origin).norm());
      const float r = (s.points[j] - c.origin).norm();
      if (r <= 0.f) continue;
      c.max_range_m = std::max(c.max_range_m, r);
      c.readings.push_back(static_cast<int>(j));
    }
    if (c.max_range_m > 0.f) chunks.push_back(c);
  }
  DynamicUpdateStats stats;
  stats.chunks = chunks.size();
  const float bin = static_cast<float>(p.max_angle_rad);
  auto& p_dyn = map->pDynamicMutable();
  auto& observations = map->observationsMutable();
  auto& last_seen = map->lastSeenMutable();
  for (std::size_t m = 0; m < map->size(); ++m) {
    const Eigen::Vector3f q = map->positions()[m];
    float best_cos = -2.f;
    int best_j = -1;
    for (const ReferenceChunk& c : chunks) {
      const float cutoff = c.max_range_m * static_cast<float>(1.0 + p.eps_a) +
                           static_cast<float>(p.eps_d) + c.spread_m;
      const Eigen::Vector3f v = q - c.origin;
      const float r2 = v.squaredNorm();
      if (r2 > std::min<float>(static_cast<float>(p.sensor_range_m * p.sensor_range_m),
                               cutoff * cutoff) ||
          r2 < 1e-8f)
        continue;
      const double margin = bin + c.spread_m / std::sqrt(r2);
      const double chord2_max = margin >= M_PI ? 4.0 : 4.0 * std::pow(std::sin(0.5 * margin), 2);
      const Eigen::Vector3d map_dir = v.cast<double>().normalized();
      double best_chord2 = chord2_max;
      int nearest = -1;
      for (const int j : c.readings) {
        const Eigen::Vector3d ray_dir = (s.points[j] - c.origin).cast<double>().normalized();
        const double chord2 = (ray_dir - map_dir).squaredNorm();
        if (chord2 < best_chord2) {
          best_chord2 = chord2;
          nearest = j;
        }
      }
      if (nearest < 0) continue;
      const Eigen::Vector3f ray = (s.points[nearest] - s.origins[nearest]).normalized();
      const Eigen::Vector3f w = q - s.origins[nearest];
      const float cos_angle = ray.dot(w) / w.norm();
      if (cos_angle > best_cos) {
        best_cos = cos_angle;
        best_j = nearest;
      }
    }
    if (best_j < 0 || best_cos < std::cos(bin)) continue;
    ++stats.matched;
    bool updated = false, confirmed = false;
    const float before = p_dyn[m];
    p_dyn[m] = updatedDynamicProbability(p, before, s.points[best_j] - s.origins[best_j],
                                         q - s.origins[best_j], std::acos(std::min(1.f, best_cos)),
                                         map->normals()[m], &updated, &confirmed);
    if (!updated) {
      ++stats.occluded;
      continue;
    }
    ++stats.updated;
    if (confirmed) {
      ++stats.confirmed;
      ++observations[m];
      last_seen[m] = s.stamp_s + s.time_offsets_s[best_j];
    }
  }
  return stats;
}

}  // namespace

TEST(DynamicNearest, IndexedSearchMatchesBruteForceRule) {
  MapMaintenanceParams p;
  // The search is the same under either rule; the brute force applies the reference one.
  p.dynamic.rule = DynamicRule::kPomerleau2014;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> uni(-1.f, 1.f);
  asv_test::Scene scene = asv_test::harbourScene();
  // A map of the scene's surfaces (exact normals) plus clutter in the air: seen through,
  // occluded, near the sensor (wide parallax margins) and far.
  std::vector<Eigen::Vector3f> pts, nrm;
  asv_test::sampleSurfaces(scene, 0.5f, &pts, &nrm);
  PointMap map(p.map, p.map_filters);
  for (std::size_t i = 0; i < pts.size(); ++i) map.appendRaw(pts[i], nrm[i], 0.5f, 1, 0.0, 0.0);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3f q(20.f * uni(rng), 20.f * uni(rng), 2.f + 2.f * uni(rng));
    map.appendRaw(q, Eigen::Vector3f::Constant(NAN), 0.5f, 1, 0.0, 0.0);
  }
  map.rebuildIndex();
  PointMap reference_map = map;
  DynamicProbabilityUpdater updater(p.dynamic);
  std::size_t differing = 0, updates = 0;
  for (int k = 0; k < 2; ++k) {
    asv_test::ScanPattern pattern;
    pattern.seed = 40 + k;
    pattern.azimuth_step_rad = 0.0105f;  // the benchmark's density
    pattern.elevation_step_rad = 0.0115f;
    pattern.elevation_min_rad = -0.35f;
    pattern.elevation_max_rad = 0.15f;
    pattern.range_noise_m = 0.01f;
    const Eigen::Vector3f start(2.f * uni(rng), 2.f * uni(rng), 1.5f);
    const Sweep s = asv_test::castSweep(scene, start, start + Eigen::Vector3f(1.f, 0.3f, 0.f),
                                        pattern, 10.0 * (k + 1));
    const DynamicUpdateStats a = updater.update(s, &map);
    const DynamicUpdateStats b = referenceUpdate(p.dynamic, s, &reference_map);
    EXPECT_EQ(a.chunks, b.chunks);
    EXPECT_GT(a.chunks, 3u);
    // Counts agree up to the near-ties allowed below.
    EXPECT_NEAR(static_cast<double>(a.matched), static_cast<double>(b.matched), 3.0);
    EXPECT_NEAR(static_cast<double>(a.updated), static_cast<double>(b.updated), 3.0);
    updates += b.updated;
  }
  for (std::size_t i = 0; i < map.size(); ++i) {
    differing += std::fabs(map.pDynamic()[i] - reference_map.pDynamic()[i]) > 1e-6f ||
                 map.observations()[i] != reference_map.observations()[i];
  }
  std::printf("[nearest vs brute force] %zu map points, %zu reference updates, %zu differ\n",
              map.size(), updates, differing);
  EXPECT_GT(updates, map.size() / 2);  // the comparison covers real work
  // Float chords against double ones may pick the other of two rays at equal angle (to 1e-7):
  // at most a few points in the whole run.
  EXPECT_LE(differing, 3u);
}

// update() expects a sanitised sweep; should one slip through, non-finite readings are ignored
// (the result is that of the sweep without them) and non-finite origins neither stall nor
// poison the update.
TEST(DynamicNearest, NonFiniteReadingsAndOriginsAreIgnored) {
  MapMaintenanceParams p;
  const asv_test::Scene scene = asv_test::harbourScene();
  std::vector<Eigen::Vector3f> pts, nrm;
  asv_test::sampleSurfaces(scene, 0.6f, &pts, &nrm);
  PointMap clean_map(p.map, p.map_filters);
  for (std::size_t i = 0; i < pts.size(); ++i)
    clean_map.appendRaw(pts[i], nrm[i], 0.5f, 1, 0.0, 0.0);
  clean_map.rebuildIndex();
  PointMap dirty_map = clean_map;
  asv_test::ScanPattern pattern;
  pattern.azimuth_step_rad = 0.02f;
  pattern.elevation_step_rad = 0.02f;
  const Sweep s = asv_test::castSweep(scene, {0.f, 0.f, 1.5f}, {1.f, 0.f, 1.5f}, pattern, 5.0);
  Sweep clean, dirty = s;
  for (std::size_t j = 0; j < s.points.size(); ++j) {
    if (j % 97 == 0) {
      dirty.points[j] = Eigen::Vector3f::Constant(j % 2 ? NAN : INFINITY);
      continue;
    }
    clean.points.push_back(s.points[j]);
    clean.origins.push_back(s.origins[j]);
    clean.time_offsets_s.push_back(s.time_offsets_s[j]);
  }
  clean.stamp_s = s.stamp_s;
  DynamicProbabilityUpdater updater(p.dynamic);
  const DynamicUpdateStats a = updater.update(clean, &clean_map);
  const DynamicUpdateStats b = updater.update(dirty, &dirty_map);
  EXPECT_GT(a.updated, 1000u);
  EXPECT_EQ(a.chunks, b.chunks);
  EXPECT_EQ(a.matched, b.matched);
  EXPECT_EQ(a.updated, b.updated);
  EXPECT_EQ(clean_map.pDynamic(), dirty_map.pDynamic());
  EXPECT_EQ(clean_map.lastSeen(), dirty_map.lastSeen());
  // Non-finite origins: the update completes and every probability stays in [0, 1].
  Sweep bad_origins = clean;
  for (std::size_t j = 0; j < bad_origins.origins.size(); j += 53)
    bad_origins.origins[j] = Eigen::Vector3f::Constant(NAN);
  const DynamicUpdateStats c = updater.update(bad_origins, &dirty_map);
  EXPECT_GT(c.updated, 1000u);
  for (const float q : dirty_map.pDynamic()) {
    ASSERT_TRUE(q >= 0.f && q <= 1.f) << q;
  }
}
