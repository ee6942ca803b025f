// Nodding Hokuyo UTM-30LX-like scanner at the bow and its motor encoder. Every beam is cast at
// its own instant (per-beam time_increment) from the pose of that instant, interpolated
// between integration steps, so the motion blur of the paper is in the data.
#pragma once

#include <Eigen/Geometry>
#include <memory>

#include "asv_simulation/sensor_models.h"
#include "asv_simulation/shore_scene.h"

namespace asv_simulation {

struct NoddingMotorParameters {
  double center_rad = 0.0;      // mean tilt [rad], positive up
  double amplitude_rad = 0.35;  // half the nodding range [rad]
  double period_s = 4.0;        // one up and one down sweep [s]
};

/// The motor follows a sinusoid; both the laser and the encoder read it.
class NoddingMotor {
 public:
  explicit NoddingMotor(const NoddingMotorParameters& p) : p_(p) {}
  double angle(double time_s) const {
    return p_.center_rad +
           p_.amplitude_rad * std::sin(2.0 * 3.14159265358979323846 * time_s / p_.period_s);
  }

 private:
  NoddingMotorParameters p_;
};

struct LaserParameters {
  bool enabled = false;
  SensorClock clock;  // rate = scans per second [Hz]
  int beam_count = 1081;
  double field_of_view_rad = 4.71238898038469;  // 270 deg
  double revolution_steps = 1440;  // mirror steps per revolution: time_increment = 1/(rate*steps)
  double range_min_m = 0.1, range_max_m = 30.0;
  double intensity_noise_fraction = 0.05;
  StaticTransform mount;    // laser_mount in base_link
  StaticTransform optical;  // laser_mount -> laser_zero: optical frame at encoder angle 0
  Eigen::Isometry3d mountFromLaserZero() const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translate(optical.translation_m);
    t.rotate(optical.rotation);
    return t;
  }
  NoddingMotorParameters motor;
};

struct EncoderParameters {
  SensorClock clock;
  double resolution_rad = 0.0015;  // one count [rad]
  double noise_std_rad = 0.0;
};

class LaserModel {
 public:
  LaserModel(const LaserParameters& parameters, const std::string& session, std::uint64_t seed);
  /// Casts every beam whose time lies in (previous.time_s, current.time_s], interpolating the
  /// pose between the two snapshots, and emits each scan once its last beam is cast.
  void advance(const TruthSnapshot& previous, const TruthSnapshot& current, SampleSink* sink);
  const ShoreScene& scene() const { return scene_; }
  double timeIncrement() const { return time_increment_s_; }

 private:
  void castBeam(int beam, double time_s, const Eigen::Isometry3d& map_from_base);

  LaserParameters parameters_;
  ShoreScene scene_;
  NoddingMotor motor_;
  Rng rng_;
  double time_increment_s_ = 0.0, scan_period_s_ = 0.0;
  long scan_index_ = 0;
  int next_beam_ = 0;
  LaserScanSample scan_;
  ShoreScene::Candidates candidates_;  // primitives within reach during the current scan
};

class EncoderModel : public SensorModel {
 public:
  EncoderModel(const EncoderParameters& parameters, const NoddingMotorParameters& motor,
               std::uint64_t seed);

 protected:
  void sample(const TruthSnapshot& truth, const SampleTime& time, SampleSink* sink) override;

 private:
  EncoderParameters parameters_;
  NoddingMotor motor_;
};

}  // namespace asv_simulation
