// Sweeps are cut where the nod reverses: at the extrema of the known sinusoidal nod.
#include <cmath>
#include <cstdio>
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

}  // namespace
}  // namespace asv_laser_assembler
