// Cost of one 1081-beam scan through the nodelet's AssemblerPipeline: the screening of its TF
// (2.5 transforms) and encoder (2.5 samples) messages, the TF hole check, tf2 lookups every
// ros.tf_sample_period over the scan, the core's assembly, and the buffer trimming; without a
// consumer of the rays without return (the nodelet without a /laser/sweep_no_return subscriber,
// BM_PipelineScan1081) and with one (BM_PipelineScan1081WithRays). Not a test.
// Run: bench_laser_assembler_pipeline
#include <memory>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "analytic_scene.h"
#include "assembler_pipeline.h"
#include "stamped_transform.h"

namespace {

namespace la = asv_laser_assembler;

geometry_msgs::TransformStamped transform(double stamp, const std::string& parent,
                                          const std::string& child, const Eigen::Vector3d& p,
                                          const Eigen::Quaterniond& q) {
  return la::test::stampedTransform(ros::Time(stamp), parent, child, p, q);
}

/// What the nodelet does with the completed sweeps but the messages: hands them back once
/// published.
std::size_t processAndRecycle(la::AssemblerPipeline* pipeline, double now) {
  std::vector<la::Sweep> sweeps = pipeline->process(now);
  for (la::Sweep& s : sweeps) pipeline->recycle(std::move(s));
  return sweeps.size();
}

void pipelineScans(benchmark::State& state, bool rays_wanted) {
  la::test::Simulator sim;
  const int num_scans = 400;  // 10 s, replayed with growing stamps
  std::vector<la::test::SimulatedScan> scans;
  for (int k = 0; k < num_scans; ++k) scans.push_back(sim.scan(k * sim.scan_period));
  la::NodeOptions options;
  tf2::BufferCore tf;
  la::AssemblerPipeline pipeline(sim.calibration, options, &tf);
  pipeline.setNoReturnRaysWanted(rays_wanted);  // what the nodelet decides per scan
  const double t0 = 1000.0;                     // [s] stamps = scene time + t0 + replay offset
  tf2_msgs::TFMessage mount;
  mount.transforms.push_back(transform(t0, "base_link", "laser_mount",
                                       sim.calibration.base_to_mount.translation(),
                                       Eigen::Quaterniond(sim.calibration.base_to_mount.linear())));
  pipeline.addTf(mount, true, t0);
  long sample = 0, scan = 0;
  std::size_t sweeps = 0;
  for (auto _ : state) {
    // Everything due up to the delivery of scan `scan`: TF and encoder at 100 Hz, then the scan.
    const double scene = (scan % num_scans) * sim.scan_period;
    const double offset = t0 + (scan / num_scans) * (num_scans * sim.scan_period);
    const double deliver = scene + 0.02;
    for (; sample * 0.01 - (scan / num_scans) * num_scans * sim.scan_period <= deliver; ++sample) {
      const double ts = sample * 0.01 - (scan / num_scans) * num_scans * sim.scan_period;
      tf2_msgs::TFMessage m;
      m.transforms.push_back(transform(ts + offset, "map", "base_link", sim.motion.position(ts),
                                       sim.motion.attitude(ts)));
      pipeline.addTf(m, false, ts + offset);
      asv_msgs::EncoderAngle e;
      const double te = ts + sim.calibration.encoder_time_offset;
      e.header.stamp = ros::Time(te + offset);
      e.angle = sim.encoderReading(te);
      pipeline.addEncoder(e, ts + offset);
      sweeps += processAndRecycle(&pipeline, ts + offset);
    }
    sensor_msgs::LaserScanPtr msg(new sensor_msgs::LaserScan);
    msg->header.stamp = ros::Time(scene + offset);
    msg->angle_min = sim.angle_min;
    msg->angle_increment = sim.angle_increment;
    msg->angle_max = sim.angle_min + (sim.num_beams - 1) * sim.angle_increment;
    msg->time_increment = sim.time_increment;
    msg->scan_time = sim.scan_period;
    msg->range_min = 0.02;
    msg->range_max = 60.0;
    msg->ranges = scans[scan % num_scans].ranges;
    msg->intensities = scans[scan % num_scans].intensities;
    pipeline.addScan(msg, deliver + offset);
    sweeps += processAndRecycle(&pipeline, deliver + offset);
    ++scan;
  }
  state.counters["sweeps"] = static_cast<double>(sweeps);
  state.counters["points"] = static_cast<double>(pipeline.counters().core.points_assembled);
  state.counters["no_return_rays"] = static_cast<double>(pipeline.counters().core.beams_no_return);
  state.SetItemsProcessed(state.iterations());
}

// Nobody subscribes to /laser/sweep_no_return: the +Inf beams cost what any out-of-range beam does.
void BM_PipelineScan1081(benchmark::State& state) {
  pipelineScans(state, false);
}
BENCHMARK(BM_PipelineScan1081)->Unit(benchmark::kMicrosecond);

// Map maintenance with dynamic.use_no_return_rays subscribes: ~640 rays per scan besides the cloud.
void BM_PipelineScan1081WithRays(benchmark::State& state) {
  pipelineScans(state, true);
}
BENCHMARK(BM_PipelineScan1081WithRays)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
