// REAL DATA: tilting_hokuyo_room_240.bag (static stand, per-scan tilt angle) pushed through the
// same assembler core. The wall facing the scanner, about 1.5 m ahead, must come out vertical
// within 1.5 deg and planar within 3 cm RMS. A flipped tilt sign or a missing 0.08 m axis offset
// must visibly break it (so the test can fail).
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include "asv_common/strict_config.h"
#include "asv_laser_assembler/geometry_fit.h"
#include "asv_laser_assembler/laser_assembler.h"
#include "asv_laser_assembler/ros/conversions.h"
#include "laser_scan_angle.h"

namespace asv_laser_assembler {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::string bagPath() {
  const char* env = std::getenv("ASV_SHARED_DIR");
  const std::string shared = env != nullptr ? env : ASV_DEFAULT_SHARED_DIR;
  return shared + "/data/real/tilting_hokuyo_room_240.bag";
}

bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

AssemblerConfig standConfig() {
  asv_common::StrictConfig cfg = asv_common::StrictConfig::fromFile(
      std::string(ASV_PACKAGE_DIR) + "/test/tilting_room_stand.yaml");
  const AssemblerConfig c = readAssemblerConfig(&cfg);
  cfg.finish();
  return c;
}

struct Assembly {
  std::vector<Sweep> sweeps;
  AssemblerCounters counters;
};

// Adapter: stepAngle [deg] -> encoder samples at the first and last beam of its scan (the servo
// holds still while scanning); the static stand -> identity pose every 10 ms.
Assembly assembleRoom(const AssemblerConfig& config) {
  rosbag::Bag bag(bagPath(), rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery("/slice"));
  std::vector<pcg_node::LaserScanAngle> slices;
  for (const rosbag::MessageInstance& m : view) {
    EXPECT_EQ(
        m.getMessageDefinition().rfind("sensor_msgs/LaserScan laserScan\nfloat64 stepAngle\n", 0),
        0u);
    const auto slice = m.instantiate<pcg_node::LaserScanAngle>();
    if (slice) slices.push_back(*slice);
  }
  LaserAssembler assembler(config);
  if (slices.empty()) return {};
  for (const pcg_node::LaserScanAngle& s : slices) {
    const double t0 = s.laserScan.header.stamp.toSec();
    const double t1 =
        t0 + (s.laserScan.ranges.size() - 1) * static_cast<double>(s.laserScan.time_increment);
    assembler.addEncoderSample(t0, s.stepAngle);
    assembler.addEncoderSample(t1, s.stepAngle);
  }
  const double begin = slices.front().laserScan.header.stamp.toSec() - 0.1;
  const double end = slices.back().laserScan.header.stamp.toSec() + 0.2;
  for (double t = begin; t < end; t += 0.01) {
    assembler.addPoseSample(t, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  }
  for (const pcg_node::LaserScanAngle& s : slices) assembler.addScan(toScanView(s.laserScan));
  assembler.flush();
  Assembly a;
  a.sweeps = assembler.takeSweeps();
  a.counters = assembler.counters();
  return a;
}

struct WallFigures {
  bool found = false;
  double tilt_from_vertical = 0.0;  // [rad]
  double rms = 0.0;                 // [m]
  double distance = 0.0;            // [m] from the stand
  std::size_t inliers = 0;
};

// RANSAC plane with a near-horizontal normal facing the scanner about 1.5 m ahead (+x). The wall
// carries boxes and panels a few cm in front of it: a 2.5 cm inlier band locks onto one surface,
// the 5 cm refit band then measures it (a 5 cm RANSAC band alone blends several surfaces).
WallFigures findWall(const Sweep& sweep) {
  Points3d candidates;
  for (const SweepPoint& p : sweep.points) {
    if (p.x > 1.0 && p.x < 2.2 && std::abs(p.y) < 2.5) candidates.emplace_back(p.x, p.y, p.z);
  }
  RansacPlaneOptions options;
  options.inlier_distance = 0.025;
  options.refit_distance = 0.05;
  options.iterations = 300;
  options.accept = [](const Eigen::Vector3d& n, const Eigen::Vector3d& q) {
    const double distance = std::abs(n.dot(q));
    return std::abs(n.z()) < std::sin(10.0 * kDeg) && std::abs(n.x()) > std::cos(30.0 * kDeg) &&
           distance > 1.2 && distance < 1.9;
  };
  Points3d inliers;
  const PlaneFit plane = ransacPlane(candidates, options, &inliers);
  WallFigures f;
  f.found = plane.valid;
  f.tilt_from_vertical = plane.tilt_from_vertical;
  f.rms = plane.rms_distance;
  f.distance = std::abs(plane.normal.dot(plane.centroid));
  f.inliers = inliers.size();
  return f;
}

const Sweep& largest(const std::vector<Sweep>& sweeps) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < sweeps.size(); ++i) {
    if (sweeps[i].points.size() > sweeps[best].points.size()) best = i;
  }
  return sweeps[best];
}

class RealTiltingRoom : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!exists(bagPath())) {
      std::printf("REAL DATA ABSENT: %s not found (set ASV_SHARED_DIR); skipping\n",
                  bagPath().c_str());
      GTEST_SKIP() << "real recording " << bagPath() << " absent";
    }
  }
};

TEST_F(RealTiltingRoom, WallFacingTheScannerIsVerticalAndPlanar) {
  const Assembly a = assembleRoom(standConfig());
  const AssemblerCounters& c = a.counters;
  std::printf(
      "real bag: %lu scans, %lu beams -> %lu points (%lu out of range, %lu no encoder, %lu no "
      "pose), "
      "%zu sweeps\n",
      (unsigned long)c.scans_processed, (unsigned long)c.beams_total,
      (unsigned long)c.points_assembled, (unsigned long)c.beams_out_of_range,
      (unsigned long)c.beams_no_encoder, (unsigned long)c.beams_no_pose, a.sweeps.size());
  EXPECT_EQ(c.scans_processed, 865u);
  EXPECT_EQ(c.beams_no_pose, 0u);
  EXPECT_EQ(c.beams_no_encoder, 0u);
  EXPECT_EQ(c.beams_encoder_stalled, 0u);
  // stepAngle runs 0.08 -> 60 deg and then back part of the way: one reversal, two half sweeps.
  ASSERT_EQ(a.sweeps.size(), 2u);
  const WallFigures wall = findWall(largest(a.sweeps));
  std::printf(
      "real bag wall: %zu inliers, %.3f m ahead, %.3f deg from vertical, plane RMS %.4f m "
      "(limits 1.5 deg, 0.03 m)\n",
      wall.inliers, wall.distance, wall.tilt_from_vertical / kDeg, wall.rms);
  ASSERT_TRUE(wall.found);
  EXPECT_GT(wall.inliers, 5000u);
  EXPECT_NEAR(wall.distance, 1.55, 0.2);
  EXPECT_LT(wall.tilt_from_vertical, 1.5 * kDeg);
  EXPECT_LT(wall.rms, 0.03);
}

TEST_F(RealTiltingRoom, WrongCalibrationTiltsTheWall) {
  AssemblerConfig flipped = standConfig();
  flipped.nod_axis_in_mount = -flipped.nod_axis_in_mount;
  AssemblerConfig no_offset = standConfig();
  no_offset.axis_to_laser.translation().setZero();
  AssemblerConfig scale_error = standConfig();
  scale_error.encoder_scale *= 1.1;
  struct Case {
    const char* name;
    AssemblerConfig config;
  };
  for (const Case& k :
       {Case{"flipped tilt sign", flipped}, Case{"no 0.08 m axis offset", no_offset},
        Case{"10% angle scale error", scale_error}}) {
    const Assembly a = assembleRoom(k.config);
    ASSERT_FALSE(a.sweeps.empty());
    const WallFigures wall = findWall(largest(a.sweeps));
    std::printf("real bag, %s: wall %s, %.3f deg from vertical, RMS %.4f m\n", k.name,
                wall.found ? "found" : "not found", wall.tilt_from_vertical / kDeg, wall.rms);
    // Each of these errors puts the wall 2.4 deg or more off vertical (or loses it altogether).
    EXPECT_TRUE(!wall.found || wall.tilt_from_vertical > 2.4 * kDeg) << k.name;
  }
}

}  // namespace
}  // namespace asv_laser_assembler
