// Time per double of text (Google Benchmark): formatDouble against the two ways the writers
// used to take, snprintf("%.*g") and `os << setprecision(p) << value`, at the precisions of the
// trajectory files (17) and the metrics CSV (12), on values like a trajectory's columns.
#include "asv_common/number_format.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <iomanip>
#include <random>
#include <sstream>
#include <vector>

namespace asv_common {
namespace {

// Rows of t, x, y, z, qx, qy, qz, qw as the TUM writer sees them: Unix stamps at 100 Hz,
// positions within a few hundred metres, unit quaternion components.
const std::vector<double>& trajectoryValues() {
  static const std::vector<double> values = [] {
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::vector<double> v;
    double t = 1380000000.0 + 0.123456789;
    for (int row = 0; row < 1024; ++row) {
      t += 0.01 + 1e-6 * unit(rng);
      v.push_back(t);
      for (int i = 0; i < 3; ++i) v.push_back(300.0 * unit(rng));
      for (int i = 0; i < 4; ++i) v.push_back(unit(rng));
    }
    return v;
  }();
  return values;
}

void BM_FormatDouble(benchmark::State& state) {
  const int precision = static_cast<int>(state.range(0));
  const std::vector<double>& values = trajectoryValues();
  char buffer[kFormatDoubleMaxChars];
  std::size_t i = 0;
  for (auto _ : state) {
    char* end = formatDouble(values[i], precision, buffer);
    benchmark::DoNotOptimize(end);
    benchmark::ClobberMemory();
    if (++i == values.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FormatDouble)->Arg(17)->Arg(12);

void BM_Snprintf(benchmark::State& state) {
  const int precision = static_cast<int>(state.range(0));
  const std::vector<double>& values = trajectoryValues();
  char buffer[kFormatDoubleMaxChars];
  std::size_t i = 0;
  for (auto _ : state) {
    int length = std::snprintf(buffer, sizeof buffer, "%.*g", precision, values[i]);
    benchmark::DoNotOptimize(length);
    benchmark::ClobberMemory();
    if (++i == values.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Snprintf)->Arg(17)->Arg(12);

// The old writers: operator<< into a stream (num_put, then snprintf inside libstdc++).
void BM_OstreamInsert(benchmark::State& state) {
  const std::vector<double>& values = trajectoryValues();
  std::ostringstream os;
  os << std::setprecision(static_cast<int>(state.range(0)));
  std::size_t i = 0;
  for (auto _ : state) {
    os << values[i] << ' ';
    if (++i == values.size()) {
      i = 0;
      os.str(std::string());  // keep the buffer small; amortised over 8192 values
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_OstreamInsert)->Arg(17)->Arg(12);

// The new writers: appended to a line buffer, written in blocks.
void BM_AppendDouble(benchmark::State& state) {
  const int precision = static_cast<int>(state.range(0));
  const std::vector<double>& values = trajectoryValues();
  std::string text;
  std::size_t i = 0;
  for (auto _ : state) {
    appendDouble(text, values[i], precision);
    text.push_back(' ');
    if (++i == values.size()) {
      i = 0;
      text.clear();
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_AppendDouble)->Arg(17)->Arg(12);

}  // namespace
}  // namespace asv_common

BENCHMARK_MAIN();
