// Timing of one session smoothing (solve + covariance of a, every p_k and g_k) against its
// length. Not a test: run bench_asv_map_anchoring by hand.
#include <benchmark/benchmark.h>

#include "asv_common/strict_config.h"
#include "synthetic_session.h"

namespace am = asv_map_anchoring;

static void BM_SmoothSession(benchmark::State& state) {
  am::test::SyntheticConfig cfg;
  cfg.duration_s = static_cast<double>(state.range(0));
  cfg.registration_gaps_s = {{0.2 * cfg.duration_s, 0.33 * cfg.duration_s}};
  const am::test::SyntheticSession s =
      am::test::simulateSession(cfg, Eigen::Vector3d(1.0, -0.5, 0.2), 5);
  asv_common::StrictConfig c =
      asv_common::StrictConfig::fromFile(ASV_MAP_ANCHORING_CONFIG_DIR "/anchor_smoother.yaml");
  const am::SmootherParams p = am::readSmootherParams(&c);
  c.finish();
  for (auto _ : state) benchmark::DoNotOptimize(am::smoothSession(s.input, p));
  state.SetLabel(std::to_string(s.input.gps.size()) + " fixes, " +
                 std::to_string(s.input.registrations.size()) + " registrations");
}
BENCHMARK(BM_SmoothSession)->Arg(300)->Arg(600)->Arg(1800)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
