// Bad input is rejected and counted, never assembled with a wrong pose.
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "analytic_scene.h"
#include "asv_laser_assembler/laser_assembler.h"

namespace asv_laser_assembler {
namespace {

struct Fixture {
  test::Simulator sim;
  AssemblerConfig config;
  Fixture() {
    sim.scene.has_pole = false;
    config = sim.calibration;
    config.min_sweep_points = 1;
  }
  ScanView view(const test::SimulatedScan& s) const {
    return s.view(sim.angle_min, sim.angle_increment, sim.time_increment);
  }
};

std::size_t validRanges(const test::SimulatedScan& s, double range_min, double range_max) {
  std::size_t n = 0;
  for (float r : s.ranges) n += (std::isfinite(r) && r >= range_min && r <= range_max) ? 1 : 0;
  return n;
}

TEST(AssemblerBadInput, WholeScanRejectionsAreCounted) {
  Fixture f;
  LaserAssembler assembler(f.config);
  test::feedStreams(f.sim, 0.0, 1.0, &assembler);
  test::SimulatedScan good = f.sim.scan(0.5);

  ScanView empty = f.view(good);
  empty.num_ranges = 0;
  EXPECT_FALSE(assembler.addScan(empty));
  EXPECT_EQ(assembler.counters().scans_rejected_empty, 1u);

  ScanView nan_stamp = f.view(good);
  nan_stamp.stamp = std::nan("");
  EXPECT_FALSE(assembler.addScan(nan_stamp));
  ScanView negative_dt = f.view(good);
  negative_dt.time_increment = -1e-5;
  EXPECT_FALSE(assembler.addScan(negative_dt));
  ScanView absurd_dt = f.view(good);
  absurd_dt.time_increment = 1.0;  // a 1081-beam scan lasting 18 min
  EXPECT_FALSE(assembler.addScan(absurd_dt));
  ScanView inf_dt = f.view(good);
  inf_dt.time_increment = INFINITY;
  EXPECT_FALSE(assembler.addScan(inf_dt));
  ScanView zero_increment = f.view(good);
  zero_increment.angle_increment = 0.0;
  EXPECT_FALSE(assembler.addScan(zero_increment));
  ScanView short_intensities = f.view(good);
  short_intensities.num_intensities = good.ranges.size() - 1;
  EXPECT_FALSE(assembler.addScan(short_intensities));

  const AssemblerCounters& c = assembler.counters();
  EXPECT_EQ(c.scans_rejected_stamp, 1u);
  EXPECT_EQ(c.scans_rejected_time_increment, 3u);
  EXPECT_EQ(c.scans_rejected_angles, 1u);
  EXPECT_EQ(c.scans_rejected_intensity_size, 1u);
  EXPECT_EQ(c.points_assembled, 0u);

  // The good scan passes; the same stamp again and an older one are rejected.
  EXPECT_TRUE(assembler.addScan(f.view(good)));
  EXPECT_FALSE(assembler.addScan(f.view(good)));
  test::SimulatedScan older = f.sim.scan(0.4);
  EXPECT_FALSE(assembler.addScan(f.view(older)));
  EXPECT_EQ(c.scans_rejected_stamp, 3u);
  EXPECT_EQ(c.scans_processed, 1u);
  EXPECT_EQ(c.scans_received, 10u);
  EXPECT_EQ(c.points_assembled, validRanges(good, f.config.range_min, f.config.range_max));
}

TEST(AssemblerBadInput, InvalidBeamsAreDroppedAndCounted) {
  Fixture f;
  LaserAssembler assembler(f.config);
  test::feedStreams(f.sim, 0.0, 1.0, &assembler);
  test::SimulatedScan scan = f.sim.scan(0.5);
  // Sky beams are +inf already; add NaN, negative, too short and too long ranges.
  scan.ranges[10] = std::nanf("");
  scan.ranges[11] = -1.0f;
  scan.ranges[12] = 0.05f;  // below range_min 0.1 m
  scan.ranges[13] = 45.0f;  // above range_max 30 m
  const std::size_t valid = validRanges(scan, f.config.range_min, f.config.range_max);
  ASSERT_TRUE(assembler.addScan(f.view(scan)));
  const AssemblerCounters& c = assembler.counters();
  EXPECT_EQ(c.points_assembled, valid);
  EXPECT_EQ(c.beams_out_of_range, scan.ranges.size() - valid);
  EXPECT_EQ(c.beams_total, scan.ranges.size());
}

TEST(AssemblerBadInput, MissingPoseDropsOnlyThoseBeams) {
  Fixture f;
  LaserAssembler assembler(f.config);
  // Pose only up to the middle of the scan; encoder everywhere.
  const double stamp = 0.5;
  const double pose_end = stamp + 540 * f.sim.time_increment;
  for (double t = 0.0; t <= 1.0; t += 0.01) {
    assembler.addEncoderSample(t + f.config.encoder_time_offset,
                               f.sim.encoderReading(t + f.config.encoder_time_offset));
  }
  for (double t = 0.4; t < pose_end; t += 0.002) {
    assembler.addPoseSample(t, f.sim.motion.position(t), f.sim.motion.attitude(t));
  }
  assembler.addPoseSample(pose_end, f.sim.motion.position(pose_end),
                          f.sim.motion.attitude(pose_end));
  const test::SimulatedScan scan = f.sim.scan(stamp);
  ASSERT_TRUE(assembler.addScan(f.view(scan)));
  const AssemblerCounters& c = assembler.counters();
  // Beam 540 sits exactly on the last pose sample; every later beam has no pose (no extrapolation).
  EXPECT_EQ(c.beams_no_pose, scan.ranges.size() - 541);
  assembler.flush();
  for (const Sweep& s : assembler.takeSweeps()) {
    for (const SweepPoint& p : s.points) EXPECT_LE(s.start_time + p.t_offset, pose_end + 1e-6);
  }
}

TEST(AssemblerBadInput, PoseGapDropsBeamsInsideIt) {
  Fixture f;
  LaserAssembler assembler(f.config);
  test::feedStreams(f.sim, 0.0, 0.49, &assembler);
  // Nothing between 0.49 and 0.6 s: a 0.11 s gap > pose.max_gap 0.05 s. Encoder keeps going.
  for (double t = 0.5; t <= 1.0; t += 0.01) {
    assembler.addEncoderSample(t + f.config.encoder_time_offset,
                               f.sim.encoderReading(t + f.config.encoder_time_offset));
  }
  for (double t = 0.6; t <= 1.0; t += 0.01) {
    assembler.addPoseSample(t, f.sim.motion.position(t), f.sim.motion.attitude(t));
  }
  const test::SimulatedScan scan = f.sim.scan(0.52);
  ASSERT_TRUE(assembler.addScan(f.view(scan)));
  EXPECT_EQ(assembler.counters().beams_no_pose, scan.ranges.size());
  EXPECT_EQ(assembler.counters().points_assembled, 0u);
}

TEST(AssemblerBadInput, EncoderGapAndStallAreCounted) {
  Fixture f;
  LaserAssembler assembler(f.config);
  for (double t = 0.0; t <= 2.0; t += 0.01) {
    assembler.addPoseSample(t, f.sim.motion.position(t), f.sim.motion.attitude(t));
  }
  const double off = f.config.encoder_time_offset;
  // Encoder: normal until 0.3 s, silent until 0.5 s (gap), then stuck at one angle (stall).
  for (double t = 0.0; t <= 0.3; t += 0.01)
    assembler.addEncoderSample(t + off, f.sim.encoderReading(t + off));
  const double stuck = f.sim.encoderReading(0.5 + off);
  for (double t = 0.5; t <= 1.5; t += 0.01) assembler.addEncoderSample(t + off, stuck);

  const test::SimulatedScan in_gap = f.sim.scan(0.4);
  ASSERT_TRUE(assembler.addScan(f.view(in_gap)));
  EXPECT_EQ(assembler.counters().beams_no_encoder, in_gap.ranges.size());
  const test::SimulatedScan stalled = f.sim.scan(1.2);  // 0.7 s after the last motion > 0.5 s
  ASSERT_TRUE(assembler.addScan(f.view(stalled)));
  EXPECT_EQ(assembler.counters().beams_encoder_stalled, stalled.ranges.size());
  EXPECT_EQ(assembler.counters().points_assembled, 0u);
}

TEST(AssemblerBadInput, BadSamplesAndAbsurdConfigurationAreRejected) {
  Fixture f;
  LaserAssembler assembler(f.config);
  EXPECT_EQ(assembler.addEncoderSample(NAN, 0.0), SampleStatus::kNonFinite);
  EXPECT_EQ(assembler.addPoseSample(0.0, Eigen::Vector3d::Zero(), Eigen::Quaterniond(0.5, 0, 0, 0)),
            SampleStatus::kBadQuaternion);
  EXPECT_EQ(assembler.counters().encoder_samples_rejected, 1u);
  EXPECT_EQ(assembler.counters().pose_samples_rejected, 1u);

  AssemblerConfig bad = f.config;
  bad.max_pose_gap = -1.0;
  EXPECT_THROW(LaserAssembler{bad}, std::invalid_argument);
  bad = f.config;
  bad.nod_axis_in_mount = Eigen::Vector3d(0.0, 2.0, 0.0);
  EXPECT_THROW(LaserAssembler{bad}, std::invalid_argument);
  bad = f.config;
  bad.range_max = bad.range_min;
  EXPECT_THROW(LaserAssembler{bad}, std::invalid_argument);
}

// The bag tool and the headless runner feed the core directly (no clock to compare with): a stray
// scan stamped an hour ahead has no encoder data, so it is counted and does not make every later
// scan look out of order.
TEST(AssemblerBadInput, StrayScanAheadWithoutEncoderDoesNotWedgeLaterScans) {
  Fixture f;
  LaserAssembler assembler(f.config);
  test::feedStreams(f.sim, 0.0, 1.0, &assembler);
  ASSERT_TRUE(assembler.addScan(f.view(f.sim.scan(0.5))));
  const std::uint64_t points = assembler.counters().points_assembled;
  ScanView stray = f.view(f.sim.scan(0.525));
  stray.stamp += 3600.0;
  assembler.addScan(stray);
  EXPECT_EQ(assembler.counters().beams_no_encoder, f.sim.scan(0.525).ranges.size());
  const test::SimulatedScan next = f.sim.scan(0.55);
  EXPECT_TRUE(assembler.addScan(f.view(next)));
  EXPECT_EQ(assembler.counters().scans_rejected_stamp, 0u);
  EXPECT_EQ(assembler.counters().points_assembled,
            points + validRanges(next, f.config.range_min, f.config.range_max));
}

// A nod that never reverses (here a slow ramp) is cut every sweep.max_duration instead of growing
// one cloud without end.
TEST(AssemblerBadInput, SweepWithoutReversalIsClosedAtMaxDuration) {
  Fixture f;
  f.sim.motion.nod_period = 400.0;  // rising for 100 s
  f.sim.motion.nod_amplitude = 0.3;
  f.config.max_sweep_duration = 2.0;
  LaserAssembler assembler(f.config);
  test::feedStreams(f.sim, -0.05, 5.1, &assembler);
  for (int k = 0; k * f.sim.scan_period < 5.0; ++k) {
    ASSERT_TRUE(assembler.addScan(f.view(f.sim.scan(k * f.sim.scan_period))));
  }
  const std::vector<Sweep> sweeps = assembler.takeSweeps();
  EXPECT_EQ(assembler.counters().sweeps_closed_too_long, 2u);
  ASSERT_EQ(sweeps.size(), 2u);
  for (const Sweep& s : sweeps) EXPECT_NEAR(s.end_time - s.start_time, 2.0, 0.03);
  EXPECT_LT(assembler.pendingPoints(), sweeps[0].points.size());
}

TEST(AssemblerBadInput, RandomGarbageNeverCrashesAndEveryBeamIsAccountedFor) {
  Fixture f;
  LaserAssembler assembler(f.config);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const float specials[] = {NAN, INFINITY, -INFINITY, -1.0f, 0.0f, 1e30f};
  double stamp = 0.0;
  for (int k = 0; k < 300; ++k) {
    // Streams with holes, duplicates, disorder and non-finite values.
    const double t = 0.01 * k;
    const double enc_t = u(rng) < 0.1 ? t - 0.5 : t;
    assembler.addEncoderSample(u(rng) < 0.05 ? NAN : enc_t, f.sim.encoderReading(enc_t));
    if (u(rng) < 0.8) {
      Eigen::Quaterniond q = f.sim.motion.attitude(t);
      if (u(rng) < 0.05) q.coeffs() *= 3.0;
      assembler.addPoseSample(u(rng) < 0.05 ? t - 1.0 : t, f.sim.motion.position(t), q);
    }
    test::SimulatedScan scan = f.sim.scan(0.025 * (k % 120));
    for (float& r : scan.ranges) {
      if (u(rng) < 0.05) r = specials[static_cast<int>(u(rng) * 6) % 6];
    }
    if (u(rng) < 0.1) scan.intensities.resize(static_cast<std::size_t>(u(rng) * 1081));
    if (u(rng) < 0.05) scan.ranges.clear();
    stamp += u(rng) < 0.1 ? -0.01 : 0.01;
    ScanView view = f.view(scan);
    view.stamp = stamp;
    if (u(rng) < 0.05) view.time_increment = u(rng) < 0.5 ? -1e-5 : NAN;
    if (u(rng) < 0.05) view.angle_increment = u(rng) < 0.5 ? 0.0 : INFINITY;
    assembler.addScan(view);
  }
  assembler.flush();
  std::size_t points_in_sweeps = 0;
  for (const Sweep& s : assembler.takeSweeps()) {
    for (const SweepPoint& p : s.points) {
      ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) &&
                  std::isfinite(p.t_offset));
      ASSERT_GE(p.t_offset, 0.0f);
    }
    points_in_sweeps += s.points.size();
  }
  const AssemblerCounters& c = assembler.counters();
  EXPECT_EQ(c.scans_received, 300u);
  EXPECT_EQ(c.scans_received, c.scans_processed + c.scans_rejected_empty + c.scans_rejected_stamp +
                                  c.scans_rejected_time_increment + c.scans_rejected_angles +
                                  c.scans_rejected_range_limits + c.scans_rejected_intensity_size);
  EXPECT_EQ(c.beams_total, c.points_assembled + c.beams_out_of_range + c.beams_no_encoder +
                               c.beams_encoder_stalled + c.beams_encoder_too_fast +
                               c.beams_no_pose + c.beams_bad_intensity);
  EXPECT_GT(c.scans_processed, 100u);
  EXPECT_GT(c.encoder_samples_rejected, 0u);
  EXPECT_GT(c.pose_samples_rejected, 0u);
  EXPECT_GT(c.points_assembled, 0u);
  // Points are either in emitted sweeps or in sweeps rejected as too small (min_points 1 here).
  EXPECT_EQ(points_in_sweeps, c.points_assembled);
}

}  // namespace
}  // namespace asv_laser_assembler
