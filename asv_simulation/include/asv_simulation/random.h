// Deterministic random numbers: the same seed gives the same numbers on every platform.
//
// std::normal_distribution is implementation-defined, so a bag written on Debian and on Ubuntu
// would differ; mt19937_64's output sequence is fixed by the standard, and the transforms below
// are ours. Every noise source owns its stream (seed mixed with a stream id), so adding a sensor
// does not change the numbers any other sensor draws.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace asv_simulation {

class Rng {
 public:
  Rng(std::uint64_t seed, std::uint64_t stream_id) : engine_(mix(seed, stream_id)) {}

  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double low, double high) { return low + (high - low) * uniform(); }
  /// Standard normal (Marsaglia polar method).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u = 0.0, v = 0.0, s = 0.0;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double factor = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * factor;
    has_spare_ = true;
    return u * factor;
  }
  double normal(double std_dev) { return std_dev * normal(); }
  /// Exponentially distributed with the given mean.
  double exponential(double mean) { return -mean * std::log(1.0 - uniform()); }

 private:
  // SplitMix64 finaliser: nearby seeds and stream ids give unrelated engine states.
  static std::uint64_t mix(std::uint64_t seed, std::uint64_t stream_id) {
    std::uint64_t z = seed * 0x9E3779B97F4A7C15ULL + stream_id * 0xD1B54A32D192ED03ULL + 1;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// Stream ids of the noise sources; fixed so that a seed keeps its meaning across versions.
enum RngStream : std::uint64_t {
  kStreamWaves = 1,
  kStreamWind = 2,
  kStreamImu = 3,
  kStreamCompass = 4,
  kStreamGps = 5,
  kStreamTheodolite = 6,
  kStreamThrusterCommand = 7,
  kStreamGroundTruth = 8,
  kStreamLaser = 9,
  kStreamEncoder = 10,
};

}  // namespace asv_simulation
