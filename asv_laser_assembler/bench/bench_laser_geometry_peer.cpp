// The peer of bench_laser_assembler's BM_AssembleScan1081: ROS's laser_geometry
// (LaserProjection::transformLaserScanToPointCloud with a tf2::BufferCore) on the same simulated
// 1081-beam scans (~400 returns within the assembler's range_max) and the same motion. The
// buffer holds the true laser pose (map <- laser) at the first and at the last beam of every scan
// (two poses per scan): laser_geometry looks up exactly those two and interpolates between them
// per beam. Channels: intensity and per-point time (the assembler's cloud carries both). Built only
// when laser_geometry is found; tools/bench_peers.py compares the two. Not a test. Run:
// bench_laser_geometry_peer
#include <algorithm>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>
#include <laser_geometry/laser_geometry.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2/buffer_core.h>

#include "analytic_scene.h"
#include "stamped_transform.h"

namespace {

namespace la = asv_laser_assembler;

void BM_LaserGeometryScan1081(benchmark::State& state) {
  la::test::Simulator sim;
  const int num_scans = 400;  // 10 s of scans, replayed over and over (as BM_AssembleScan1081)
  std::vector<la::test::SimulatedScan> scans;
  for (int k = 0; k < num_scans; ++k) scans.push_back(sim.scan(k * sim.scan_period));
  const double t0 = 1000.0;  // [s] stamps = scene time + t0 + replay offset (ros::Time > 0)
  const double replay_period = num_scans * sim.scan_period + 1.0;

  sensor_msgs::LaserScan base;
  base.header.frame_id = "laser";
  base.angle_min = static_cast<float>(sim.angle_min);
  base.angle_increment = static_cast<float>(sim.angle_increment);
  base.angle_max = static_cast<float>(sim.angle_min + (sim.num_beams - 1) * sim.angle_increment);
  base.time_increment = static_cast<float>(sim.time_increment);
  base.scan_time = static_cast<float>(sim.scan_period);
  base.range_min = 0.02f;
  base.range_max = 60.0f;
  // The messages of the 400 scans, built once (the assembler reads its scans in place, too).
  std::vector<sensor_msgs::LaserScan> msgs(num_scans, base);
  for (int k = 0; k < num_scans; ++k) {
    msgs[k].ranges = scans[k].ranges;
    msgs[k].intensities = scans[k].intensities;
  }
  // The assembler keeps returns within its calibration's range limits: the same cut-off here.
  const double range_cutoff = sim.calibration.range_max;
  const int channels =
      laser_geometry::channel_option::Intensity | laser_geometry::channel_option::Timestamp;

  // The default cache (10 s) keeps the buffer at the size a live listener has. The poses are
  // inserted (not timed) a block of 40 scans (1 s) ahead, so that every lookup finds its pose
  // among the newest entries, as live.
  const long block = 40;
  tf2::BufferCore tf;
  // Scan j's stamp (scene time + t0 + replay offset).
  const auto stampOf = [&](long j) {
    return ros::Time(scans[j % num_scans].stamp + t0 +
                     static_cast<double>(j / num_scans) * replay_period);
  };
  // [s] first to last beam, in float as laser_geometry computes it (else its lookup of the last
  // beam's pose lands a nanosecond past the newest one)
  const ros::Duration scan_span =
      ros::Duration().fromSec((sim.num_beams - 1) * base.time_increment);
  const auto insertPoses = [&](long first) {
    for (long j = first; j < first + block; ++j) {
      const double start = scans[j % num_scans].stamp;  // [s] scene time
      const std::pair<ros::Time, double> ends[2] = {
          {stampOf(j), start}, {stampOf(j) + scan_span, start + scan_span.toSec()}};
      for (const auto& end : ends) {
        const Eigen::Isometry3d pose = sim.laserPose(end.second);
        tf.setTransform(la::test::stampedTransform(end.first, "map", "laser", pose.translation(),
                                                   Eigen::Quaterniond(pose.linear())),
                        "bench", false);
      }
    }
  };
  laser_geometry::LaserProjection projector;
  sensor_msgs::PointCloud2 cloud;
  long scan = 0;
  std::size_t points = 0;
  insertPoses(0);
  for (auto _ : state) {
    sensor_msgs::LaserScan& msg = msgs[scan % num_scans];
    msg.header.stamp = stampOf(scan);
    projector.transformLaserScanToPointCloud("map", msg, cloud, tf, range_cutoff, channels);
    benchmark::DoNotOptimize(cloud.data.data());
    points += cloud.width * cloud.height;
    if (++scan % block == 0) {
      state.PauseTiming();
      insertPoses(scan);
      state.ResumeTiming();
    }
  }
  state.counters["beams_per_scan"] = sim.num_beams;
  state.counters["points_per_scan"] =
      static_cast<double>(points) / std::max(1.0, static_cast<double>(state.iterations()));
  state.SetItemsProcessed(state.iterations() * sim.num_beams);
}
BENCHMARK(BM_LaserGeometryScan1081)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
