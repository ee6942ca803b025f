// Analytic test scene shared by the tests and the benchmark: a nodding scanner on a platform that
// rocks with a known sinusoidal attitude and translates at constant velocity, in front of a wall
// (plane) and a vertical retro-reflective pole (cylinder). Ranges are ray-cast with the TRUE
// continuous pose at every beam's own time, so the truth is exact (plus optional Gaussian noise).
#pragma once

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "asv_laser_assembler/assembler_config.h"
#include "asv_laser_assembler/types.h"

namespace asv_laser_assembler {
namespace test {

struct Motion {
  Eigen::Vector3d position0{0.0, 0.0, 0.0};                         // [m]
  Eigen::Vector3d velocity{0.5, 0.1, 0.0};                          // [m/s]
  double roll_amplitude = 5.0 * M_PI / 180.0, roll_period = 2.3;    // [rad], [s]
  double pitch_amplitude = 3.0 * M_PI / 180.0, pitch_period = 3.1;  // [rad], [s]
  double yaw0 = 0.1, yaw_rate = 0.02;                               // [rad], [rad/s]
  double nod_center = 0.05, nod_amplitude = 0.3, nod_period = 4.0;  // [rad], [rad], [s]
  double nod_phase = 0.0;                                           // [rad]
  // Motor stall: the true nod angle stands still over [hold_begin, hold_end) [s] and then goes
  // on from where it stopped (default: never).
  double hold_begin = std::numeric_limits<double>::infinity();
  double hold_end = std::numeric_limits<double>::infinity();

  double roll(double t) const { return roll_amplitude * std::sin(2.0 * M_PI * t / roll_period); }
  double pitch(double t) const {
    return pitch_amplitude * std::sin(2.0 * M_PI * t / pitch_period + 0.7);
  }
  double yaw(double t) const { return yaw0 + yaw_rate * t; }
  Eigen::Vector3d position(double t) const { return position0 + t * velocity; }
  Eigen::Quaterniond attitude(double t) const {
    return Eigen::Quaterniond(rotationFromRpy(roll(t), pitch(t), yaw(t)));
  }
  /// [rad] true nod angle at laser-clock time t
  double nod(double t) const {
    const double u = t < hold_begin ? t : (t < hold_end ? hold_begin : t - (hold_end - hold_begin));
    return nod_center + nod_amplitude * std::sin(2.0 * M_PI * u / nod_period + nod_phase);
  }
};

struct Scene {
  // Wall: points p with wall_normal . p = wall_offset, between wall_z_min and wall_z_max.
  Eigen::Vector3d wall_normal{1.0, 0.0, 0.0};
  double wall_offset = 12.0;                   // [m]
  double wall_z_min = -0.5, wall_z_max = 4.0;  // [m]
  float wall_intensity = 1000.0f;
  bool has_wall = true;
  // Pole: vertical cylinder.
  bool has_pole = true;
  Eigen::Vector2d pole_xy{6.0, 0.5};           // [m]
  double pole_radius = 0.05;                   // [m]
  double pole_z_min = -0.5, pole_z_max = 3.0;  // [m]
  float pole_intensity = 4000.0f;

  /// Range along the ray (origin o, unit direction d), +inf when nothing is hit.
  double cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, float* intensity) const {
    double best = std::numeric_limits<double>::infinity();
    if (has_wall) {
      const double nd = wall_normal.dot(d);
      if (std::abs(nd) > 1e-12) {
        const double r = (wall_offset - wall_normal.dot(o)) / nd;
        const double z = o.z() + r * d.z();
        if (r > 0.0 && z >= wall_z_min && z <= wall_z_max && r < best) {
          best = r;
          *intensity = wall_intensity;
        }
      }
    }
    if (has_pole) {
      const Eigen::Vector2d oc = o.head<2>() - pole_xy;
      const Eigen::Vector2d dxy = d.head<2>();
      const double a = dxy.squaredNorm();
      const double b = 2.0 * oc.dot(dxy);
      const double c = oc.squaredNorm() - pole_radius * pole_radius;
      const double disc = b * b - 4.0 * a * c;
      if (a > 1e-12 && disc >= 0.0) {
        const double r = (-b - std::sqrt(disc)) / (2.0 * a);
        const double z = o.z() + r * d.z();
        if (r > 0.0 && z >= pole_z_min && z <= pole_z_max && r < best) {
          best = r;
          *intensity = pole_intensity;
        }
      }
    }
    return best;
  }
};

/// Calibration of the simulated scanner (what a perfect calibration file would say).
inline AssemblerConfig sceneCalibration() {
  AssemblerConfig c;
  c.base_to_mount.setIdentity();
  c.base_to_mount.translation() = Eigen::Vector3d(1.2, 0.0, 0.4);
  c.base_to_mount.linear() = rotationFromRpy(0.0, 0.03, 0.0);
  c.nod_axis_in_mount = -Eigen::Vector3d::UnitY();
  c.encoder_zero = 0.02;  // encoder reads 0.02 rad when the nod angle is 0
  c.encoder_scale = 1.0;
  c.encoder_time_offset = 0.004;  // motor clock runs 4 ms ahead of the laser clock
  c.axis_to_laser.setIdentity();
  c.axis_to_laser.translation() = Eigen::Vector3d(0.03, 0.0, 0.06);
  c.axis_to_laser.linear() = rotationFromRpy(0.0, 0.0, 0.01);
  c.max_scan_duration = 0.05;
  c.range_min = 0.1;
  c.range_max = 30.0;
  c.max_encoder_gap = 0.05;
  c.stall_timeout = 0.5;
  c.stall_tolerance = 1e-5;
  c.max_pose_gap = 0.05;
  c.sweep_mode = SweepMode::kHalf;
  c.reversal_hysteresis = 0.0087;
  c.min_sweep_points = 100;
  return c;
}

struct SimulatedScan {
  double stamp = 0.0;
  std::vector<float> ranges, intensities;
  ScanView view(double angle_min, double angle_increment, double time_increment) const {
    ScanView v;
    v.stamp = stamp;
    v.angle_min = angle_min;
    v.angle_increment = angle_increment;
    v.time_increment = time_increment;
    v.range_min = 0.02;
    v.range_max = 60.0;
    v.ranges = ranges.data();
    v.num_ranges = ranges.size();
    v.intensities = intensities.data();
    v.num_intensities = intensities.size();
    return v;
  }
};

/// A Hokuyo UTM-30LX-like scanner (1081 beams over 270 deg, 40 Hz) in the scene.
struct Simulator {
  Motion motion;
  Scene scene;
  AssemblerConfig calibration = sceneCalibration();
  int num_beams = 1081;
  double angle_min = -135.0 * M_PI / 180.0;
  double angle_increment = 0.25 * M_PI / 180.0;
  double scan_period = 0.025;              // [s]
  double time_increment = 0.025 / 1440.0;  // [s] 1440 steps per revolution
  double range_noise = 0.0;                // [m] standard deviation
  std::mt19937 rng{42};

  /// True laser pose (fixed <- laser) at laser-clock time t.
  Eigen::Isometry3d laserPose(double t) const {
    Eigen::Isometry3d world_base = Eigen::Isometry3d::Identity();
    world_base.translation() = motion.position(t);
    world_base.linear() = motion.attitude(t).toRotationMatrix();
    const Eigen::Isometry3d axis_rotation(
        Eigen::AngleAxisd(motion.nod(t), calibration.nod_axis_in_mount));
    return world_base * calibration.base_to_mount * axis_rotation * calibration.axis_to_laser;
  }
  /// Raw encoder reading at motor-clock time t_motor.
  double encoderReading(double t_motor) const {
    const double t_laser = t_motor - calibration.encoder_time_offset;
    return motion.nod(t_laser) / calibration.encoder_scale + calibration.encoder_zero;
  }

  SimulatedScan scan(double stamp) {
    SimulatedScan s;
    s.stamp = stamp;
    s.ranges.resize(num_beams);
    s.intensities.resize(num_beams);
    std::normal_distribution<double> noise(0.0, 1.0);
    for (int i = 0; i < num_beams; ++i) {
      const double t = stamp + i * time_increment;
      const Eigen::Isometry3d pose = laserPose(t);
      const double a = angle_min + i * angle_increment;
      const Eigen::Vector3d d = pose.linear() * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
      float intensity = 0.0f;
      double r = scene.cast(pose.translation(), d, &intensity);
      if (std::isfinite(r)) r += range_noise * noise(rng);
      s.ranges[i] = static_cast<float>(r);
      s.intensities[i] = intensity;
    }
    return s;
  }
};

/// Feeds encoder (100 Hz) and pose (100 Hz) samples over [t0, t1] into anything with
/// addEncoderSample / addPoseSample; `flat` drops roll and pitch (the paper's 2D baseline).
template <typename Sink>
void feedStreams(const Simulator& sim, double t0, double t1, Sink* sink, bool flat = false) {
  for (double t = t0; t <= t1 + 1e-9; t += 0.01) {
    sink->addEncoderSample(t + sim.calibration.encoder_time_offset,
                           sim.encoderReading(t + sim.calibration.encoder_time_offset));
    const Eigen::Quaterniond q =
        flat ? Eigen::Quaterniond(Eigen::AngleAxisd(sim.motion.yaw(t), Eigen::Vector3d::UnitZ()))
             : sim.motion.attitude(t);
    sink->addPoseSample(t, sim.motion.position(t), q);
  }
}

}  // namespace test
}  // namespace asv_laser_assembler
