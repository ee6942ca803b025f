// Nodding laser: ray casting against the analytic shore scene, scan and encoder timing, the
// seasonal variants, and a static scan of the boathouse wall reconstructed on its plane.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "asv_simulation/laser_model.h"
#include "asv_simulation/simulator.h"
#include "test_helpers.h"

using namespace asv_simulation;

TEST(ShoreScene, RaysHitWallsPoleAndShoreAtTheirAnalyticRangesAndWaterGivesNothing) {
  const ShoreScene scene("october");
  Rng rng(1, kStreamLaser);
  // Boathouse front wall at y = 78 m: 18 m north of (110, 60), normal facing the water (-y).
  RayHit hit = scene.cast(Eigen::Vector3d(110, 60, 1), Eigen::Vector3d::UnitY(), 30.0, &rng);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, 18.0, 1e-9);
  EXPECT_NEAR((hit.normal_map - Eigen::Vector3d(0, -1, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(scene.material(hit.material).name, "boathouse");
  // Looking 10 deg down from 1 m: the water 5.67 m ahead swallows the beam.
  const double down = 10.0 * frames::kPi / 180.0;
  hit = scene.cast(Eigen::Vector3d(110, 60, 1), Eigen::Vector3d(0, std::cos(down), -std::sin(down)),
                   30.0, &rng);
  EXPECT_FALSE(hit.hit);
  EXPECT_TRUE(hit.water);
  EXPECT_NEAR(hit.range_m, 1.0 / std::sin(down), 1e-9);
  // The reflective pole (radius 5 cm at (45, 70)) from 10 m south.
  hit = scene.cast(Eigen::Vector3d(45, 60, 1.5), Eigen::Vector3d::UnitY(), 30.0, &rng);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, 9.95, 1e-9);
  EXPECT_EQ(scene.material(hit.material).name, "reflective_pole");
  for (const char* other :
       {"shore", "boathouse", "tree_trunk", "tree_crown", "willow", "moored_boat", "pontoon"}) {
    EXPECT_GT(scene.material(hit.material).intensity,
              5.0 * scene.material(scene.materialIndex(other)).intensity);
  }
  // Sloped shore (12 deg) behind x = 20: a level ray at z = 0.4 meets it at y = 78 + 0.4 / tan.
  hit = scene.cast(Eigen::Vector3d(20, 70, 0.4), Eigen::Vector3d::UnitY(), 30.0, &rng);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, 8.0 + 0.4 / std::tan(12.0 * frames::kPi / 180.0), 1e-9);
  // Up into the sky: nothing within range.
  EXPECT_FALSE(scene.cast(Eigen::Vector3d(20, 60, 1), Eigen::Vector3d::UnitZ(), 30.0, &rng).hit);
  EXPECT_THROW(ShoreScene("july"), std::invalid_argument);
}

TEST(ShoreScene, SessionsDifferInWillowFoliageAndMooredBoat) {
  const ShoreScene october("october"), april("april");
  Rng rng(2, kStreamLaser);
  auto willowFraction = [&](const ShoreScene& scene) {
    int hits = 0;
    for (int i = 0; i < 4000; ++i) {
      const RayHit h =
          scene.cast(Eigen::Vector3d(165, 60, 4), Eigen::Vector3d::UnitY(), 30.0, &rng);
      if (h.hit && scene.material(h.material).name == "willow") ++hits;
    }
    return hits / 4000.0;
  };
  EXPECT_NEAR(willowFraction(october), 0.15, 0.03);  // bare: hanging branches only
  EXPECT_NEAR(willowFraction(april), 0.85, 0.03);    // leafy
  // A level ray at x = 132 m meets the October boat at about 14 m; in April the boat has swung
  // away and the same ray reaches the shore (y = 78 + 0.4 / tan 12 deg).
  const RayHit oct =
      october.cast(Eigen::Vector3d(132, 60, 0.4), Eigen::Vector3d::UnitY(), 30.0, &rng);
  const RayHit apr =
      april.cast(Eigen::Vector3d(132, 60, 0.4), Eigen::Vector3d::UnitY(), 30.0, &rng);
  ASSERT_TRUE(oct.hit && apr.hit);
  EXPECT_EQ(october.material(oct.material).name, "moored_boat");
  EXPECT_LT(oct.range_m, 15.5);
  EXPECT_EQ(april.material(apr.material).name, "shore");
  EXPECT_NEAR(apr.range_m, 18.0 + 0.4 / std::tan(12.0 * frames::kPi / 180.0), 1e-9);
}

namespace {

// Flat water, no wind, no current: the boat floats still at (110, 66) facing the boathouse.
Scenario stillInFrontOfTheBoathouse() {
  Scenario s = test_support::loadShipped("drift.yaml");
  s.waves.enabled = false;
  s.wind.enabled = false;
  s.current.enabled = false;
  s.initial_position_map_m = Eigen::Vector2d(110.0, 66.0);
  s.initial_yaw_enu_rad = frames::kPi / 2.0;
  return s;
}

}  // namespace

// The truth map points are scored against: every ray's hit lies on the surface it names, and
// analytic points off the surfaces are as far from them as the geometry says.
TEST(ShoreScene, NearestSurfaceIsTheSurfaceARayHitsAndMeasuresAnalyticDistances) {
  const ShoreScene scene("october");
  Rng rng(3, kStreamLaser);
  int hits = 0;
  for (int k = 0; k < 2000; ++k) {
    const double yaw = 0.3 + 2.5 * k / 2000.0, pitch = -0.05 + 0.4 * ((k * 7) % 100) / 100.0;
    const Eigen::Vector3d origin(60.0 + 0.05 * k, 62.0, 1.0);
    const Eigen::Vector3d dir(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
                              std::sin(pitch));
    const RayHit hit = scene.cast(origin, dir, 80.0, &rng);
    if (!hit.hit) continue;
    ++hits;
    const ShoreScene::NearestSurface nearest = scene.nearestSurface(origin + hit.range_m * dir);
    EXPECT_LT(nearest.distance_m, 1e-9);
    if (nearest.distance_m < 1e-9) {
      EXPECT_EQ(nearest.material, hit.material) << k;
    }
  }
  EXPECT_GT(hits, 500);  // 846 of these 2000 rays reach a surface within 80 m
  // 0.5 m in front of the boathouse's front wall (y = 78 m), mid-height: that wall, that far.
  ShoreScene::NearestSurface n = scene.nearestSurface(Eigen::Vector3d(110, 77.5, 2));
  EXPECT_NEAR(n.distance_m, 0.5, 1e-12);
  EXPECT_EQ(scene.material(n.material).name, "boathouse");
  EXPECT_EQ(n.box, 0);
  // Inside the boathouse, 1 m from its east wall (x = 115 m).
  n = scene.nearestSurface(Eigen::Vector3d(114, 81, 2));
  EXPECT_NEAR(n.distance_m, 1.0, 1e-12);
  // 0.2 m above the sloped bank, measured along its normal.
  const ShoreScene::SlopedShore& shore = scene.shore();
  const Eigen::Vector3d on_bank(20.0, shore.waterline_north_m + 5.0,
                                5.0 * std::tan(shore.slope_rad));
  n = scene.nearestSurface(on_bank + 0.2 * shore.normal_map);
  EXPECT_NEAR(n.distance_m, 0.2, 1e-9);
  EXPECT_EQ(scene.material(n.material).name, "shore");
  // Over open water, 3 m south of the waterline and 4 m up: 5 m from the bank's edge.
  n = scene.nearestSurface(Eigen::Vector3d(20.0, shore.waterline_north_m - 3.0, 4.0));
  EXPECT_NEAR(n.distance_m, 5.0, 1e-9);
  // The reflective pole (radius 5 cm at (45, 70), 0.3-2.8 m): 0.15 m off its side, 0.2 m above.
  n = scene.nearestSurface(Eigen::Vector3d(45.2, 70.0, 1.5));
  EXPECT_NEAR(n.distance_m, 0.15, 1e-12);
  EXPECT_EQ(scene.material(n.material).name, "reflective_pole");
  n = scene.nearestSurface(Eigen::Vector3d(45.0, 70.0, 3.0));
  EXPECT_NEAR(n.distance_m, 0.2, 1e-12);
  // The moored boat: where it lies in October, April's scene has only water and air.
  const ShoreScene april("april");
  const Eigen::Vector3d october_boat = scene.boxes()[1].center + Eigen::Vector3d(0, 0, 0.4);
  EXPECT_LT(scene.nearestSurface(october_boat).distance_m, 1e-9);
  EXPECT_GT(april.nearestSurface(october_boat).distance_m, 1.0);
}

TEST(Laser, ScanAndEncoderTimingFollowTheUtm30lxAndTheNoddingMotor) {
  const Scenario scenario = stillInFrontOfTheBoathouse();
  Simulator simulator(scenario);
  RecordingSink sink;
  simulator.run(4.0, &sink);
  // 40 Hz for 4 s: the last scan starts at 3.975 s and its last beam (+18.75 ms) is cast by 3.995
  // s.
  ASSERT_EQ(sink.laser_scans.size(), 160u);
  const LaserScanSample& scan = sink.laser_scans[10];
  EXPECT_EQ(scan.ranges_m.size(), 1081u);
  EXPECT_NEAR(scan.angle_min_rad, -135.0 * frames::kPi / 180.0, 1e-12);
  EXPECT_NEAR(scan.angle_increment_rad, 0.25 * frames::kPi / 180.0, 1e-12);
  EXPECT_NEAR(scan.time_increment_s, 1.0 / (40.0 * 1440.0), 1e-15);
  EXPECT_NEAR(scan.time.true_time_s, 0.25, 1e-12);
  EXPECT_NEAR(sink.laser_scans[11].time.true_time_s - scan.time.true_time_s, 0.025, 1e-12);
  // Encoder: 100 Hz, own clock offset, inside the nodding range, quantised to counts.
  ASSERT_EQ(sink.encoder.size(), 400u);
  double lowest = 1.0, highest = -1.0;
  for (const EncoderSample& e : sink.encoder) {
    lowest = std::min(lowest, e.angle_rad);
    highest = std::max(highest, e.angle_rad);
    EXPECT_NEAR(e.time.stamp_s - e.time.true_time_s, scenario.encoder.clock.clock_offset_s, 0.001);
    const double counts = e.angle_rad / scenario.encoder.resolution_rad;
    EXPECT_NEAR(counts, std::round(counts), 1e-6);
  }
  EXPECT_NEAR(highest, scenario.laser.motor.amplitude_rad, 2 * scenario.encoder.resolution_rad);
  EXPECT_NEAR(lowest, -scenario.laser.motor.amplitude_rad, 2 * scenario.encoder.resolution_rad);
  // Up and down sweep of 2 s each: the angle rises during [0, 1] s and [3, 4] s, falls in between.
  EXPECT_GT(sink.encoder[90].angle_rad, sink.encoder[10].angle_rad);
  EXPECT_LT(sink.encoder[290].angle_rad, sink.encoder[110].angle_rad);
}

TEST(Laser, StaticScanOfTheBoathouseWallLiesOnItsPlaneAndTiltsUpWithTheEncoder) {
  const Scenario scenario = stillInFrontOfTheBoathouse();
  Simulator simulator(scenario);
  RecordingSink sink;
  simulator.run(4.0, &sink);
  const VesselState& still = simulator.state();
  ASSERT_LT(still.linear_velocity_base_mps.norm(), 1e-6);
  const NoddingMotor motor(scenario.laser.motor);
  Eigen::Isometry3d map_from_base = Eigen::Isometry3d::Identity();
  map_from_base.translate(still.position_map_m);
  map_from_base.rotate(still.orientation_map_base);
  Eigen::Isometry3d base_from_mount = Eigen::Isometry3d::Identity();
  base_from_mount.translate(scenario.laser.mount.translation_m);
  int wall_points = 0, off_plane = 0, tilted_up_checked = 0;
  for (const LaserScanSample& scan : sink.laser_scans) {
    for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
      if (!std::isfinite(scan.ranges_m[i]) || scan.ranges_m[i] <= 0.0f) continue;
      const double t = scan.time.true_time_s + i * scan.time_increment_s;
      const double alpha = scan.angle_min_rad + i * scan.angle_increment_rad;
      const Eigen::Isometry3d map_from_laser =
          map_from_base * base_from_mount *
          frames::laserInMount(motor.angle(t), scenario.laser.mountFromLaserZero());
      const Eigen::Vector3d p =
          map_from_laser *
          (scan.ranges_m[i] * Eigen::Vector3d(std::cos(alpha), std::sin(alpha), 0));
      if (std::abs(p.x() - 110.0) < 4.0 && p.z() > 0.3 && p.z() < 3.7 && p.y() > 75.0) {
        ++wall_points;
        if (std::abs(p.y() - 78.0) > 0.06) ++off_plane;  // 4 sigma of the 15 mm range noise
        // Positive encoder angle tilts the scan plane up: the centre beam hits above the axis.
        if (i == scan.ranges_m.size() / 2 && motor.angle(t) > 0.1) {
          ++tilted_up_checked;
          EXPECT_GT(p.z(),
                    map_from_base.translation().z() + scenario.laser.mount.translation_m.z());
        }
      }
    }
  }
  std::printf("wall: %d points, %d off the plane by more than 6 cm, %d tilt checks\n", wall_points,
              off_plane, tilted_up_checked);
  EXPECT_GT(wall_points, 5000);
  EXPECT_LT(off_plane, wall_points / 1000 + 1);
  EXPECT_GT(tilted_up_checked, 10);
}

TEST(Laser, ReflectivePoleStandsOutByIntensityDuringTheDrift) {
  const Scenario scenario = test_support::loadShipped("drift.yaml");
  Simulator simulator(scenario);
  RecordingSink sink;
  simulator.run(4.0, &sink);
  int bright = 0, returns = 0;
  for (const LaserScanSample& scan : sink.laser_scans) {
    for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
      if (!std::isfinite(scan.ranges_m[i])) continue;
      ++returns;
      if (scan.intensities[i] > 10000.0f) {
        ++bright;
        EXPECT_NEAR(scan.ranges_m[i], 12.0, 2.0);  // the pole is ~12 m ahead at the start
      }
    }
  }
  std::printf("drift: %d returns, %d above 10000 counts\n", returns, bright);
  EXPECT_GT(bright, 30);  // the 10 cm pole spans about two beams at 12 m
  EXPECT_GT(returns, 20 * bright);
}
