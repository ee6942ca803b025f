#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "asv_evaluation/file_io.h"
#include "asv_evaluation/metrics.h"
#include "asv_evaluation/report.h"
#include "asv_evaluation/statistics.h"

using namespace asv_evaluation;

namespace {

// A boat on a circle of radius 20 m at 1 m/s, yawing with its track.
TrajectorySample circleSample(double t) {
  const double radius = 20.0, speed = 1.0, rate = speed / radius;
  TrajectorySample s;
  s.t = t;
  s.position = Eigen::Vector3d(radius * std::cos(rate * t), radius * std::sin(rate * t), 0.0);
  s.velocity = Eigen::Vector3d(-speed * std::sin(rate * t), speed * std::cos(rate * t), 0.0);
  s.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(rate * t + M_PI / 2, Eigen::Vector3d::UnitZ()));
  s.has_attitude = s.has_velocity = true;
  return s;
}

Trajectory circle(double t0, double t1, double period) {
  Trajectory tr("circle");
  for (double t = t0; t <= t1 + 1e-9; t += period) tr.append(circleSample(t));
  return tr;
}

}  // namespace

TEST(Trajectory, RejectsDisorderedAndNonFiniteSamples) {
  Trajectory tr;
  EXPECT_TRUE(tr.append(circleSample(1.0)));
  EXPECT_FALSE(tr.append(circleSample(1.0)));  // duplicate stamp
  EXPECT_FALSE(tr.append(circleSample(0.5)));  // out of order
  TrajectorySample bad = circleSample(2.0);
  bad.position.x() = std::nan("");
  EXPECT_FALSE(tr.append(bad));
  EXPECT_EQ(tr.rejected(), 3u);
  EXPECT_EQ(tr.samples().size(), 1u);
}

TEST(Metrics, PositionErrorOfAConstantOffsetAtMisalignedStamps) {
  // Estimate at 100 Hz, truth at 7 Hz from another clock: interpolation, not nearest index.
  Trajectory estimate("est");
  const Trajectory fine_circle = circle(0.0, 60.0, 0.01);
  for (const TrajectorySample& s : fine_circle.samples()) {
    TrajectorySample shifted = s;
    shifted.position += Eigen::Vector3d(0.6, -0.8, 0.0);  // 1 m
    estimate.append(shifted);
  }
  const Trajectory truth = circle(0.05, 59.9, 1.0 / 7.0);
  const MetricSeries e = positionError(estimate, truth, AlignmentOptions());
  ASSERT_EQ(e.size(), truth.samples().size());
  // Chord error of linear interpolation on a 20 m circle over 10 ms is ~6e-7 m.
  for (double v : e.value) EXPECT_NEAR(v, 1.0, 1e-5);
}

TEST(Metrics, DifferentiatedVelocityOfCircleMatchesAnalyticSpeed) {
  Trajectory positions("theodolite");
  const Trajectory coarse_circle = circle(0.0, 100.0, 0.1);
  for (TrajectorySample s : coarse_circle.samples()) {
    s.has_velocity = false;
    positions.append(s);
  }
  const Trajectory derived = positions.withDifferentiatedVelocity(0.1);
  const MetricSeries e = velocityError(derived, circle(1.0, 99.0, 0.5), AlignmentOptions());
  ASSERT_GT(e.size(), 190u);
  // Central difference on a circle: relative speed error (rate*h)^2/6 ~ 4e-6.
  for (double v : e.value) EXPECT_LT(v, 1e-4);
}

TEST(Metrics, GapsAreNotInterpolatedAcross) {
  Trajectory estimate("est");
  estimate.append(circleSample(0.0));
  estimate.append(circleSample(10.0));
  const MetricSeries e = positionError(estimate, circle(1.0, 9.0, 1.0), AlignmentOptions());
  EXPECT_EQ(e.size(), 0u);
}

TEST(Metrics, DiscontinuitiesOfUniformMotion) {
  const Trajectory tr = circle(0.0, 10.0, 0.1);
  const MetricSeries dp = positionDiscontinuity(tr, 0.0);
  const MetricSeries dv = velocityDiscontinuity(tr, 0.0);
  const MetricSeries da = attitudeDiscontinuity(tr, 0.0);
  ASSERT_EQ(dp.size(), tr.samples().size() - 1);
  const double rate = 1.0 / 20.0, dt = 0.1;
  for (std::size_t k = 0; k < dp.size(); ++k) {
    EXPECT_NEAR(dp.value[k], 2.0 * 20.0 * std::sin(rate * dt / 2.0), 1e-9);  // chord
    EXPECT_NEAR(dv.value[k], 2.0 * std::sin(rate * dt / 2.0), 1e-9);
    EXPECT_NEAR(da.value[k], rate * dt / 2.0, 1e-9);  // |ln dq| = half the angle
  }
  // Resampling a 100 Hz stream at 0.1 s gives the same discontinuities as a 10 Hz stream.
  const MetricSeries da_resampled = attitudeDiscontinuity(circle(0.0, 10.0, 0.01), 0.1);
  ASSERT_GE(da_resampled.size(), 99u);
  EXPECT_NEAR(da_resampled.value[50], rate * dt / 2.0, 1e-6);
}

TEST(Metrics, AttitudeErrorsOfAKnownRoll) {
  Trajectory truth("gt"), estimate("est");
  for (double t = 0.0; t < 5.0; t += 0.1) {
    TrajectorySample s;
    s.t = t;
    s.has_attitude = true;
    s.attitude = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
    truth.append(s);
    s.attitude = s.attitude * Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitX());
    estimate.append(s);
  }
  const AttitudeErrors e = attitudeErrors(estimate, truth, AlignmentOptions());
  ASSERT_EQ(e.roll.size(), truth.samples().size());
  EXPECT_NEAR(summarize(e.roll.value).median, 0.02, 1e-12);
  EXPECT_NEAR(summarize(e.pitch.value).max, 0.0, 1e-12);
  EXPECT_NEAR(summarize(e.yaw.value).max, 0.0, 1e-12);
}

TEST(Metrics, PrismLeverArmCorrection) {
  // Boat rolled by 5 deg: the prism 1.16 m above the CoG sits 1.16 sin(5 deg) = 0.101 m sideways.
  const double roll = 5.0 * M_PI / 180.0;
  const Eigen::Vector3d lever(0.0, 0.0, 1.16), cog(10.0, 20.0, 0.0);
  Trajectory attitude("att"), prism("prism");
  for (double t = 0.0; t <= 1.0; t += 0.1) {
    TrajectorySample s;
    s.t = t;
    s.has_attitude = true;
    s.attitude = Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
    attitude.append(s);
    TrajectorySample p;
    p.t = t;
    p.position = cog + s.attitude * lever;
    prism.append(p);
  }
  const Trajectory corrected =
      mountedPointToBaseLink(prism, lever, &attitude, true, AlignmentOptions());
  const Trajectory level = mountedPointToBaseLink(prism, lever, nullptr, false, AlignmentOptions());
  ASSERT_EQ(corrected.samples().size(), prism.samples().size());
  EXPECT_NEAR((corrected.samples()[3].position - cog).norm(), 0.0, 1e-12);
  EXPECT_NEAR((level.samples()[3].position - cog).head<2>().norm(), 1.16 * std::sin(roll), 1e-12);
}

TEST(FileIo, TumRoundTripAndMalformedLines) {
  const Trajectory tr = circle(0.0, 2.0, 0.5);
  const Trajectory back = parseTum(toTum(tr), "mem");
  ASSERT_EQ(back.samples().size(), tr.samples().size());
  for (std::size_t i = 0; i < tr.samples().size(); ++i) {
    EXPECT_DOUBLE_EQ(back.samples()[i].t, tr.samples()[i].t);
    EXPECT_DOUBLE_EQ(back.samples()[i].position.x(), tr.samples()[i].position.x());
    EXPECT_NEAR(back.samples()[i].attitude.angularDistance(tr.samples()[i].attitude), 0.0, 1e-12);
  }
  EXPECT_THROW(parseTum("1 2 3\n", "short.tum"), std::runtime_error);
  EXPECT_THROW(parseTum("1 0 0 0 0 0 0 1\n0.5 0 0 0 0 0 0 1\n", "disorder.tum"),
               std::runtime_error);
  EXPECT_THROW(parseTum("1 0 0 0 0 0 0 1 9\n", "long.tum"), std::runtime_error);
}

TEST(FileIo, TrajectoryCsvHasOneFullPrecisionRowPerSampleAndEmptyMissingVelocity) {
  Trajectory tr("csv");
  TrajectorySample a;
  a.t = 1.25;
  a.position = Eigen::Vector3d(0.1, -2.0, 3.0);
  a.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  a.has_attitude = true;
  a.velocity = Eigen::Vector3d(1.0, 0.0, -0.5);
  a.has_velocity = true;
  TrajectorySample b = a;
  b.t = 2.5;
  b.has_velocity = false;
  tr.append(a);
  tr.append(b);
  std::istringstream csv(toTrajectoryCsv(tr));
  std::vector<std::string> lines;
  for (std::string line; std::getline(csv, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "t,x,y,z,qx,qy,qz,qw,vx,vy,vz");
  std::vector<double> row;
  std::istringstream first(lines[1]);
  for (std::string cell; std::getline(first, cell, ',');) row.push_back(std::stod(cell));
  ASSERT_EQ(row.size(), 11u);
  EXPECT_EQ(row[0], 1.25);
  EXPECT_EQ(row[1], 0.1);  // 17 significant digits round-trip a double exactly
  EXPECT_EQ(row[6], tr.samples()[0].attitude.z());
  EXPECT_EQ(row[7], tr.samples()[0].attitude.w());
  EXPECT_EQ(row[10], -0.5);
  EXPECT_EQ(lines[2].substr(lines[2].size() - 3), ",,,");
}

TEST(FileIo, AtomicWriteReplacesWholeFile) {
  const std::string path = ::testing::TempDir() + "asv_eval_atomic.txt";
  writeFileAtomically(path, "first version\n");
  writeFileAtomically(path, "# second\n1 0 0 0 0 0 0 1\n");
  EXPECT_EQ(readTum(path).samples().size(), 1u);
  EXPECT_THROW(writeFileAtomically("/nonexistent-dir/x.tum", "x"), std::runtime_error);
}

TEST(Report, FilterBetterThanNoisyBaselineIsSignificantAndImproves) {
  const Trajectory truth = circle(0.0, 200.0, 0.1);
  // "GPS": truth plus a deterministic 1.5 m wobble; "good": truth plus 0.1 m.
  Trajectory gps("gps"), good("good");
  const Trajectory gps_circle = circle(0.0, 200.0, 0.2), fine_circle = circle(0.0, 200.0, 0.01);
  for (const TrajectorySample& s : gps_circle.samples()) {
    TrajectorySample g = s;
    g.position += 1.5 * Eigen::Vector3d(std::cos(7.3 * s.t), std::sin(5.1 * s.t), 0.0);
    g.has_attitude = g.has_velocity = false;
    gps.append(g);
  }
  for (const TrajectorySample& s : fine_circle.samples()) {
    TrajectorySample g = s;
    g.position += Eigen::Vector3d(0.1, 0.0, 0.0);
    good.append(g);
  }
  const EvaluationReport report = evaluate(truth, gps, {{"good", good}}, EvaluationOptions());
  EXPECT_NEAR(report.summaries.at("e_pos").at("good").median, 0.1, 1e-6);
  EXPECT_NEAR(report.summaries.at("e_pos").at("gps").median, 1.5, 0.3);
  EXPECT_GT(report.improvementOverGps("e_pos", "good"), 0.9);
  EXPECT_GT(report.improvementOverGps("e_vel", "good"), 0.9);
  bool tested = false;
  for (const PairwiseTest& t : report.tests) {
    if (t.metric == "e_pos") {
      tested = true;
      EXPECT_LT(t.result.p_value, 1e-6);
    }
  }
  EXPECT_TRUE(tested);
  EXPECT_NE(report.toMarkdown().find("| e_pos [m] | good |"), std::string::npos);
  EXPECT_NE(report.toCsv().find("e_pos,gps,"), std::string::npos);
}
