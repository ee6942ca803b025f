// Analytic geometry: a wall and a vertical pole scanned by the nodding laser while the platform
// rocks (roll 5 deg, pitch 3 deg) and translates (0.5 m/s). With the true pose the wall must be a
// plane within the range noise and the pole vertical; with roll and pitch ignored (the paper's 2D
// baseline) both must come out distorted.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "analytic_scene.h"
#include "asv_laser_assembler/geometry_fit.h"
#include "asv_laser_assembler/laser_assembler.h"
#include "asv_laser_assembler/pole_analysis.h"

namespace asv_laser_assembler {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::vector<Sweep> assemble(test::Simulator* sim, double t_end, bool flat) {
  LaserAssembler assembler(sim->calibration);
  test::feedStreams(*sim, -0.1, t_end + 0.1, &assembler, flat);
  for (double t = 0.0; t < t_end; t += sim->scan_period) {
    const test::SimulatedScan scan = sim->scan(t);
    EXPECT_TRUE(
        assembler.addScan(scan.view(sim->angle_min, sim->angle_increment, sim->time_increment)));
  }
  assembler.flush();
  EXPECT_EQ(assembler.counters().beams_no_pose, 0u);
  EXPECT_EQ(assembler.counters().beams_no_encoder, 0u);
  return assembler.takeSweeps();
}

Points3d pointsWithIntensity(const Sweep& sweep, float intensity) {
  Points3d out;
  for (const SweepPoint& p : sweep.points) {
    if (p.intensity == intensity) out.emplace_back(p.x, p.y, p.z);
  }
  return out;
}

struct SweepFigures {
  double wall_rms = 0.0, wall_normal_error = 0.0, wall_offset_error = 0.0;
  double wall_noise_rms = 0.0;  // [m] what range noise alone gives: sigma * RMS(cos incidence)
  double pole_rms = 0.0, pole_inclination = 0.0;
};

SweepFigures measure(const test::Simulator& sim, const Sweep& sweep) {
  SweepFigures f;
  const PlaneFit wall = fitPlane(pointsWithIntensity(sweep, sim.scene.wall_intensity));
  EXPECT_TRUE(wall.valid);
  EXPECT_GT(wall.num_points, 5000u);
  f.wall_rms = wall.rms_distance;
  f.wall_normal_error = std::acos(std::min(1.0, std::abs(wall.normal.dot(sim.scene.wall_normal))));
  f.wall_offset_error = std::abs(wall.centroid.dot(sim.scene.wall_normal) - sim.scene.wall_offset);
  // Range noise acts along the beam; only its component along the wall normal is plane error.
  double sum_cos2 = 0.0;
  std::size_t n = 0;
  for (const SweepPoint& p : sweep.points) {
    if (p.intensity != sim.scene.wall_intensity) continue;
    const Eigen::Vector3d beam =
        (Eigen::Vector3d(p.x, p.y, p.z) - Eigen::Vector3d(p.origin_x, p.origin_y, p.origin_z))
            .normalized();
    sum_cos2 += std::pow(beam.dot(sim.scene.wall_normal), 2);
    ++n;
  }
  f.wall_noise_rms = sim.range_noise * std::sqrt(sum_cos2 / static_cast<double>(n));
  PoleExtraction extraction;
  extraction.min_intensity = 0.5f * (sim.scene.wall_intensity + sim.scene.pole_intensity);
  const PoleResult pole = analysePole(sweep, extraction);
  EXPECT_TRUE(pole.valid);
  EXPECT_GT(pole.num_points, 100u);
  f.pole_rms = pole.rms_distance;
  f.pole_inclination = pole.inclination;
  return f;
}

TEST(AssemblerGeometry, TruePoseGivesFlatWallAndVerticalPole) {
  test::Simulator sim;
  sim.range_noise = 0.01;
  const std::vector<Sweep> sweeps = assemble(&sim, 6.0, false);
  // Nod period 4 s starting mid-stroke: reversals at 1 s and 3 s and 5 s -> 4 half sweeps.
  ASSERT_EQ(sweeps.size(), 4u);
  for (std::size_t k = 1; k + 1 < sweeps.size(); ++k) {  // the two complete strokes
    const SweepFigures f = measure(sim, sweeps[k]);
    std::printf(
        "[true pose] sweep %zu: wall RMS %.4f m (range noise alone %.4f m), normal error "
        "%.4f deg, offset error %.4f m; pole RMS %.4f m, inclination %.3f deg\n",
        k, f.wall_rms, f.wall_noise_rms, f.wall_normal_error / kDeg, f.wall_offset_error,
        f.pole_rms, f.pole_inclination / kDeg);
    // The wall is as flat as the range noise allows: no distortion on top of it.
    EXPECT_NEAR(f.wall_rms, f.wall_noise_rms, 0.05 * f.wall_noise_rms);
    EXPECT_LT(f.wall_normal_error, 0.05 * kDeg);
    EXPECT_LT(f.wall_offset_error, 0.003);
    EXPECT_LT(f.pole_inclination, 0.3 * kDeg);
    // Surface points of a cylinder lie within its radius of the axis (plus noise); the best line
    // can only be closer.
    EXPECT_LT(f.pole_rms, std::hypot(sim.scene.pole_radius, sim.range_noise));
  }
}

TEST(AssemblerGeometry, IgnoringRollAndPitchDistorts) {
  test::Simulator sim;
  sim.range_noise = 0.01;
  const std::vector<Sweep> truth = assemble(&sim, 6.0, false);
  test::Simulator sim_flat;
  sim_flat.range_noise = 0.01;
  const std::vector<Sweep> flat = assemble(&sim_flat, 6.0, true);
  ASSERT_EQ(flat.size(), truth.size());
  for (std::size_t k = 1; k + 1 < flat.size(); ++k) {
    const SweepFigures t = measure(sim, truth[k]);
    const SweepFigures f = measure(sim_flat, flat[k]);
    std::printf(
        "[2D baseline] sweep %zu: wall RMS %.4f m (true pose %.4f), normal error %.3f deg; "
        "pole RMS %.4f m (%.4f), inclination %.3f deg (%.3f)\n",
        k, f.wall_rms, t.wall_rms, f.wall_normal_error / kDeg, f.pole_rms, t.pole_rms,
        f.pole_inclination / kDeg, t.pole_inclination / kDeg);
    EXPECT_GT(f.wall_rms, 2.0 * t.wall_rms);
    EXPECT_GT(f.pole_rms, 1.5 * t.pole_rms);
    EXPECT_GT(f.pole_inclination, 0.5 * kDeg);
    EXPECT_GT(f.pole_inclination, 5.0 * t.pole_inclination);
  }
}

TEST(AssemblerGeometry, SensorOriginIsTheTrueLaserPositionAtBeamTime) {
  test::Simulator sim;
  const std::vector<Sweep> sweeps = assemble(&sim, 2.0, false);
  ASSERT_FALSE(sweeps.empty());
  double max_origin_error = 0.0, max_point_error = 0.0;
  for (const Sweep& sweep : sweeps) {
    for (const SweepPoint& p : sweep.points) {
      const double t = sweep.start_time + static_cast<double>(p.t_offset);
      const Eigen::Isometry3d laser = sim.laserPose(t);
      const Eigen::Vector3d origin(p.origin_x, p.origin_y, p.origin_z);
      max_origin_error = std::max(max_origin_error, (origin - laser.translation()).norm());
      // Noise-free: the point must lie on its true ray, at the cast range from the origin.
      const Eigen::Vector3d point(p.x, p.y, p.z);
      const Eigen::Vector3d in_laser = laser.inverse() * point;
      max_point_error = std::max(max_point_error, std::abs(in_laser.z()));
    }
  }
  std::printf("max sensor-origin error %.2e m, max out-of-scan-plane error %.2e m\n",
              max_origin_error, max_point_error);
  // float32 output and a float32 t_offset over 2 s at ~1 m/s of laser motion.
  EXPECT_LT(max_origin_error, 2e-5);
  // 100 Hz pose and encoder samples, linear/slerp in between vs the true sinusoids.
  EXPECT_LT(max_point_error, 5e-4);
}

TEST(AssemblerGeometry, PerBeamResultEqualsTheModelEquationWithInterpolatedInputs) {
  test::Simulator sim;
  AssemblerConfig config = sim.calibration;
  config.min_sweep_points = 1;
  LaserAssembler assembler(config);
  test::feedStreams(sim, 0.0, 2.0, &assembler);
  const double stamp = 1.5017;  // mid-stroke, between samples of both streams
  const test::SimulatedScan scan = sim.scan(stamp);
  ASSERT_TRUE(assembler.addScan(scan.view(sim.angle_min, sim.angle_increment, sim.time_increment)));
  assembler.flush();
  const std::vector<Sweep> sweeps = assembler.takeSweeps();
  ASSERT_EQ(sweeps.size(), 1u);
  const Sweep& sweep = sweeps[0];
  // Reference: the model equation evaluated independently per beam with the buffers' own lookups.
  std::size_t k = 0;
  double max_error = 0.0;
  for (int i = 0; i < sim.num_beams; ++i) {
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r < config.range_min || r > config.range_max) continue;
    ASSERT_LT(k, sweep.points.size());
    const double t = stamp + i * sim.time_increment;
    double encoder = 0.0;
    ASSERT_EQ(
        assembler.encoderBuffer().interpolate(t + config.encoder_time_offset, 1.0, 10.0, &encoder),
        LookupStatus::kOk);
    Eigen::Vector3d position;
    Eigen::Quaterniond attitude;
    ASSERT_EQ(assembler.poseBuffer().interpolate(t, 1.0, &position, &attitude), LookupStatus::kOk);
    Eigen::Isometry3d world_base = Eigen::Isometry3d::Identity();
    world_base.translation() = position;
    world_base.linear() = attitude.toRotationMatrix();
    const Eigen::Isometry3d axis(Eigen::AngleAxisd(
        config.encoder_scale * (encoder - config.encoder_zero), config.nod_axis_in_mount));
    const double a = sim.angle_min + i * sim.angle_increment;
    const Eigen::Vector3d expected = world_base * config.base_to_mount * axis *
                                     config.axis_to_laser *
                                     Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.0);
    const SweepPoint& p = sweep.points[k++];
    max_error = std::max(max_error, (Eigen::Vector3d(p.x, p.y, p.z) - expected).norm());
    EXPECT_NEAR(p.t_offset, t - sweep.start_time, 1e-6);
  }
  EXPECT_EQ(k, sweep.points.size());
  EXPECT_GT(k, 200u);
  std::printf("per-beam recurrence vs model equation: max difference %.2e m over %zu points\n",
              max_error, k);
  EXPECT_LT(max_error, 1e-5);  // float32 rounding of ~12 m coordinates
}

}  // namespace
}  // namespace asv_laser_assembler
