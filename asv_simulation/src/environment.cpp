#include "asv_simulation/environment.h"

#include <algorithm>
#include <cmath>

namespace asv_simulation {

WindModel::WindModel(const WindParameters& parameters, std::uint64_t seed)
    : parameters_(parameters), rng_(seed, kStreamWind) {
  gust_speed_ = GaussMarkov(parameters.gust_speed_std_mps, parameters.gust_time_constant_s, &rng_);
  gust_direction_ =
      GaussMarkov(parameters.direction_std_rad, parameters.direction_time_constant_s, &rng_);
}

void WindModel::advance(double dt_s) {
  gust_speed_.advance(dt_s, &rng_);
  gust_direction_.advance(dt_s, &rng_);
}

Eigen::Vector3d WindModel::velocityMap() const {
  if (!parameters_.enabled) return Eigen::Vector3d::Zero();
  // Gusts never reverse the wind: the speed is floored at zero.
  const double speed = std::max(0.0, parameters_.mean_speed_mps + gust_speed_.value());
  const double direction = parameters_.direction_to_rad + gust_direction_.value();
  return Eigen::Vector3d(speed * std::cos(direction), speed * std::sin(direction), 0.0);
}

}  // namespace asv_simulation
