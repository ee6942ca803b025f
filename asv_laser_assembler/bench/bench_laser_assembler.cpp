// Time per 1081-beam scan with per-beam encoder and pose interpolation (target <= 50 us;
// laser_geometry + tf2 needs 60-120 us while looking up only two poses). The simulated scans
// hit the wall and the pole with ~400 of their 1081 beams within range (counter points_per_scan;
// the others see nothing: rays without return). bench_laser_geometry_peer runs laser_geometry on
// the same scans (tools/bench_peers.py compares the two). Run: bench_laser_assembler
#include <algorithm>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "analytic_scene.h"
#include "asv_laser_assembler/laser_assembler.h"

namespace {

using asv_laser_assembler::LaserAssembler;
namespace test = asv_laser_assembler::test;

// Pose samples every 2.5 ms (what the nodelet samples from TF) and encoder at 100 Hz; with or
// without the beams without return kept as free-space rays (scan.no_return_rays).
void assembleScans(benchmark::State& state, bool no_return_rays) {
  test::Simulator sim;
  asv_laser_assembler::AssemblerConfig config = sim.calibration;
  config.min_sweep_points = 1;
  config.no_return_rays = no_return_rays;
  const int num_scans = 400;  // 10 s of scans, replayed over and over
  std::vector<test::SimulatedScan> scans;
  for (int k = 0; k < num_scans; ++k) scans.push_back(sim.scan(k * sim.scan_period));
  LaserAssembler assembler(config);
  double offset = 0.0;  // [s] replays shift in time so that stamps keep increasing
  const auto feed = [&](double t0, double t1) {
    for (double t = t0; t < t1; t += 0.0025) {
      assembler.addPoseSample(t + offset, sim.motion.position(t), sim.motion.attitude(t));
    }
    for (double t = t0; t < t1; t += 0.01) {
      const double te = t + config.encoder_time_offset;
      assembler.addEncoderSample(te + offset, sim.encoderReading(te));
    }
  };
  feed(-0.05, num_scans * sim.scan_period + 0.05);
  int k = 0;
  std::size_t points = 0, rays = 0;
  for (auto _ : state) {
    asv_laser_assembler::ScanView view =
        scans[k].view(sim.angle_min, sim.angle_increment, sim.time_increment);
    view.stamp += offset;
    benchmark::DoNotOptimize(assembler.addScan(view));
    if (++k == num_scans) {
      state.PauseTiming();
      points += assembler.counters().points_assembled;
      rays += assembler.counters().beams_no_return;
      assembler.flush();
      std::vector<asv_laser_assembler::Sweep> left = assembler.takeSweeps();
      assembler = LaserAssembler(config);
      for (asv_laser_assembler::Sweep& sweep : left) assembler.recycle(std::move(sweep));
      k = 0;
      offset += num_scans * sim.scan_period + 1.0;
      feed(-0.05, num_scans * sim.scan_period + 0.05);
      state.ResumeTiming();
    }
    if (assembler.pendingPoints() > 2000000 || k % 100 == 0) {
      // Handed back as the nodelet does once it has copied them into messages (and as the
      // laser_geometry peer reuses its output cloud): the sweeps refill these vectors instead of
      // faulting in fresh pages, whose cost depends on the allocator's state.
      state.PauseTiming();
      for (asv_laser_assembler::Sweep& sweep : assembler.takeSweeps()) {
        assembler.recycle(std::move(sweep));
      }
      state.ResumeTiming();
    }
  }
  points += assembler.counters().points_assembled;
  rays += assembler.counters().beams_no_return;
  const double scans_done = std::max(1.0, static_cast<double>(state.iterations()));
  state.counters["beams_per_scan"] = sim.num_beams;
  state.counters["points_per_scan"] = static_cast<double>(points) / scans_done;
  state.counters["no_return_rays_per_scan"] = static_cast<double>(rays) / scans_done;
  state.SetItemsProcessed(state.iterations() * sim.num_beams);
}

void BM_AssembleScan1081(benchmark::State& state) {
  assembleScans(state, true);
}
BENCHMARK(BM_AssembleScan1081)->Unit(benchmark::kMicrosecond);

// The same without the rays without return (scan.no_return_rays false; setNoReturnRaysWanted
// (false), what the nodelet does without a subscriber to them, takes the same path): the cloud
// alone, what laser_geometry produces.
void BM_AssembleScan1081WithoutRays(benchmark::State& state) {
  assembleScans(state, false);
}
BENCHMARK(BM_AssembleScan1081WithoutRays)->Unit(benchmark::kMicrosecond);

// For scale: the same per-beam model evaluated the straightforward way (buffer lookups, Eigen
// slerp, AngleAxis and four Isometry3d products per beam), which the recurrence replaces.
void BM_ReferencePerBeamChain1081(benchmark::State& state) {
  test::Simulator sim;
  const asv_laser_assembler::AssemblerConfig config = sim.calibration;
  LaserAssembler buffers(config);
  for (double t = -0.05; t < 1.05; t += 0.0025) {
    buffers.addPoseSample(t, sim.motion.position(t), sim.motion.attitude(t));
  }
  for (double t = -0.05; t < 1.05; t += 0.01) {
    buffers.addEncoderSample(t + config.encoder_time_offset,
                             sim.encoderReading(t + config.encoder_time_offset));
  }
  const test::SimulatedScan scan = sim.scan(0.5);
  std::vector<asv_laser_assembler::SweepPoint> out(scan.ranges.size());
  for (auto _ : state) {
    for (int i = 0; i < sim.num_beams; ++i) {
      const double t = scan.stamp + i * sim.time_increment;
      double encoder = 0.0;
      Eigen::Vector3d p;
      Eigen::Quaterniond q;
      buffers.encoderBuffer().interpolate(t + config.encoder_time_offset, 1.0, 10.0, &encoder);
      buffers.poseBuffer().interpolate(t, 1.0, &p, &q);
      Eigen::Isometry3d world_base = Eigen::Isometry3d::Identity();
      world_base.translation() = p;
      world_base.linear() = q.toRotationMatrix();
      const Eigen::Isometry3d axis(Eigen::AngleAxisd(
          config.encoder_scale * (encoder - config.encoder_zero), config.nod_axis_in_mount));
      const Eigen::Isometry3d laser =
          world_base * config.base_to_mount * axis * config.axis_to_laser;
      const double a = sim.angle_min + i * sim.angle_increment;
      const Eigen::Vector3d point =
          laser * (scan.ranges[i] * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0));
      out[i].x = static_cast<float>(point.x());
      out[i].origin_x = static_cast<float>(laser.translation().x());
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * sim.num_beams);
}
BENCHMARK(BM_ReferencePerBeamChain1081)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
