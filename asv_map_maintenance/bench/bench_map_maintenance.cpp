// Timing and memory of the map maintenance core (Google Benchmark; not a test).
//   ICP of a 30k-point sweep against maps of 100k and 1M points (targets <= 50 / <= 100 ms),
//   P(dynamic) update of one sweep against a 1M-point map (<= 50 ms; also through the exhaustive
//   reference path, for comparison), memory per map point with
//   all fields and the search structure (<= 100 bytes), the real car park pair (<= 150 ms), and
//   the preparation of a 1M-point map (k-d tree and every normal; compared with small_gicp by
//   tools/bench_peers.py).
// With --export_clouds=DIR it writes the synthetic clouds instead (map, sweep, ground truth: see
// exportClouds below) so that peers register the same sweep against the same map, and exits.
#include "asv_map_maintenance/dynamic_probability.h"
#include "asv_map_maintenance/icp_registration.h"
#include "asv_map_maintenance/text_cloud_io.h"
#include "test_scenes.h"

#include <asv_common/strict_config.h>
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

using namespace asv_map_maintenance;

namespace {

// Harbour surfaces sampled at a spacing that gives about `points` map points, with their exact
// normals.
void syntheticSurfaces(std::size_t target_points, std::vector<Eigen::Vector3f>* pts,
                       std::vector<Eigen::Vector3f>* nrm) {
  const asv_test::Scene scene = asv_test::harbourScene();
  const float area_m2 = 80.f * 80.f + 600.f;  // ground plus box faces (approximate)
  const float spacing = std::sqrt(area_m2 / static_cast<float>(target_points));
  asv_test::sampleSurfaces(scene, spacing, pts, nrm);
}

// The map of those points: with their exact normals, or with NaN normals (rebuildIndex() then
// computes every one, as after loading a map saved without normals). The index is not built.
std::unique_ptr<PointMap> unindexedMap(const std::vector<Eigen::Vector3f>& pts,
                                       const std::vector<Eigen::Vector3f>* nrm,
                                       const MapMaintenanceParams& p) {
  std::unique_ptr<PointMap> map(new PointMap(p.map, p.map_filters));
  map->reserve(pts.size());  // as loadMap() does: no growth slack in bytes_per_point
  const Eigen::Vector3f no_normal = Eigen::Vector3f::Constant(NAN);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    map->appendRaw(pts[i], nrm ? (*nrm)[i] : no_normal, 0.5f, 1, 0.0, 0.0);
  }
  return map;
}

std::unique_ptr<PointMap> syntheticMap(std::size_t target_points, const MapMaintenanceParams& p) {
  std::vector<Eigen::Vector3f> pts, nrm;
  syntheticSurfaces(target_points, &pts, &nrm);
  std::unique_ptr<PointMap> map = unindexedMap(pts, &nrm, p);
  map->rebuildIndex();
  return map;
}

// The prior error that sweep30k() applies to its sweep: the correct registration is its inverse.
Eigen::Isometry3d sweepPriorError() {
  Eigen::Isometry3d error = Eigen::Isometry3d::Identity();
  error.linear() = Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  error.translation() = Eigen::Vector3d(0.2, -0.15, 0.05);
  return error;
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
  asv_map_maintenance::transformSweep(sweepPriorError(), &s);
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
  // ICP's own solution against the truth (the inverse of the sweep's prior error).
  const Eigen::Isometry3d truth = sweepPriorError().inverse();
  state.counters["trans_err_cm"] = 100.0 * (r.solution.translation() - truth.translation()).norm();
  state.counters["rot_err_deg"] =
      Eigen::AngleAxisd(r.solution.linear() * truth.linear().transpose()).angle() * 180.0 / M_PI;
}
BENCHMARK(BM_IcpSweepAgainstMap)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

// Preparing the 1M-point map for registration: the k-d tree and every normal (normal_knn
// neighbours within normal_max_radius_m, MapMaintenanceParams' defaults), i.e. rebuildIndex() on
// a map whose points came without normals. Filling the map is not timed.
void BM_MapPreparation1M(benchmark::State& state) {
  const MapMaintenanceParams p;
  std::vector<Eigen::Vector3f> pts, nrm;
  syntheticSurfaces(1000000, &pts, &nrm);
  std::unique_ptr<PointMap> map;
  for (auto _ : state) {
    state.PauseTiming();
    map.reset();
    map = unindexedMap(pts, nullptr, p);
    state.ResumeTiming();
    map->rebuildIndex();
    benchmark::DoNotOptimize(map->normals().data());
  }
  state.counters["map_points"] = static_cast<double>(pts.size());
  state.counters["normal_knn"] = p.map_filters.normal_knn;
}
BENCHMARK(BM_MapPreparation1M)->Unit(benchmark::kMillisecond);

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

// --- --export_clouds=DIR ---------------------------------------------------------------------

// Writes `rows` x 3 float32 as a NumPy .npy file (format 1.0, little endian, C order).
bool writeNpy(const std::string& path, const std::vector<Eigen::Vector3f>& rows) {
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "Vector3f must be 3 packed floats");
  const std::uint16_t probe = 1;
  unsigned char first = 0;
  std::memcpy(&first, &probe, 1);
  if (first != 1) {
    std::cerr << "export_clouds: the .npy writer assumes a little-endian host\n";
    return false;
  }
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" +
                       std::to_string(rows.size()) + ", 3), }";
  // magic (6) + version (2) + header length (2) + header, padded with spaces to 64 bytes, '\n'
  const std::size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  const unsigned char preamble[8] = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0};
  out.write(reinterpret_cast<const char*>(preamble), sizeof(preamble));
  const unsigned char length[2] = {static_cast<unsigned char>(header.size() & 0xff),
                                   static_cast<unsigned char>(header.size() >> 8)};
  out.write(reinterpret_cast<const char*>(length), sizeof(length));
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  out.write(reinterpret_cast<const char*>(rows.data()),
            static_cast<std::streamsize>(rows.size() * sizeof(Eigen::Vector3f)));
  out.close();
  if (!out) {
    std::cerr << "export_clouds: cannot write " << path << "\n";
    return false;
  }
  return true;
}

// The clouds of BM_IcpSweepAgainstMap/1000000 and BM_MapPreparation1M, for the peers
// (tools/bench_peers.py), in DIR:
//   map_points.npy       N x 3 float32 [m]: the 1M-point map
//   map_normals.npy      N x 3 float32: the exact surface normals that map holds (what ICP uses)
//   map_normals_estimated.npy  N x 3 float32: the normals rebuildIndex() computes for the same
//                        points given without normals (BM_MapPreparation1M's result)
//   sweep_points.npy     M x 3 float32 [m]: the 30k sweep as passed to registerPoints
//   sweep_truth.txt      4 x 4: the correct registration (maps the sweep onto the map), the
//                        inverse of the prior error sweep30k() applies
int exportClouds(const std::string& dir) {
  if (dir.empty()) {
    std::cerr << "export_clouds: empty directory (--export_clouds=DIR)\n";
    return 2;
  }
  const MapMaintenanceParams p;
  const auto map = syntheticMap(1000000, p);
  std::vector<Eigen::Vector3f> pts, nrm;
  syntheticSurfaces(1000000, &pts, &nrm);
  const auto estimated = unindexedMap(pts, nullptr, p);
  estimated->rebuildIndex();
  if (estimated->positions() != map->positions()) {
    std::cerr << "export_clouds: the maps with and without normals hold different points\n";
    return 1;
  }
  const Sweep s = sweep30k();
  if (!writeNpy(dir + "/map_points.npy", map->positions()) ||
      !writeNpy(dir + "/map_normals.npy", map->normals()) ||
      !writeNpy(dir + "/map_normals_estimated.npy", estimated->normals()) ||
      !writeNpy(dir + "/sweep_points.npy", s.points)) {
    return 1;
  }
  const Eigen::Matrix4d truth = sweepPriorError().inverse().matrix();
  std::ofstream out(dir + "/sweep_truth.txt", std::ios::trunc);
  out << "# correct registration of sweep_points.npy onto map_points.npy (4 x 4, map <- sweep):\n"
      << "# the inverse of the prior error applied by sweep30k() in bench_map_maintenance.cpp\n";
  char line[160];
  for (int r = 0; r < 4; ++r) {
    std::snprintf(line, sizeof(line), "%.17g %.17g %.17g %.17g\n", truth(r, 0), truth(r, 1),
                  truth(r, 2), truth(r, 3));
    out << line;
  }
  out.close();
  if (!out) {
    std::cerr << "export_clouds: cannot write " << dir << "/sweep_truth.txt\n";
    return 1;
  }
  std::cout << "export_clouds: " << map->size() << " map points, " << s.points.size()
            << " sweep points -> " << dir << "\n";
  return 0;
}

}  // namespace

// BENCHMARK_MAIN's behaviour, plus --export_clouds=DIR (writes the clouds, runs no benchmark).
int main(int argc, char** argv) {
  const std::string export_flag = "--export_clouds=";
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], export_flag.c_str(), export_flag.size()) == 0) {
      return exportClouds(std::string(argv[i] + export_flag.size()));
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
