// Timing of the window prediction (one residual evaluation with derivatives) and of a whole fit.
#include "asv_model_identification/fossen_model.h"
#include "asv_model_identification/identifier.h"

#include <asv_estimation/boat_model.h>
#include <asv_estimation/mb3d_filter.h>

#include <benchmark/benchmark.h>
#include <ceres/jet.h>

#include <cmath>

namespace {

using namespace asv_model_identification;

void BM_Rk4StepDouble(benchmark::State& state) {
  const ParameterVector p = parametersOf(asv_estimation::BoatModelParams());
  double x[12] = {0.0, 0.0, 0.01, 0.02, 0.01, 0.3, 1.0, 0.1, 0.01, 0.02, 0.01, 0.1};
  const double tau[6] = {60.0, 0.0, 0.0, 0.0, 2.0, 10.0};
  for (auto _ : state) {
    rk4Step(tau, p.data(), 155.0, 0.0, 0.01, x);
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_Rk4StepDouble);

void BM_Rk4StepJet13(benchmark::State& state) {
  using J = ceres::Jet<double, 13>;
  const ParameterVector pd = parametersOf(asv_estimation::BoatModelParams());
  J p[kParameterCount];
  for (int i = 0; i < kParameterCount; ++i) p[i] = J(pd(i), i);
  J x[12];
  for (int i = 0; i < 12; ++i) x[i] = J(0.01 * i);
  const double tau[6] = {60.0, 0.0, 0.0, 0.0, 2.0, 10.0};
  const J eq(0.0, 12);
  for (auto _ : state) {
    rk4Step(tau, p, 155.0, eq, 0.01, x);
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_Rk4StepJet13);

void BM_IdentifySurge60s(benchmark::State& state) {
  Recording r;
  double u = 0.0, thrust = 0.0;
  for (int k = 0; k <= 6000; ++k) {
    if (k % 10 == 0) {
      thrust = (k / 500) % 2 == 0 ? 80.0 : 0.0;
      WrenchSample w;
      w.stamp = k * 0.01;
      w.wrench(0) = thrust;
      w.max_abs_thrust_n = thrust / 2.0;
      r.addWrench(w);
    }
    MotionSample s;
    s.stamp = k * 0.01;
    s.state(6) = u;
    r.addMotion(s);
    u = thrust / 120.0 + (u - thrust / 120.0) * std::exp(-120.0 * 0.01 / 155.0);
  }
  IdentificationOptions o;
  for (auto _ : state) {
    benchmark::DoNotOptimize(identifyModel(r, asv_estimation::BoatModelParams(), o));
  }
}
BENCHMARK(BM_IdentifySurge60s)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
