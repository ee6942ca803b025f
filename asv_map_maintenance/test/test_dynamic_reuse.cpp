// The updater keeps its per-point scratch between sweeps and resets only the range a sweep
// touched: one updater used across a growing, a cleared and a reloaded map must give exactly the
// results of a fresh updater for every sweep (probabilities, counts, times and statistics).
#include "asv_map_maintenance/dynamic_probability.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <random>

using namespace asv_map_maintenance;

namespace {

Sweep sweepAt(const asv_test::Scene& scene, const Eigen::Vector3f& start, unsigned seed,
              double stamp_s) {
  asv_test::ScanPattern pattern;
  pattern.seed = seed;
  pattern.azimuth_step_rad = 0.0113f;
  pattern.range_noise_m = 0.01f;
  return asv_test::castSweep(scene, start, start + Eigen::Vector3f(1.2f, 0.4f, 0.f), pattern,
                             stamp_s);
}

void expectSame(const DynamicUpdateStats& a, const DynamicUpdateStats& b, int step) {
  EXPECT_EQ(a.chunks, b.chunks) << "step " << step;
  EXPECT_EQ(a.matched, b.matched) << "step " << step;
  EXPECT_EQ(a.updated, b.updated) << "step " << step;
  EXPECT_EQ(a.occluded, b.occluded) << "step " << step;
  EXPECT_EQ(a.confirmed, b.confirmed) << "step " << step;
  EXPECT_EQ(a.latched, b.latched) << "step " << step;
}

}  // namespace

TEST(DynamicReuse, ReusedUpdaterEqualsFreshUpdaterAcrossGrowingClearedAndSmallerMaps) {
  MapMaintenanceParams p;
  const asv_test::Scene scene = asv_test::harbourScene();
  PointMap reused_map(p.map, p.map_filters), fresh_map(p.map, p.map_filters);
  DynamicProbabilityUpdater reused(p.dynamic);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> uni(-1.f, 1.f);
  std::size_t total_updates = 0;
  for (int step = 0; step < 8; ++step) {
    const Eigen::Vector3f start(5.f * uni(rng), 5.f * uni(rng), 1.5f);
    const Sweep s = sweepAt(scene, start, 500 + step, 10.0 * (step + 1));
    if (step == 5) {  // a smaller map replaces the big one (as after load_map or reset)
      reused_map.clear();
      fresh_map.clear();
    }
    if (step > 0) {
      const DynamicUpdateStats a = reused.update(s, &reused_map);
      DynamicProbabilityUpdater fresh(p.dynamic);
      const DynamicUpdateStats b = fresh.update(s, &fresh_map);
      expectSame(a, b, step);
      total_updates += a.updated;
      ASSERT_EQ(reused_map.pDynamic(), fresh_map.pDynamic()) << "step " << step;
      ASSERT_EQ(reused_map.observations(), fresh_map.observations()) << "step " << step;
      ASSERT_EQ(reused_map.lastSeen(), fresh_map.lastSeen()) << "step " << step;
    }
    // The map grows between sweeps (new points, sometimes indexed, sometimes pending).
    reused_map.addPoints(s.points, s.stamp_s, p.dynamic.prior_dynamic);
    fresh_map.addPoints(s.points, s.stamp_s, p.dynamic.prior_dynamic);
    if (step % 2 == 0) {
      reused_map.rebuildIndex();
      fresh_map.rebuildIndex();
    }
  }
  std::printf("[reuse] %zu map points at the end, %zu updates compared\n", reused_map.size(),
              total_updates);
  EXPECT_GT(total_updates, 20000u);  // the comparison covers real work
}
