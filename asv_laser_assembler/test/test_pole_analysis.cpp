// Line fit and pole metrics against synthetic points of known geometry.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "asv_laser_assembler/geometry_fit.h"
#include "asv_laser_assembler/pole_analysis.h"

namespace asv_laser_assembler {
namespace {

TEST(PoleAnalysis, RecoversInclinationAndRmsOfATiltedNoisyLine) {
  const double tilt = 4.0 * M_PI / 180.0;  // 4 deg from vertical, leaning towards +x
  const Eigen::Vector3d dir(std::sin(tilt), 0.0, std::cos(tilt));
  const Eigen::Vector3d perp1 = Eigen::Vector3d(std::cos(tilt), 0.0, -std::sin(tilt));
  const Eigen::Vector3d perp2 = Eigen::Vector3d::UnitY();
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.01);
  Sweep sweep;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p = Eigen::Vector3d(5.0, 1.0, 0.0) + (i * 0.0015) * dir +
                              noise(rng) * perp1 + noise(rng) * perp2;
    sweep.points.push_back(
        SweepPoint{float(p.x()), float(p.y()), float(p.z()), 5000.0f, 0, 0, 0, 0});
  }
  // Background below the threshold and an out-of-region bright point must not be used.
  for (int i = 0; i < 500; ++i)
    sweep.points.push_back(SweepPoint{10.0f, i * 0.01f, 0.0f, 100.0f, 0, 0, 0, 0});
  sweep.points.push_back(SweepPoint{-20.0f, 0.0f, 0.0f, 9000.0f, 0, 0, 0, 0});
  PoleExtraction extraction;
  extraction.min_intensity = 2000.0f;
  extraction.use_region = true;
  extraction.region_min = Eigen::Vector3d(0.0, -5.0, -5.0);
  extraction.region_max = Eigen::Vector3d(15.0, 5.0, 5.0);
  const PoleResult result = analysePole(sweep, extraction);
  ASSERT_TRUE(result.valid);
  EXPECT_EQ(result.num_points, 2000u);
  EXPECT_NEAR(result.inclination, tilt, 0.05 * M_PI / 180.0);
  // Two perpendicular components of 1 cm each: RMS distance = sqrt(2) cm.
  EXPECT_NEAR(result.rms_distance, std::sqrt(2.0) * 0.01, 0.0007);
  extraction.min_points = 3000;
  EXPECT_FALSE(analysePole(sweep, extraction).valid);
}

TEST(PoleAnalysis, BoxStatisticsOfAKnownSet) {
  const BoxStatistics s = boxStatistics({5.0, 1.0, 4.0, NAN, 2.0, 3.0});
  EXPECT_EQ(s.count, 5u);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.q1, 2.0);
  EXPECT_DOUBLE_EQ(s.median, 3.0);
  EXPECT_DOUBLE_EQ(s.q3, 4.0);
  EXPECT_DOUBLE_EQ(s.max, 5.0);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_EQ(boxStatistics({}).count, 0u);
}

TEST(GeometryFit, RansacFindsTheConstrainedPlaneAmongClutter) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Points3d points;
  // Floor (z = 0, the largest plane) and a wall x = 2 (normal horizontal), plus clutter.
  for (int i = 0; i < 3000; ++i) points.emplace_back(3.0 * u(rng), 3.0 * u(rng), 0.0);
  for (int i = 0; i < 1500; ++i)
    points.emplace_back(2.0 + 0.005 * u(rng), 2.0 * u(rng), 1.0 + u(rng));
  for (int i = 0; i < 500; ++i) points.emplace_back(3.0 * u(rng), 3.0 * u(rng), 3.0 * u(rng));
  RansacPlaneOptions options;
  options.inlier_distance = 0.02;
  options.accept = [](const Eigen::Vector3d& n, const Eigen::Vector3d&) {
    return std::abs(n.z()) < 0.2;
  };
  Points3d inliers;
  const PlaneFit wall = ransacPlane(points, options, &inliers);
  ASSERT_TRUE(wall.valid);
  EXPECT_NEAR(std::abs(wall.normal.x()), 1.0, 1e-4);
  EXPECT_NEAR(wall.centroid.x(), 2.0, 0.005);
  EXPECT_LT(wall.tilt_from_vertical, 0.01);
  EXPECT_GE(inliers.size(), 1500u);
  EXPECT_LT(inliers.size(), 1600u);
  const PlaneFit floor = ransacPlane(points, RansacPlaneOptions());
  EXPECT_NEAR(floor.tilt_from_vertical, M_PI / 2, 1e-3);  // clutter inside the 5 cm band
  EXPECT_FALSE(
      fitPlane({Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 2 * Eigen::Vector3d::UnitX()})
          .valid);
}

std::vector<PoleSweepRecord> recordsWith(const std::string& source, std::size_t count, double rms_m,
                                         double inclination_deg) {
  std::vector<PoleSweepRecord> records(count);
  for (std::size_t i = 0; i < count; ++i) {
    records[i].source = source;
    records[i].sweep_index = i;
    records[i].result.valid = true;
    // Alternating +-10 % around the wanted value keeps the median exactly there.
    const double f = i % 2 == 0 ? 0.9 : 1.1;
    records[i].result.rms_distance = rms_m * (i + 1 == count && count % 2 == 1 ? 1.0 : f);
    records[i].result.inclination = inclination_deg * M_PI / 180.0;
  }
  return records;
}

TEST(PoleCheck, AppliesRatioInclinationAndSweepCountCriteria) {
  std::vector<PoleSweepRecord> records = recordsWith("baseline_2d", 41, 0.30, 6.0);
  auto add = [&records](const std::vector<PoleSweepRecord>& more) {
    records.insert(records.end(), more.begin(), more.end());
  };
  add(recordsWith("good", 41, 0.09, 0.4));     // ratio 0.3, 0.4 deg: passes
  add(recordsWith("blurred", 41, 0.11, 0.4));  // ratio 0.367 > 1/3
  add(recordsWith("tilted", 41, 0.05, 1.5));   // 1.5 deg > 1 deg
  add(recordsWith("short", 10, 0.05, 0.2));    // 10 < 40 sweeps
  PoleCheckCriteria criteria;
  criteria.baseline = "baseline_2d";
  const PoleCheckOutcome outcome = checkPoleSources(records, criteria);
  ASSERT_EQ(outcome.verdicts.size(), 4u);
  EXPECT_FALSE(outcome.passed);
  EXPECT_NEAR(outcome.baseline_rms_m.median, 0.30, 1e-12);
  EXPECT_TRUE(outcome.verdicts[0].passed) << outcome.report;
  EXPECT_NEAR(outcome.verdicts[0].rms_ratio, 0.3, 1e-9);
  EXPECT_FALSE(outcome.verdicts[1].passed);
  EXPECT_NE(outcome.verdicts[1].reason.find("RMS ratio"), std::string::npos);
  EXPECT_FALSE(outcome.verdicts[2].passed);
  EXPECT_NE(outcome.verdicts[2].reason.find("inclination"), std::string::npos);
  EXPECT_FALSE(outcome.verdicts[3].passed);
  EXPECT_NE(outcome.verdicts[3].reason.find("sweeps"), std::string::npos);
  EXPECT_NE(outcome.report.find("FAIL blurred"), std::string::npos) << outcome.report;

  // Only the passing source: the whole check passes; an absent baseline fails it.
  std::vector<PoleSweepRecord> good = recordsWith("baseline_2d", 41, 0.30, 6.0);
  const std::vector<PoleSweepRecord> g = recordsWith("good", 41, 0.09, 0.4);
  good.insert(good.end(), g.begin(), g.end());
  EXPECT_TRUE(checkPoleSources(good, criteria).passed);
  criteria.baseline = "absent";
  EXPECT_FALSE(checkPoleSources(good, criteria).passed);
}

}  // namespace
}  // namespace asv_laser_assembler
