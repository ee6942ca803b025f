// Wind (mean plus gusts) and current acting on the vessel; the waves live in wave_field.h.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "asv_simulation/random.h"

namespace asv_simulation {

struct WindParameters {
  bool enabled = false;
  double mean_speed_mps = 0.0;              // 10-min mean at deck height [m/s]
  double direction_to_rad = 0.0;            // direction the air moves toward, ENU from east [rad]
  double gust_speed_std_mps = 0.0;          // std of the speed fluctuation [m/s]
  double gust_time_constant_s = 10.0;       // correlation time of the speed fluctuation [s]
  double direction_std_rad = 0.0;           // std of the direction fluctuation [rad]
  double direction_time_constant_s = 60.0;  // its correlation time [s]
};

struct CurrentParameters {
  bool enabled = false;
  Eigen::Vector2d velocity_map_mps = Eigen::Vector2d::Zero();  // water velocity (east, north)
};

/// First-order Gauss-Markov process with exact discretisation (any step length keeps the
/// stationary standard deviation).
class GaussMarkov {
 public:
  GaussMarkov() = default;
  GaussMarkov(double std_dev, double time_constant_s, Rng* rng)
      : std_dev_(std_dev), time_constant_s_(time_constant_s), value_(rng->normal(std_dev)) {}
  double advance(double dt_s, Rng* rng) {
    if (std_dev_ <= 0.0) return value_ = 0.0;
    const double phi = std::exp(-dt_s / time_constant_s_);
    value_ = phi * value_ + std_dev_ * std::sqrt(1.0 - phi * phi) * rng->normal();
    return value_;
  }
  double value() const { return value_; }

 private:
  double std_dev_ = 0.0, time_constant_s_ = 1.0, value_ = 0.0;
};

class WindModel {
 public:
  WindModel(const WindParameters& parameters, std::uint64_t seed);
  void advance(double dt_s);
  /// Air velocity in map (horizontal) [m/s].
  Eigen::Vector3d velocityMap() const;

 private:
  WindParameters parameters_;
  Rng rng_;
  GaussMarkov gust_speed_, gust_direction_;
};

}  // namespace asv_simulation
