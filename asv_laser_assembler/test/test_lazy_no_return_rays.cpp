// The rays without return are produced only while a consumer wants them
// (LaserAssembler::setNoReturnRaysWanted, asked per scan as the nodelet does). Whatever the
// switch, the cloud must come out bitwise the same; with it on, each ray must be its true beam to
// range_max from the true laser position (analytic scene: sky above the wall).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <set>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "analytic_scene.h"
#include "asv_laser_assembler/laser_assembler.h"

namespace asv_laser_assembler {
namespace {

constexpr double kRangeMax = 30.0;  // [m] sceneCalibration().range_max

struct Assembly {
  std::vector<Sweep> sweeps;
  AssemblerCounters counters;
};

/// The scene of the segmentation tests: reversals at 0.5, 1.5 and 2.5 s, 2.6 s of scans.
struct Scene {
  test::Simulator sim;
  std::vector<test::SimulatedScan> scans;
  Scene() {
    sim.motion.nod_period = 2.0;
    for (int k = 0; k * sim.scan_period < 2.6; ++k) scans.push_back(sim.scan(k * sim.scan_period));
  }

  /// `wanted(k)` is set before scan k, as the nodelet sets it from its subscribers per scan.
  /// `recycle`: every sweep is copied out after its scan and handed back, as the nodelet does.
  Assembly assemble(const std::function<bool(int)>& wanted, bool config_rays = true,
                    bool recycle = false) const {
    AssemblerConfig config = sim.calibration;
    config.no_return_rays = config_rays;
    LaserAssembler assembler(config);
    test::feedStreams(sim, -0.1, 2.7, &assembler);
    Assembly out;
    for (std::size_t k = 0; k < scans.size(); ++k) {
      assembler.setNoReturnRaysWanted(wanted(static_cast<int>(k)));
      EXPECT_TRUE(
          assembler.addScan(scans[k].view(sim.angle_min, sim.angle_increment, sim.time_increment)));
      if (!recycle) continue;
      for (Sweep& s : assembler.takeSweeps()) {
        out.sweeps.push_back(s);  // a copy, as into the messages
        assembler.recycle(std::move(s));
      }
    }
    assembler.flush();
    for (Sweep& s : assembler.takeSweeps()) out.sweeps.push_back(std::move(s));
    out.counters = assembler.counters();
    return out;
  }

  /// Scan index of a beam at laser time t [s]: scans last 18.75 ms of their 25 ms period.
  int scanOf(double t) const { return static_cast<int>(std::floor((t + 0.003) / sim.scan_period)); }
};

bool bitwiseEqual(const std::vector<SweepPoint>& a, const std::vector<SweepPoint>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(SweepPoint)) == 0);
}

void expectSameClouds(const Assembly& expected, const Assembly& actual, const char* what) {
  ASSERT_EQ(expected.sweeps.size(), actual.sweeps.size()) << what;
  for (std::size_t k = 0; k < expected.sweeps.size(); ++k) {
    const Sweep& e = expected.sweeps[k];
    const Sweep& a = actual.sweeps[k];
    EXPECT_EQ(e.start_time, a.start_time) << what << ", sweep " << k;
    EXPECT_EQ(e.end_time, a.end_time) << what << ", sweep " << k;
    EXPECT_EQ(e.direction, a.direction) << what << ", sweep " << k;
    EXPECT_TRUE(bitwiseEqual(e.points, a.points)) << what << ", sweep " << k;
  }
}

std::size_t rayCount(const Assembly& run) {
  std::size_t n = 0;
  for (const Sweep& s : run.sweeps) n += s.no_return.size();
  return n;
}

TEST(LazyNoReturnRays, WithoutAConsumerThePointsAreBitwiseTheSameAndNoRayIsMade) {
  const Scene scene;
  const Assembly on = scene.assemble([](int) { return true; });
  const Assembly off = scene.assemble([](int) { return false; });
  const Assembly config_off = scene.assemble([](int) { return true; }, false);
  ASSERT_GE(on.sweeps.size(), 3u);
  EXPECT_GT(rayCount(on), 10000u);  // the upper half of every nod looks at the sky
  EXPECT_EQ(on.counters.beams_no_return, rayCount(on));
  for (const Assembly* run : {&off, &config_off}) {
    const char* what = run == &off ? "not wanted" : "scan.no_return_rays off";
    expectSameClouds(on, *run, what);
    EXPECT_EQ(rayCount(*run), 0u) << what;
    // Every other counter as with the rays: the +Inf beams are out of range either way.
    AssemblerCounters c = run->counters;
    EXPECT_EQ(c.beams_no_return, 0u) << what;
    c.beams_no_return = on.counters.beams_no_return;
    EXPECT_EQ(std::memcmp(&c, &on.counters, sizeof(c)), 0) << what;
  }
  LaserAssembler assembler(scene.sim.calibration);
  EXPECT_TRUE(assembler.producesNoReturnRays());
  assembler.setNoReturnRaysWanted(false);
  EXPECT_FALSE(assembler.producesNoReturnRays());
}

// Sweeps handed back (recycle) lend their vectors to the next ones: nothing else changes.
TEST(LazyNoReturnRays, RecycledSweepsChangeNothing) {
  const Scene scene;
  for (const bool rays : {true, false}) {
    const Assembly fresh = scene.assemble([&](int) { return rays; });
    const Assembly recycled = scene.assemble([&](int) { return rays; }, true, true);
    expectSameClouds(fresh, recycled, rays ? "recycled, rays" : "recycled, no rays");
    ASSERT_EQ(fresh.sweeps.size(), recycled.sweeps.size());
    for (std::size_t k = 0; k < fresh.sweeps.size(); ++k) {
      EXPECT_TRUE(bitwiseEqual(fresh.sweeps[k].no_return, recycled.sweeps[k].no_return));
    }
    EXPECT_EQ(std::memcmp(&fresh.counters, &recycled.counters, sizeof(fresh.counters)), 0);
  }
}

TEST(LazyNoReturnRays, EachRayIsItsTrueBeamToRangeMax) {
  const Scene scene;
  const test::Simulator& sim = scene.sim;
  const Assembly on = scene.assemble([](int) { return true; });
  std::set<std::pair<int, int>> beams;  // (scan, beam) of every ray: none twice
  std::size_t infinite_beams = 0;
  for (const test::SimulatedScan& s : scene.scans) {
    for (float r : s.ranges) infinite_beams += r == std::numeric_limits<float>::infinity() ? 1 : 0;
  }
  double worst_end_m = 0.0, worst_origin_m = 0.0, worst_time_s = 0.0;
  for (const Sweep& sweep : on.sweeps) {
    for (const SweepPoint& p : sweep.no_return) {
      const double t = sweep.start_time + p.t_offset;
      const int k = scene.scanOf(t);
      ASSERT_GE(k, 0);
      ASSERT_LT(k, static_cast<int>(scene.scans.size()));
      const int i = static_cast<int>(std::lround((t - scene.scans[k].stamp) / sim.time_increment));
      ASSERT_GE(i, 0);
      ASSERT_LT(i, sim.num_beams);
      EXPECT_TRUE(beams.insert({k, i}).second) << "scan " << k << " beam " << i << " twice";
      EXPECT_EQ(scene.scans[k].ranges[i], std::numeric_limits<float>::infinity());
      EXPECT_EQ(p.intensity, 0.0f);
      // The truth: the true laser pose at the beam's own time, the beam's angle, range_max.
      const double t_beam = scene.scans[k].stamp + i * sim.time_increment;
      const double a = sim.angle_min + i * sim.angle_increment;
      const Eigen::Isometry3d laser = sim.laserPose(t_beam);
      const Eigen::Vector3d end =
          laser * Eigen::Vector3d(kRangeMax * std::cos(a), kRangeMax * std::sin(a), 0.0);
      worst_time_s = std::max(worst_time_s, std::abs(t - t_beam));
      worst_end_m = std::max(worst_end_m, (Eigen::Vector3d(p.x, p.y, p.z) - end).norm());
      worst_origin_m = std::max(
          worst_origin_m,
          (Eigen::Vector3d(p.origin_x, p.origin_y, p.origin_z) - laser.translation()).norm());
    }
  }
  std::printf(
      "%zu rays of %zu +Inf beams; worst end %.2e m (at %.0f m), origin %.2e m, time %.1e s\n",
      beams.size(), infinite_beams, worst_end_m, kRangeMax, worst_origin_m, worst_time_s);
  // Every +Inf beam, once (every beam has encoder and pose here, no sweep was dropped).
  EXPECT_EQ(beams.size(), infinite_beams);
  EXPECT_EQ(beams.size(), on.counters.beams_no_return);
  EXPECT_LT(worst_time_s, 2e-6);  // float t_offset: 1.2e-7 s resolution within 1 s
  // Pose and encoder interpolated between 100 Hz samples of the sinusoidal motion: about 1e-5
  // rad of attitude and nod at most, i.e. a few tenths of a millimetre at 30 m.
  EXPECT_LT(worst_end_m, 2e-3);
  EXPECT_LT(worst_origin_m, 1e-4);
}

TEST(LazyNoReturnRays, AConsumerArrivingOrLeavingMidSweepChangesOnlyTheRays) {
  const Scene scene;
  const Assembly on = scene.assemble([](int) { return true; });
  // Subscribed from scan 32 (0.8 s, inside the sweep 0.5-1.5 s) to scan 80 (2.0 s, inside the
  // sweep 1.5-2.5 s).
  const int first = 32, last = 80;
  const Assembly partial = scene.assemble([&](int k) { return k >= first && k < last; });
  expectSameClouds(on, partial, "consumer from 0.8 to 2.0 s");
  ASSERT_EQ(on.sweeps.size(), 4u);
  ASSERT_EQ(partial.sweeps.size(), 4u);
  EXPECT_TRUE(partial.sweeps[0].no_return.empty());  // closed before the consumer came
  // The sweep it arrived in: exactly the rays of the scans from then on, bitwise.
  std::vector<SweepPoint> expected;
  for (const SweepPoint& p : on.sweeps[1].no_return) {
    if (scene.scanOf(on.sweeps[1].start_time + p.t_offset) >= first) expected.push_back(p);
  }
  EXPECT_GT(expected.size(), 5000u);
  EXPECT_LT(expected.size(), on.sweeps[1].no_return.size());
  EXPECT_TRUE(bitwiseEqual(expected, partial.sweeps[1].no_return));
  // The sweep it left in lost its rays with it (nobody would read them), later ones have none.
  EXPECT_TRUE(partial.sweeps[2].no_return.empty());
  EXPECT_TRUE(partial.sweeps[3].no_return.empty());
}

}  // namespace
}  // namespace asv_laser_assembler
