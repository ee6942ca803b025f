#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>

#include "asv_simulation/frames.h"
#include "asv_simulation/sensor_models.h"

namespace asv_simulation {

GpsErrorModel::GpsErrorModel(const GpsParameters& p, std::uint64_t seed)
    : parameters_(p), rng_(seed, kStreamGps) {
  offset_[0] = GaussMarkov(p.offset_horizontal_std_m, p.offset_time_constant_s, &rng_);
  offset_[1] = GaussMarkov(p.offset_horizontal_std_m, p.offset_time_constant_s, &rng_);
  offset_[2] = GaussMarkov(p.offset_vertical_std_m, p.offset_time_constant_s, &rng_);
  // The receiver starts with some constellation: its offset is already there at t = 0.
  const double sx = rng_.normal(), sy = rng_.normal(), sz = rng_.normal();
  step_offset_ = Eigen::Vector3d(p.step_horizontal_std_m * sx, p.step_horizontal_std_m * sy,
                                 p.step_vertical_std_m * sz);
  next_step_time_s_ =
      p.step_mean_interval_s > 0.0 ? rng_.exponential(p.step_mean_interval_s) : -1.0;
  next_dropout_time_s_ =
      p.dropout_mean_interval_s > 0.0 ? rng_.exponential(p.dropout_mean_interval_s) : -1.0;
}

Eigen::Vector3d GpsErrorModel::next(double time_s, bool* available) {
  const double dt = std::max(0.0, time_s - last_time_s_);
  last_time_s_ = time_s;
  for (GaussMarkov& o : offset_) o.advance(dt, &rng_);
  while (next_step_time_s_ >= 0.0 && time_s >= next_step_time_s_) {
    const double sx = rng_.normal(), sy = rng_.normal(), sz = rng_.normal();
    step_offset_ = Eigen::Vector3d(parameters_.step_horizontal_std_m * sx,
                                   parameters_.step_horizontal_std_m * sy,
                                   parameters_.step_vertical_std_m * sz);
    step_times_s_.push_back(next_step_time_s_);
    next_step_time_s_ += rng_.exponential(parameters_.step_mean_interval_s);
  }
  while (next_dropout_time_s_ >= 0.0 && time_s >= next_dropout_time_s_) {
    dropout_end_time_s_ =
        next_dropout_time_s_ + rng_.exponential(parameters_.dropout_mean_duration_s);
    next_dropout_time_s_ =
        dropout_end_time_s_ + rng_.exponential(parameters_.dropout_mean_interval_s);
  }
  *available = time_s >= dropout_end_time_s_;
  const double wx = rng_.normal(), wy = rng_.normal(), wz = rng_.normal();
  Eigen::Vector3d error(offset_[0].value() + parameters_.white_horizontal_std_m * wx,
                        offset_[1].value() + parameters_.white_horizontal_std_m * wy,
                        offset_[2].value() + parameters_.white_vertical_std_m * wz);
  error += step_offset_;
  if (rng_.uniform() < parameters_.multipath_probability) {
    const double size = rng_.uniform(parameters_.multipath_min_m, parameters_.multipath_max_m);
    const double direction = rng_.uniform(0.0, 2.0 * frames::kPi);
    error += size * frames::horizontalDirection(direction);
    if (*available) ++multipath_count_;
  }
  return error;
}

struct GpsModel::Geodesy {
  explicit Geodesy(const GpsParameters& p)
      : local(p.datum_latitude_deg, p.datum_longitude_deg, p.datum_height_m) {}
  GeographicLib::LocalCartesian local;  // map ENU at the datum on the WGS84 ellipsoid
};

GpsModel::GpsModel(const GpsParameters& p, std::uint64_t seed)
    : SensorModel(p.clock, seed, kStreamGps),
      parameters_(p),
      errors_(p, seed),
      geodesy_(new Geodesy(p)) {}

GpsModel::~GpsModel() = default;

void GpsModel::sample(const TruthSnapshot& truth, const SampleTime& time, SampleSink* sink) {
  bool available = false;
  const Eigen::Vector3d error = errors_.next(truth.time_s, &available);
  if (!available) return;
  GpsSample s;
  s.time = time;
  s.true_antenna_map_m = truth.state.position_map_m +
                         truth.state.orientation_map_base * parameters_.mount.translation_m;
  s.error_map_m = error;
  const Eigen::Vector3d measured = s.true_antenna_map_m + error;
  geodesy_->local.Reverse(measured.x(), measured.y(), measured.z(), s.latitude_deg, s.longitude_deg,
                          s.altitude_m);
  const double h2 = parameters_.reported_horizontal_std_m * parameters_.reported_horizontal_std_m;
  const double v2 = parameters_.reported_vertical_std_m * parameters_.reported_vertical_std_m;
  s.position_variance_enu_m2 = Eigen::Vector3d(h2, h2, v2);
  error_sum_m_ += error.head<2>().norm();
  ++fixes_;
  sink->onGps(s);
}

}  // namespace asv_simulation
