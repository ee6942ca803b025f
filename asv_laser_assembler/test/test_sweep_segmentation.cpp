// Sweeps are cut where the nod reverses: at the extrema of the known sinusoidal nod.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "analytic_scene.h"
#include "asv_laser_assembler/laser_assembler.h"

namespace asv_laser_assembler {
namespace {

std::vector<Sweep> run(SweepMode mode, double t_end) {
  test::Simulator sim;
  sim.scene.has_pole = false;
  sim.motion.nod_period = 2.0;  // reversals at t = 0.5, 1.5, 2.5, ... s
  AssemblerConfig config = sim.calibration;
  config.sweep_mode = mode;
  LaserAssembler assembler(config);
  test::feedStreams(sim, -0.1, t_end + 0.1, &assembler);
  for (double t = 0.0; t < t_end; t += sim.scan_period) {
    const test::SimulatedScan s = sim.scan(t);
    assembler.addScan(s.view(sim.angle_min, sim.angle_increment, sim.time_increment));
  }
  assembler.flush();
  return assembler.takeSweeps();
}

TEST(SweepSegmentation, HalfSweepsStartAtEveryReversal) {
  const std::vector<Sweep> sweeps = run(SweepMode::kHalf, 4.2);
  // First partial stroke [0, 0.5], then [0.5, 1.5], [1.5, 2.5], [2.5, 3.5], partial [3.5, 4.2].
  ASSERT_EQ(sweeps.size(), 5u);
  EXPECT_EQ(sweeps[0].direction, NodDirection::kIncreasing);
  for (std::size_t k = 1; k < sweeps.size(); ++k) {
    const double expected_start = 0.5 + (k - 1) * 1.0;
    std::printf("half sweep %zu: start %.4f s (reversal %.4f s), %zu points\n", k,
                sweeps[k].start_time, expected_start, sweeps[k].points.size());
    // The extremum is found at beam resolution; a 6 ms dead time between scans limits it.
    EXPECT_NEAR(sweeps[k].start_time, expected_start, 0.01);
    EXPECT_EQ(sweeps[k].direction, (k % 2) ? NodDirection::kDecreasing : NodDirection::kIncreasing);
    // end_time = last point; near the top the beams go to the sky (no return), so it may be early.
    EXPECT_GT(sweeps[k].end_time, sweeps[k].start_time + 0.5);
    if (k + 1 < sweeps.size()) {
      EXPECT_LE(sweeps[k].end_time, sweeps[k + 1].start_time);
    }
    // t_offset runs from 0 to the duration, in beam order.
    float last = -1.0f;
    for (const SweepPoint& p : sweeps[k].points) {
      ASSERT_GE(p.t_offset, last);
      last = p.t_offset;
    }
    EXPECT_GE(sweeps[k].points.front().t_offset, 0.0f);
  }
}

TEST(SweepSegmentation, FullSweepsRunFromLowestPointToLowestPoint) {
  const std::vector<Sweep> sweeps = run(SweepMode::kFull, 4.2);
  // Minima at 1.5 s and 3.5 s: [0, 1.5], [1.5, 3.5], [3.5, 4.2].
  ASSERT_EQ(sweeps.size(), 3u);
  EXPECT_NEAR(sweeps[1].start_time, 1.5, 0.01);
  EXPECT_NEAR(sweeps[2].start_time, 3.5, 0.01);
  EXPECT_EQ(sweeps[1].direction, NodDirection::kIncreasing);
  // It holds both strokes: points on the way up (before the top at 2.5 s) and on the way down.
  EXPECT_LT(sweeps[1].points.front().t_offset, 0.3f);
  EXPECT_GT(sweeps[1].points.back().t_offset, 1.2f);  // top at 1.0 s
}

TEST(SweepSegmentation, NoSplitWithoutReversalAndTooSmallSweepsAreCounted) {
  test::Simulator sim;
  sim.scene.has_pole = false;
  sim.motion.nod_period = 8.0;  // monotonic over [0, 1.5] s
  AssemblerConfig config = sim.calibration;
  config.min_sweep_points = 1000000;
  LaserAssembler assembler(config);
  test::feedStreams(sim, -0.1, 1.6, &assembler);
  for (double t = 0.0; t < 1.5; t += sim.scan_period) {
    const test::SimulatedScan s = sim.scan(t);
    assembler.addScan(s.view(sim.angle_min, sim.angle_increment, sim.time_increment));
  }
  EXPECT_TRUE(assembler.takeSweeps().empty());
  EXPECT_GT(assembler.pendingPoints(), 10000u);
  assembler.flush();
  EXPECT_TRUE(assembler.takeSweeps().empty());
  EXPECT_EQ(assembler.counters().sweeps_rejected_too_few_points, 1u);
  EXPECT_EQ(assembler.counters().sweeps_emitted, 0u);
}

// REP-117 +Inf beams (no return within range: here the sky above the wall) come out as rays to
// range_max from the true laser position, along directions in which the scene really has nothing
// within range, split between sweeps at the same reversal as the points. -Inf (too close) and
// NaN (invalid) never do, and with scan.no_return_rays off there are none.
TEST(SweepSegmentation, BeamsWithoutReturnBecomeRaysToRangeMax) {
  for (const bool keep_rays : {true, false}) {
    test::Simulator sim;
    sim.motion.nod_period = 2.0;
    AssemblerConfig config = sim.calibration;
    config.no_return_rays = keep_rays;
    LaserAssembler assembler(config);
    test::feedStreams(sim, -0.1, 2.7, &assembler);
    std::size_t infinite_beams = 0, poisoned = 0;
    for (double t = 0.0; t < 2.6; t += sim.scan_period) {
      test::SimulatedScan s = sim.scan(t);
      // Every 7th beam too close, every 11th invalid (both replace whatever the beam saw).
      for (std::size_t i = 0; i < s.ranges.size(); ++i) {
        if (i % 7 == 0) s.ranges[i] = -std::numeric_limits<float>::infinity();
        if (i % 11 == 0) s.ranges[i] = std::numeric_limits<float>::quiet_NaN();
        poisoned += (i % 7 == 0 || i % 11 == 0) ? 1 : 0;
        infinite_beams += s.ranges[i] == std::numeric_limits<float>::infinity() ? 1 : 0;
      }
      assembler.addScan(s.view(sim.angle_min, sim.angle_increment, sim.time_increment));
    }
    assembler.flush();
    const std::vector<Sweep> sweeps = assembler.takeSweeps();
    ASSERT_GE(sweeps.size(), 3u);
    std::size_t rays = 0;
    double worst_range_error = 0.0, worst_origin_error = 0.0;
    std::size_t rays_hitting = 0;  // a surface within range along the reconstructed ray
    for (std::size_t k = 0; k < sweeps.size(); ++k) {
      const Sweep& sweep = sweeps[k];
      const double next_start = k + 1 < sweeps.size() ? sweeps[k + 1].start_time : 1e300;
      for (const SweepPoint& p : sweep.no_return) {
        ++rays;
        const double t = sweep.start_time + p.t_offset;
        EXPECT_GE(p.t_offset, 0.0f);
        EXPECT_LT(t, next_start + 1e-6);
        const Eigen::Vector3d end(p.x, p.y, p.z), origin(p.origin_x, p.origin_y, p.origin_z);
        worst_range_error = std::max(worst_range_error, std::abs((end - origin).norm() - 30.0));
        worst_origin_error =
            std::max(worst_origin_error, (origin - sim.laserPose(t).translation()).norm());
        float intensity = 0.0f;
        const double hit_m = sim.scene.cast(origin, (end - origin).normalized(), &intensity);
        rays_hitting += hit_m <= 30.0 ? 1 : 0;
        EXPECT_EQ(p.intensity, 0.0f);
      }
    }
    std::printf(
        "rays kept %d: %zu rays from %zu +Inf beams (%zu beams set -Inf/NaN); worst range error "
        "%.2e m, origin error %.2e m; %zu rays graze a surface within range\n",
        keep_rays, rays, infinite_beams, poisoned, worst_range_error, worst_origin_error,
        rays_hitting);
    const AssemblerCounters& c = assembler.counters();
    if (!keep_rays) {
      EXPECT_EQ(rays, 0u);
      EXPECT_EQ(c.beams_no_return, 0u);
      continue;
    }
    EXPECT_GT(rays, 10000u);             // the upper half of every nod looks at the sky
    EXPECT_EQ(c.beams_no_return, rays);  // no sweep was dropped here
    // Only the +Inf beams (minus those without encoder or pose at the very start).
    EXPECT_LE(rays, infinite_beams);
    EXPECT_GE(rays, infinite_beams * 95 / 100);
    EXPECT_LT(worst_range_error, 1e-3);
    EXPECT_LT(worst_origin_error, 1e-3);
    // The direction is the beam's: nothing within range, but for rays grazing an edge of the
    // scene, which the float rounding of a 30 m end point (1e-7 rad) can tip onto it.
    EXPECT_LE(rays_hitting, rays / 1000);
  }
}

}  // namespace
}  // namespace asv_laser_assembler
