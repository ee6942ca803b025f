// How long ten simulated minutes of the default windy mission take (no laser); target < 10 s.
#include <benchmark/benchmark.h>

#include <string>

#include "asv_simulation/scenario.h"
#include "asv_simulation/simulator.h"

namespace {

using namespace asv_simulation;

/// Counts samples without storing them, so the figure is the simulator's, not a container's.
class CountingSink : public SampleSink {
 public:
  void onImu(const ImuSample&) override { ++count; }
  void onCompass(const CompassSample&) override { ++count; }
  void onGps(const GpsSample&) override { ++count; }
  void onThrusterCommand(const ThrusterCommandSample&) override { ++count; }
  void onPrism(const PrismSample&) override { ++count; }
  void onGroundTruth(const GroundTruthSample&) override { ++count; }
  void onLaserScan(const LaserScanSample&) override { ++count; }
  void onEncoder(const EncoderSample&) override { ++count; }
  long count = 0;
};

void simulateTenMinutes(benchmark::State& state, const std::string& scenario_file, bool laser) {
  Scenario scenario = loadScenarioFile(std::string(ASV_SCENARIO_DIR) + "/" + scenario_file);
  scenario.laser.enabled = laser;
  long samples = 0;
  for (auto _ : state) {
    Simulator simulator(scenario);
    CountingSink sink;
    simulator.run(600.0, &sink);
    samples = sink.count;
    benchmark::DoNotOptimize(simulator.state().position_map_m);
  }
  state.counters["samples"] = static_cast<double>(samples);
  state.counters["sim_s_per_wall_s"] =
      benchmark::Counter(600.0, benchmark::Counter::kIsIterationInvariantRate);
}

// Target: < 10 s for ten simulated minutes without the laser.
void BM_TenMinutesWindyWavesNoLaser(benchmark::State& state) {
  simulateTenMinutes(state, "windy_waves.yaml", false);
}
void BM_TenMinutesCalmDayNoLaser(benchmark::State& state) {
  simulateTenMinutes(state, "calm_day.yaml", false);
}
void BM_TenMinutesDriftNoLaser(benchmark::State& state) {
  simulateTenMinutes(state, "drift.yaml", false);
}
// With the nodding laser: 1081 beams at 40 Hz ray-cast against the shore scene.
void BM_TenMinutesWindyWavesWithLaser(benchmark::State& state) {
  simulateTenMinutes(state, "windy_waves.yaml", true);
}

BENCHMARK(BM_TenMinutesWindyWavesNoLaser)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_TenMinutesCalmDayNoLaser)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_TenMinutesDriftNoLaser)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_TenMinutesWindyWavesWithLaser)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
