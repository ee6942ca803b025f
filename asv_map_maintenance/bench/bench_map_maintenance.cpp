// Timing and memory of the map maintenance core (Google Benchmark; not a test).
//   ICP of a 30k-point sweep against maps of 100k and 1M points (targets <= 50 / <= 100 ms),
//   P(dynamic) update of one sweep against a 1M-point map (<= 50 ms; also through the exhaustive
//   reference path, for comparison), memory per map point with
//   all fields and the search structure (<= 100 bytes), the real car park pair (<= 150 ms).
#include "asv_map_maintenance/dynamic_probability.h"
#include "asv_map_maintenance/icp_registration.h"
#include "asv_map_maintenance/text_cloud_io.h"
#include "test_scenes.h"

#include <asv_common/strict_config.h>
#include <benchmark/benchmark.h>

#include <fstream>
#include <memory>

using namespace asv_map_maintenance;

namespace {

// Harbour surfaces sampled at a spacing that gives about `points` map points.
std::unique_ptr<PointMap> syntheticMap(std::size_t target_points, const MapMaintenanceParams& p) {
  const asv_test::Scene scene = asv_test::harbourScene();
  const float area_m2 = 80.f * 80.f + 600.f;  // ground plus box faces (approximate)
  const float spacing = std::sqrt(area_m2 / static_cast<float>(target_points));
  std::vector<Eigen::Vector3f> pts, nrm;
  asv_test::sampleSurfaces(scene, spacing, &pts, &nrm);
  std::unique_ptr<PointMap> map(new PointMap(p.map, p.map_filters));
  map->reserve(pts.size());  // as loadMap() does: no growth slack in bytes_per_point
  for (std::size_t i = 0; i < pts.size(); ++i) map->appendRaw(pts[i], nrm[i], 0.5f, 1, 0.0, 0.0);
  map->rebuildIndex();
  return map;
}

// A 30k-point sweep from a boat moving 1 m during the sweep, displaced by a prior error; with
// `rays`, its beams without return (the sky beyond 40 m) as well.
Sweep sweep30k(bool rays = false) {
  asv_test::ScanPattern pattern;
  pattern.azimuth_step_rad = 0.0105f;
  pattern.elevation_step_rad = 0.0115f;
  pattern.range_noise_m = 0.01f;
  pattern.keep_misses = rays;
  Sweep s = asv_test::castSweep(asv_test::harbourScene(), {0.f, 0.f, 1.5f}, {1.f, 0.f, 1.5f},
                                pattern, 100.0);
  s.points.resize(std::min<std::size_t>(s.points.size(), 30000));
  s.origins.resize(s.points.size());
  s.time_offsets_s.resize(s.points.size());
  Eigen::Isometry3d error = Eigen::Isometry3d::Identity();
  error.linear() = Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  error.translation() = Eigen::Vector3d(0.2, -0.15, 0.05);
  asv_map_maintenance::transformSweep(error, &s);
  return s;
}

void BM_IcpSweepAgainstMap(benchmark::State& state) {
  const MapMaintenanceParams p;
  const auto map = syntheticMap(static_cast<std::size_t>(state.range(0)), p);
  const Sweep s = sweep30k();
  IcpRegistration icp(p.reading_filters, p.icp);
  RegistrationResult r;
  for (auto _ : state) {
    r = icp.registerPoints(s.points, *map, Eigen::Isometry3d::Identity(), Eigen::Vector3d::Zero());
    benchmark::DoNotOptimize(r.transform);
  }
  state.counters["map_points"] = static_cast<double>(map->size());
  state.counters["sweep_points"] = static_cast<double>(s.points.size());
  state.counters["icp_points"] = static_cast<double>(r.reading_points);
  state.counters["iterations"] = r.iterations;
  state.counters["accepted"] = r.accepted;
}
BENCHMARK(BM_IcpSweepAgainstMap)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

// One dynamic update of `readings` against the 1M-point map per iteration.
void runDynamicUpdates(benchmark::State& state, const Sweep& readings,
                       DynamicRule rule = DynamicRule::kPersistence) {
  MapMaintenanceParams p;
  p.dynamic.rule = rule;
  const auto map = syntheticMap(1000000, p);
  DynamicProbabilityUpdater updater(p.dynamic);
  DynamicUpdateStats st;
  for (auto _ : state) {
    st = updater.update(readings, map.get());
    benchmark::DoNotOptimize(map->pDynamic().data());
  }
  state.counters["map_points"] = static_cast<double>(map->size());
  state.counters["readings"] = static_cast<double>(readings.points.size());
  state.counters["chunks"] = static_cast<double>(st.chunks);
  state.counters["updated"] = static_cast<double>(st.updated);
  // Memory per map point: all fields + k-d tree + the updater's per-point scratch.
  state.counters["bytes_per_point"] =
      static_cast<double>(map->memoryBytes() + updater.scratchBytes()) / map->size();
}

void BM_DynamicUpdate1M(benchmark::State& state) {
  runDynamicUpdates(state, sweep30k());
}
BENCHMARK(BM_DynamicUpdate1M)->Unit(benchmark::kMillisecond);

// The same under the reference rule (dynamic.rule: pomerleau2014): the persistence rule's own cost
// (its record and the posterior per updated point) is the difference.
void BM_DynamicUpdate1MReferenceRule(benchmark::State& state) {
  runDynamicUpdates(state, sweep30k(), DynamicRule::kPomerleau2014);
}
BENCHMARK(BM_DynamicUpdate1MReferenceRule)->Unit(benchmark::kMillisecond);

// The same sweep with its rays without return as readings, as MapMaintainer passes them
// (dynamic.use_no_return_rays): the cost of the free-space evidence.
void BM_DynamicUpdate1MWithRaysWithoutReturn(benchmark::State& state) {
  const Sweep with_rays = sweep30k(true);
  runDynamicUpdates(
      state, withNoReturnReadings(with_rays, MapMaintenanceParams().dynamic.no_return_range_m));
  state.counters["rays"] = static_cast<double>(with_rays.no_return_ends.size());
}
BENCHMARK(BM_DynamicUpdate1MWithRaysWithoutReturn)->Unit(benchmark::kMillisecond);

// The same update through the exhaustive reference path (every chunk visits every map point in
// reach): what update() saves by its voxel index.
void BM_DynamicUpdate1MExhaustive(benchmark::State& state) {
  const MapMaintenanceParams p;
  const auto map = syntheticMap(1000000, p);
  Sweep s = sweep30k();
  DynamicProbabilityUpdater updater(p.dynamic);
  DynamicUpdateStats st;
  for (auto _ : state) {
    st = updater.updateExhaustive(s, map.get());
    benchmark::DoNotOptimize(map->pDynamic().data());
  }
  state.counters["map_points"] = static_cast<double>(map->size());
  state.counters["updated"] = static_cast<double>(st.updated);
}
BENCHMARK(BM_DynamicUpdate1MExhaustive)->Unit(benchmark::kMillisecond);

void BM_CarPark401Onto400(benchmark::State& state) {
  const std::string shared = asv_test::sharedDir();
  std::ifstream probe(shared + "/data/real/car_cloud400.csv");
  if (shared.empty() || !probe) {
    state.SkipWithError("real data folder absent (set ASV_SHARED_DIR)");
    return;
  }
  auto config =
      asv_common::StrictConfig::fromFile(std::string(ASV_PACKAGE_DIR) + "/config/car_park.yaml");
  const MapMaintenanceParams p = readParams(&config);
  readNodeParams(&config);
  config.finish();
  const TextCloud reference = loadTextCloud(shared + "/data/real/car_cloud400.csv");
  const TextCloud reading = loadTextCloud(shared + "/data/real/car_cloud401.csv");
  PointMap map(p.map, p.map_filters);
  for (const auto& q : reference.points)
    map.appendRaw(q, Eigen::Vector3f::Constant(NAN), 0.5f, 1, 0, 0);
  map.rebuildIndex();
  IcpRegistration icp(p.reading_filters, p.icp);
  RegistrationResult r;
  for (auto _ : state) {
    r = icp.registerPoints(reading.points, map, Eigen::Isometry3d::Identity(),
                           Eigen::Vector3d::Zero());
    benchmark::DoNotOptimize(r.transform);
  }
  Eigen::Matrix4d gt;
  gt << 0.981715, 0.169605, -0.0864239, 0.0614127, -0.152902, 0.973034, 0.172703, 0.191433,
      0.113385, -0.15633, 0.981175, -0.0338571, 0, 0, 0, 1;  // carCloudList.csv, car_cloud401
  Eigen::Isometry3d truth(gt);
  state.counters["trans_err_cm"] = 100.0 * (r.solution.translation() - truth.translation()).norm();
  state.counters["rot_err_deg"] =
      Eigen::AngleAxisd(r.solution.linear() * truth.linear().transpose()).angle() * 180.0 / M_PI;
  state.counters["iterations"] = r.iterations;
}
BENCHMARK(BM_CarPark401Onto400)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
