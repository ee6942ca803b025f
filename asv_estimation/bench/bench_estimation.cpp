// Time per filter step (Google Benchmark). Targets: IC IMU prediction <= 2 us, GPS update
// <= 5 us, compass update <= 3 us; MB3D and MBCF prediction step and update <= 5 us each.
#include "asv_estimation/ic_filter.h"
#include "asv_estimation/mb3d_filter.h"
#include "asv_estimation/mbcf_filter.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

namespace asv_estimation {
namespace {

ImuSample imuAt(double t) {
  ImuSample s;
  s.stamp = t;
  s.angular_velocity_frd = Eigen::Vector3d(0.01 * std::sin(t), -0.02, 0.1);
  s.specific_force_frd = Eigen::Vector3d(0.1, 0.05 * std::cos(t), -9.81);
  return s;
}

GpsSample gpsAt(double t) {
  GpsSample g;
  g.stamp = t;
  g.antenna_position_ned = Eigen::Vector3d(0.1 * std::sin(t), 0.1 * std::cos(t), -0.5);
  g.covariance_ned = Eigen::Vector3d(0.25, 0.25, 1.0).asDiagonal();
  return g;
}

CompassSample compassAt(double t) {
  CompassSample c;
  c.stamp = t;
  c.heading = 0.01 * std::sin(t);
  c.variance = 4e-4;
  return c;
}

template <class Filter, class Params>
std::unique_ptr<Filter> initialized(Params params) {
  params.frontend.gps_gate_chi2 = 1e12;  // benchmark the update, never the rejection
  params.frontend.compass_gate_chi2 = 1e12;
  std::unique_ptr<Filter> f(new Filter(params));
  f->processImu(imuAt(0.0));
  f->processGps(gpsAt(0.0));
  f->processCompass(compassAt(0.0));
  return f;
}

void BM_IcImuPrediction(benchmark::State& state) {
  auto f = initialized<IcFilter>(IcParams());
  double t = 0.0;
  for (auto _ : state) {
    t += 0.01;
    f->processImu(imuAt(t));
  }
  benchmark::DoNotOptimize(f->nominal().position_ned);
}
BENCHMARK(BM_IcImuPrediction);

void BM_IcGpsUpdate(benchmark::State& state) {
  auto f = initialized<IcFilter>(IcParams());
  const double t = 0.0;
  for (auto _ : state) {
    // Same stamp as the filter: no prediction, the update alone is measured.
    f->processGps(gpsAt(t));
  }
  benchmark::DoNotOptimize(f->nominal().position_ned);
}
BENCHMARK(BM_IcGpsUpdate);

void BM_IcCompassUpdate(benchmark::State& state) {
  auto f = initialized<IcFilter>(IcParams());
  const double t = 0.0;  // the filter's own time: no prediction, the update alone
  for (auto _ : state) {
    f->processCompass(compassAt(t));
  }
  benchmark::DoNotOptimize(f->nominal().attitude);
}
BENCHMARK(BM_IcCompassUpdate);

void BM_Mb3dPredictionStep(benchmark::State& state) {
  auto f = initialized<Mb3dFilter>(Mb3dParams());
  double t = 0.0;
  for (auto _ : state) {
    t += 0.01;  // one fixed 10 ms model step
    f->predictTo(t);
  }
  benchmark::DoNotOptimize(f->x());
}
BENCHMARK(BM_Mb3dPredictionStep);

void BM_Mb3dGpsUpdate(benchmark::State& state) {
  auto f = initialized<Mb3dFilter>(Mb3dParams());
  const double t = 0.0;  // the filter's own time: no prediction, the update alone
  for (auto _ : state) {
    f->processGps(gpsAt(t));
  }
  benchmark::DoNotOptimize(f->x());
}
BENCHMARK(BM_Mb3dGpsUpdate);

void BM_Mb3dGyroUpdate(benchmark::State& state) {
  // processImu at the filter's own time: the gyro update alone.
  auto f = initialized<Mb3dFilter>(Mb3dParams());
  ImuSample imu = imuAt(0.0);
  for (auto _ : state) f->processImu(imu);
  benchmark::DoNotOptimize(f->x());
}
BENCHMARK(BM_Mb3dGyroUpdate);

void BM_Mb3dCompassUpdate(benchmark::State& state) {
  auto f = initialized<Mb3dFilter>(Mb3dParams());
  const double t = 0.0;  // the filter's own time: no prediction, the update alone
  for (auto _ : state) {
    f->processCompass(compassAt(t));
  }
  benchmark::DoNotOptimize(f->x());
}
BENCHMARK(BM_Mb3dCompassUpdate);

void BM_Mb3dMapFixUpdate(benchmark::State& state) {
  // A map fix at the filter's own time against an anchored map: the update alone.
  auto f = initialized<Mb3dFilter>(Mb3dParams());
  f->setMapOffsetPrior(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity() * 0.09);
  MapFixSample fix;
  fix.position_ned = f->state().position_ned;
  fix.covariance_ned = Eigen::Matrix3d::Identity() * 0.01;
  for (auto _ : state) f->processMapFix(fix, Eigen::Vector3d::Zero(), 0.0);
  benchmark::DoNotOptimize(f->x());
}
BENCHMARK(BM_Mb3dMapFixUpdate);

void BM_MbcfImuStep(benchmark::State& state) {
  // One 10 ms EKF prediction step plus the complementary-filter integration and correction.
  auto f = initialized<MbcfFilter>(MbcfParams());
  double t = 0.0;
  for (auto _ : state) {
    t += 0.01;
    f->processImu(imuAt(t));
  }
  benchmark::DoNotOptimize(f->y());
}
BENCHMARK(BM_MbcfImuStep);

void BM_MbcfGpsUpdate(benchmark::State& state) {
  auto f = initialized<MbcfFilter>(MbcfParams());
  const double t = 0.0;  // the filter's own time: no prediction, the update alone
  for (auto _ : state) {
    f->processGps(gpsAt(t));
  }
  benchmark::DoNotOptimize(f->y());
}
BENCHMARK(BM_MbcfGpsUpdate);

void BM_MbcfCompassCorrection(benchmark::State& state) {
  auto f = initialized<MbcfFilter>(MbcfParams());
  const double t = 0.0;  // the filter's own time: no prediction, the update alone
  for (auto _ : state) {
    f->processCompass(compassAt(t));
  }
  benchmark::DoNotOptimize(f->attitude());
}
BENCHMARK(BM_MbcfCompassCorrection);

void BM_FrontendBufferedImu(benchmark::State& state) {
  // The whole path of one IMU message: validation, reorder buffer, IC prediction.
  auto f = initialized<IcFilter>(IcParams());
  double t = 0.0;
  for (auto _ : state) {
    t += 0.01;
    f->addImu(imuAt(t));
  }
  benchmark::DoNotOptimize(f->nominal().position_ned);
}
BENCHMARK(BM_FrontendBufferedImu);

}  // namespace
}  // namespace asv_estimation

BENCHMARK_MAIN();
