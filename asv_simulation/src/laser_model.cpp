#include "asv_simulation/laser_model.h"

#include <cmath>
#include <limits>

#include "asv_simulation/frames.h"

namespace asv_simulation {

LaserModel::LaserModel(const LaserParameters& p, const std::string& session, std::uint64_t seed)
    : parameters_(p), scene_(session), motor_(p.motor), rng_(seed, kStreamLaser) {
  scan_period_s_ = 1.0 / p.clock.rate_hz;
  time_increment_s_ = scan_period_s_ / p.revolution_steps;
  scan_.angle_min_rad = -0.5 * p.field_of_view_rad;
  scan_.angle_increment_rad = p.field_of_view_rad / (p.beam_count - 1);
  scan_.time_increment_s = time_increment_s_;
  scan_.scan_time_s = scan_period_s_;
  scan_.range_min_m = p.range_min_m;
  scan_.range_max_m = p.range_max_m;
}

void LaserModel::castBeam(int beam, double time_s, const Eigen::Isometry3d& map_from_base) {
  Eigen::Isometry3d base_from_mount = Eigen::Isometry3d::Identity();
  base_from_mount.translate(parameters_.mount.translation_m);
  base_from_mount.rotate(parameters_.mount.rotation);
  const Eigen::Isometry3d map_from_laser =
      map_from_base * base_from_mount *
      frames::laserInMount(motor_.angle(time_s), parameters_.mountFromLaserZero());
  const double alpha = scan_.angle_min_rad + beam * scan_.angle_increment_rad;
  const Eigen::Vector3d direction =
      map_from_laser.linear() * Eigen::Vector3d(std::cos(alpha), std::sin(alpha), 0.0);
  const RayHit hit = scene_.cast(map_from_laser.translation(), direction, parameters_.range_max_m,
                                 &rng_, &candidates_);
  float range = std::numeric_limits<float>::infinity();  // REP-117: no return
  float intensity = 0.0f;
  if (hit.hit) {
    const SurfaceMaterial& m = scene_.material(hit.material);
    const double measured = hit.range_m + rng_.normal(m.range_noise_std_m);
    const double incidence = std::abs(hit.normal_map.dot(direction));
    intensity = static_cast<float>(
        std::max(0.0, m.intensity * (0.3 + 0.7 * incidence) *
                          (1.0 + rng_.normal(parameters_.intensity_noise_fraction))));
    if (measured < parameters_.range_min_m) {
      range = -std::numeric_limits<float>::infinity();  // REP-117: too close
    } else if (measured <= parameters_.range_max_m) {
      range = static_cast<float>(measured);
    } else {
      intensity = 0.0f;
    }
  }
  scan_.ranges_m[beam] = range;
  scan_.intensities[beam] = intensity;
}

void LaserModel::advance(const TruthSnapshot& previous, const TruthSnapshot& current,
                         SampleSink* sink) {
  const double t0 = previous.time_s, t1 = current.time_s;
  if (!(t1 > t0)) return;
  const Eigen::Quaterniond& q0 = previous.state.orientation_map_base;
  const Eigen::Quaterniond& q1 = current.state.orientation_map_base;
  while (true) {
    const double scan_start = scan_index_ * scan_period_s_;
    const double beam_time = scan_start + next_beam_ * time_increment_s_;
    if (beam_time > t1 + 1e-9) break;
    if (next_beam_ == 0) {
      scan_.ranges_m.assign(parameters_.beam_count, 0.0f);
      scan_.intensities.assign(parameters_.beam_count, 0.0f);
      scan_.time.true_time_s = scan_start;
      const double jitter =
          parameters_.clock.stamp_jitter_std_s * std::max(-3.0, std::min(3.0, rng_.normal()));
      scan_.time.stamp_s = scan_start + parameters_.clock.clock_offset_s + jitter;
      // During one scan (25 ms) the scanner moves centimetres: 5 m of margin covers the boat
      // speed, the lever arm swing and the optical offset.
      candidates_ = scene_.near(current.state.position_map_m, parameters_.range_max_m + 5.0);
    }
    if (beam_time >= t0 - 1e-9) {
      const double s = std::max(0.0, std::min(1.0, (beam_time - t0) / (t1 - t0)));
      Eigen::Isometry3d map_from_base = Eigen::Isometry3d::Identity();
      map_from_base.translate((1.0 - s) * previous.state.position_map_m +
                              s * current.state.position_map_m);
      map_from_base.rotate(q0.slerp(s, q1));
      castBeam(next_beam_, beam_time, map_from_base);
    }  // beams before the first snapshot (t < 0) stay empty (range 0 = invalid)
    if (++next_beam_ >= parameters_.beam_count) {
      sink->onLaserScan(scan_);
      next_beam_ = 0;
      ++scan_index_;
    }
  }
}

EncoderModel::EncoderModel(const EncoderParameters& p, const NoddingMotorParameters& motor,
                           std::uint64_t seed)
    : SensorModel(p.clock, seed, kStreamEncoder), parameters_(p), motor_(motor) {}

void EncoderModel::sample(const TruthSnapshot& truth, const SampleTime& time, SampleSink* sink) {
  EncoderSample s;
  s.time = time;
  const double angle = motor_.angle(truth.time_s) + rng_.normal(parameters_.noise_std_rad);
  s.angle_rad = parameters_.resolution_rad > 0.0
                    ? parameters_.resolution_rad * std::round(angle / parameters_.resolution_rad)
                    : angle;
  sink->onEncoder(s);
}

}  // namespace asv_simulation
