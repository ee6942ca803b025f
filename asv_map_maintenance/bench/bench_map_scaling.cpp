// Scaling series of the map maintenance core (Google Benchmark timings; not a test): for map sizes
// of 10k to 10M points, the ICP registration of a 30k-point sweep, one P(dynamic) update with that
// sweep, and the peak resident memory. Each size runs in a fresh child process so that its VmHWM
// is its own. Two map layouts:
//   dense  the harbour scene (80 m x 80 m of ground, sheds, pier posts) sampled ever more finely:
//          every point lies within reach of the sweep (worst case, as bench_asv_map_maintenance);
//   shore  beyond 1M points, more 80 m harbour tiles along the shore at the 1M spacing (8.4 cm,
//          near the 10 cm new-point distance): a map that grows by extent, as it does on the lake.
// Prints a table and writes a CSV (plot it with scripts/plot_scaling.py).
//
//   bench_asv_map_maintenance_scaling [--csv FILE] [--sizes 10000,100000,...]
//                                     [--layouts dense,shore] [--min-time SECONDS]
#include "asv_map_maintenance/dynamic_probability.h"
#include "asv_map_maintenance/icp_registration.h"
#include "asv_map_maintenance/map_io.h"
#include "test_scenes.h"

#include <benchmark/benchmark.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

using namespace asv_map_maintenance;

namespace {

// Ground plus box faces of one harbour tile [m^2] (as bench_map_maintenance.cpp).
constexpr float kTileAreaM2 = 80.f * 80.f + 600.f;
constexpr float kTileLengthM = 80.f;               // [m] tiles abut along x
constexpr std::size_t kShoreTilePoints = 1000000;  // [-] target points of one shore tile

struct Measurement {
  int ok = 0;
  char layout[8] = {0};
  double target_points = 0;
  double map_points = 0;
  double tiles = 0;
  double spacing_m = 0;
  double build_s = 0;              // [s] wall time to sample the map and build its k-d tree
  double icp_ms = 0;               // [ms] CPU time of one registration (best of 3 repetitions)
  double icp_iterations = 0;       // [-]
  double icp_accepted = 0;         // [-] 1 when the registration was accepted
  double icp_error_cm = 0;         // [cm] translation error of the registration vs the known offset
  double icp_error_deg = 0;        // [deg] rotation error of the registration
  double dynamic_ms = 0;           // [ms] CPU time of one P(dynamic) update (best of 3)
  double dynamic_updated = 0;      // [-] map points updated by the sweep
  double map_bytes_per_point = 0;  // [B] map fields + k-d tree + updater scratch
  double peak_rss_mb = 0;          // [MiB] VmHWM of the child process
};

double vmHwmMiB() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.compare(0, 6, "VmHWM:") == 0) return std::atof(line.c_str() + 6) / 1024.0;  // kB
  }
  return NAN;
}

// The sweep of bench_map_maintenance.cpp: 30k points from a boat moving 1 m, displaced by a prior
// error of (0.2, -0.15, 0.05) m and 0.02 rad of yaw that the registration must undo.
Sweep sweep30k(Eigen::Isometry3d* error) {
  asv_test::ScanPattern pattern;
  pattern.azimuth_step_rad = 0.0105f;
  pattern.elevation_step_rad = 0.0115f;
  pattern.range_noise_m = 0.01f;
  Sweep s = asv_test::castSweep(asv_test::harbourScene(), {0.f, 0.f, 1.5f}, {1.f, 0.f, 1.5f},
                                pattern, 100.0);
  s.points.resize(std::min<std::size_t>(s.points.size(), 30000));
  s.origins.resize(s.points.size());
  s.time_offsets_s.resize(s.points.size());
  *error = Eigen::Isometry3d::Identity();
  error->linear() = Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  error->translation() = Eigen::Vector3d(0.2, -0.15, 0.05);
  asv_map_maintenance::transformSweep(*error, &s);
  return s;
}

std::unique_ptr<PointMap> buildMap(const std::string& layout, std::size_t target,
                                   const MapMaintenanceParams& p, Measurement* out) {
  std::size_t tiles = 1;
  float spacing = std::sqrt(kTileAreaM2 / static_cast<float>(target));
  if (layout == "shore" && target > kShoreTilePoints) {
    tiles = static_cast<std::size_t>(
        std::lround(static_cast<double>(target) / static_cast<double>(kShoreTilePoints)));
    spacing = std::sqrt(kTileAreaM2 / static_cast<float>(kShoreTilePoints));
  }
  std::vector<Eigen::Vector3f> pts, nrm;
  asv_test::sampleSurfaces(asv_test::harbourScene(), spacing, &pts, &nrm);
  std::unique_ptr<PointMap> map(new PointMap(p.map, p.map_filters));
  map->reserve(tiles * pts.size());  // as loadMap() does: no growth slack in the figures
  for (std::size_t t = 0; t < tiles; ++t) {
    // Tiles 0, +1, -1, +2, ...: the sweep's tile in the middle of the shore.
    const long k = t % 2 ? static_cast<long>(t / 2 + 1) : -static_cast<long>(t / 2);
    const Eigen::Vector3f offset(kTileLengthM * static_cast<float>(k), 0.f, 0.f);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      map->appendRaw(pts[i] + offset, nrm[i], 0.5f, 1, 0.0, 0.0);
    }
  }
  map->rebuildIndex();
  out->tiles = static_cast<double>(tiles);
  out->spacing_m = spacing;
  return map;
}

// Console output as usual, and the smallest CPU time per iteration over the repetitions of each
// benchmark (the machine is shared: the minimum is the least disturbed figure).
class CollectingReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration || r.error_occurred) continue;
      const std::string name = r.benchmark_name();
      double& best = name.compare(0, 3, "icp") == 0 ? icp_ms : dynamic_ms;
      best = std::isnan(best) ? r.GetAdjustedCPUTime() : std::min(best, r.GetAdjustedCPUTime());
    }
    ConsoleReporter::ReportRuns(runs);
  }
  double icp_ms = NAN;
  double dynamic_ms = NAN;
};

Measurement measure(const std::string& layout, std::size_t target, double min_time_s) {
  Measurement m;
  std::snprintf(m.layout, sizeof(m.layout), "%s", layout.c_str());
  m.target_points = static_cast<double>(target);
  const MapMaintenanceParams p;
  const auto t0 = std::chrono::steady_clock::now();
  const auto map = buildMap(layout, target, p, &m);
  m.build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  m.map_points = static_cast<double>(map->size());
  Eigen::Isometry3d error;
  const Sweep sweep = sweep30k(&error);
  IcpRegistration icp(p.reading_filters, p.icp);
  DynamicProbabilityUpdater updater(p.dynamic);
  RegistrationResult reg;
  DynamicUpdateStats dyn;
  const std::string tag = "/" + layout + "/" + std::to_string(map->size());
  benchmark::RegisterBenchmark(("icp_30k_sweep" + tag).c_str(),
                               [&](benchmark::State& state) {
                                 for (auto _ : state) {
                                   reg = icp.registerPoints(sweep.points, *map,
                                                            Eigen::Isometry3d::Identity(),
                                                            Eigen::Vector3d::Zero());
                                   benchmark::DoNotOptimize(reg.transform);
                                 }
                               })
      ->Unit(benchmark::kMillisecond)
      ->MinTime(min_time_s)
      ->Repetitions(3);
  benchmark::RegisterBenchmark(("dynamic_update" + tag).c_str(),
                               [&](benchmark::State& state) {
                                 for (auto _ : state) {
                                   dyn = updater.update(sweep, map.get());
                                   benchmark::DoNotOptimize(map->pDynamic().data());
                                 }
                               })
      ->Unit(benchmark::kMillisecond)
      ->MinTime(min_time_s)
      ->Repetitions(3);
  CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  if (std::isnan(reporter.icp_ms) || std::isnan(reporter.dynamic_ms)) return m;
  m.icp_ms = reporter.icp_ms;
  m.dynamic_ms = reporter.dynamic_ms;
  m.icp_iterations = reg.iterations;
  m.icp_accepted = reg.accepted ? 1.0 : 0.0;
  // The registration maps the displaced reading back: its transform should undo `error`.
  m.icp_error_cm = 100.0 * (reg.transform * error).translation().norm();
  m.icp_error_deg = Eigen::AngleAxisd((reg.transform * error).linear()).angle() * 180.0 / M_PI;
  m.dynamic_updated = static_cast<double>(dyn.updated);
  m.map_bytes_per_point =
      static_cast<double>(map->memoryBytes() + updater.scratchBytes()) / m.map_points;
  m.peak_rss_mb = vmHwmMiB();
  m.ok = 1;
  return m;
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

int usage(const char* self, const std::string& problem) {
  std::fprintf(stderr,
               "%s: %s\nusage: %s [--csv FILE] [--sizes N,N,...] [--layouts dense,shore] "
               "[--min-time SECONDS]\n",
               self, problem.c_str(), self);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string csv_path = "map_scaling.csv";
  std::vector<std::size_t> sizes = {10000, 100000, 1000000, 3000000, 10000000};
  std::vector<std::string> layouts = {"dense", "shore"};
  double min_time_s = 0.5;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--csv" && has_value) {
      csv_path = argv[++i];
    } else if (arg == "--sizes" && has_value) {
      sizes.clear();
      for (const std::string& s : split(argv[++i])) {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (*end != '\0' || !(v >= 1000 && v <= 5e7)) {
          return usage(argv[0], "map size '" + s + "' is not a number in [1000, 5e7]");
        }
        sizes.push_back(static_cast<std::size_t>(v));
      }
    } else if (arg == "--layouts" && has_value) {
      layouts = split(argv[++i]);
      for (const std::string& l : layouts) {
        if (l != "dense" && l != "shore") return usage(argv[0], "unknown layout '" + l + "'");
      }
    } else if (arg == "--min-time" && has_value) {
      min_time_s = std::atof(argv[++i]);
      if (!(min_time_s > 0.0 && min_time_s < 60.0)) return usage(argv[0], "bad --min-time");
    } else if (arg.compare(0, 12, "--benchmark_") == 0) {
      // make bench passes Google Benchmark flags to every bench_*: not meaningful here.
      std::fprintf(stderr, "%s: ignoring %s\n", argv[0], arg.c_str());
    } else {
      return usage(argv[0], "unknown argument '" + arg + "'");
    }
  }
  if (sizes.empty() || layouts.empty()) return usage(argv[0], "nothing to run");

  std::vector<Measurement> rows;
  for (const std::string& layout : layouts) {
    for (const std::size_t size : sizes) {
      // The shore layout differs from the dense one only beyond one tile (1M: the same map).
      if (layout == "shore" && size < kShoreTilePoints) continue;
      std::fflush(stdout);
      int pipe_fd[2];
      if (::pipe(pipe_fd) != 0) {
        std::perror("pipe");
        return 1;
      }
      const pid_t child = ::fork();
      if (child < 0) {
        std::perror("fork");
        return 1;
      }
      if (child == 0) {
        ::close(pipe_fd[0]);
        int bench_argc = 1;
        char* bench_argv[] = {argv[0], nullptr};
        benchmark::Initialize(&bench_argc, bench_argv);
        const Measurement m = measure(layout, size, min_time_s);
        const bool sent = ::write(pipe_fd[1], &m, sizeof(m)) == static_cast<ssize_t>(sizeof(m));
        std::fflush(stdout);
        ::_exit(sent && m.ok ? 0 : 1);
      }
      ::close(pipe_fd[1]);
      Measurement m;
      const bool got = ::read(pipe_fd[0], &m, sizeof(m)) == static_cast<ssize_t>(sizeof(m));
      ::close(pipe_fd[0]);
      int status = 0;
      ::waitpid(child, &status, 0);
      if (!got || !m.ok || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::fprintf(stderr, "scaling: %s %zu failed (status %d)\n", layout.c_str(), size, status);
        m = Measurement();
        std::snprintf(m.layout, sizeof(m.layout), "%s", layout.c_str());
        m.target_points = static_cast<double>(size);
      }
      rows.push_back(m);
    }
  }

  std::printf("\n%-6s %10s %5s %9s %8s %9s %5s %7s %7s %8s %11s %8s %10s\n", "layout", "map_points",
              "tiles", "spacing_m", "build_s", "icp_ms", "iter", "icp_cm", "icp_deg", "dyn_ms",
              "dyn_updated", "B/point", "peak_MiB");
  std::ostringstream csv;
  csv << "layout,target_points,map_points,tiles,spacing_m,build_s,icp_ms,icp_iterations,"
         "icp_accepted,icp_error_cm,icp_error_deg,dynamic_ms,dynamic_updated,"
         "bytes_per_point,peak_rss_mib,ok\n";
  for (const Measurement& m : rows) {
    std::printf(
        "%-6s %10.0f %5.0f %9.4f %8.2f %9.2f %5.0f %7.2f %7.3f %8.2f %11.0f %8.1f %10.1f%s\n",
        m.layout, m.map_points, m.tiles, m.spacing_m, m.build_s, m.icp_ms, m.icp_iterations,
        m.icp_error_cm, m.icp_error_deg, m.dynamic_ms, m.dynamic_updated, m.map_bytes_per_point,
        m.peak_rss_mb, m.ok ? "" : "  FAILED");
    char line[512];
    std::snprintf(line, sizeof(line),
                  "%s,%.0f,%.0f,%.0f,%.5f,%.3f,%.3f,%.0f,%.0f,%.3f,%.4f,%.3f,%.0f,%.2f,%.1f,%d\n",
                  m.layout, m.target_points, m.map_points, m.tiles, m.spacing_m, m.build_s,
                  m.icp_ms, m.icp_iterations, m.icp_accepted, m.icp_error_cm, m.icp_error_deg,
                  m.dynamic_ms, m.dynamic_updated, m.map_bytes_per_point, m.peak_rss_mb, m.ok);
    csv << line;
  }
  try {
    writeFileAtomically(csv_path, csv.str());
  } catch (const MapIoError& e) {
    std::fprintf(stderr, "scaling: %s\n", e.what());
    return 1;
  }
  std::printf("CSV written to %s\n", csv_path.c_str());
  for (const Measurement& m : rows) {
    if (!m.ok) return 1;
  }
  return 0;
}
