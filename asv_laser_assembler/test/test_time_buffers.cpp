// Interpolation correctness of the encoder and pose buffers against analytic values.
#include <cmath>

#include <gtest/gtest.h>

#include "asv_laser_assembler/time_buffers.h"

namespace asv_laser_assembler {
namespace {

TEST(EncoderBuffer, InterpolatesLinearlyBetweenSamples) {
  EncoderBuffer buffer(1e-6);
  for (int i = 0; i <= 10; ++i)
    ASSERT_EQ(buffer.add(i * 0.01, 0.5 + 2.0 * i * 0.01), SampleStatus::kAccepted);
  double angle = 0.0;
  // A linear signal is reproduced exactly: angle = 0.5 + 2 t.
  for (double t : {0.0, 0.0033, 0.05, 0.0999, 0.1}) {
    ASSERT_EQ(buffer.interpolate(t, 0.05, 1.0, &angle), LookupStatus::kOk) << t;
    EXPECT_NEAR(angle, 0.5 + 2.0 * t, 1e-12) << t;
  }
  EXPECT_EQ(buffer.interpolate(-0.001, 0.05, 1.0, &angle), LookupStatus::kOutside);
  EXPECT_EQ(buffer.interpolate(0.1001, 0.05, 1.0, &angle), LookupStatus::kOutside);
}

TEST(EncoderBuffer, RejectsBadSamplesAndReportsGapsAndStalls) {
  EncoderBuffer buffer(1e-4);
  EXPECT_EQ(buffer.add(std::nan(""), 0.0), SampleStatus::kNonFinite);
  EXPECT_EQ(buffer.add(0.0, INFINITY), SampleStatus::kNonFinite);
  EXPECT_EQ(buffer.add(1.0, 0.0), SampleStatus::kAccepted);
  EXPECT_EQ(buffer.add(1.0, 0.1), SampleStatus::kDuplicateStamp);
  EXPECT_EQ(buffer.add(0.9, 0.1), SampleStatus::kOutOfOrder);
  EXPECT_EQ(buffer.add(1.01, 0.01), SampleStatus::kAccepted);
  EXPECT_EQ(buffer.add(1.2, 0.03), SampleStatus::kAccepted);  // 0.19 s gap
  double angle = 0.0;
  EXPECT_EQ(buffer.interpolate(1.005, 0.05, 1.0, &angle), LookupStatus::kOk);
  EXPECT_EQ(buffer.interpolate(1.1, 0.05, 1.0, &angle), LookupStatus::kGap);
  // The motor stops at 0.03 rad from t = 1.2 s on: after the stall timeout the buffer says so.
  for (int i = 1; i <= 100; ++i)
    ASSERT_EQ(buffer.add(1.2 + 0.01 * i, 0.03), SampleStatus::kAccepted);
  EXPECT_EQ(buffer.interpolate(1.5, 0.05, 0.5, &angle), LookupStatus::kOk);
  EXPECT_EQ(buffer.interpolate(1.75, 0.05, 0.5, &angle), LookupStatus::kStalled);
  // Motion again: the interval ending in motion is not stalled.
  ASSERT_EQ(buffer.add(2.21, 0.05), SampleStatus::kAccepted);
  EXPECT_EQ(buffer.interpolate(2.205, 0.05, 0.5, &angle), LookupStatus::kOk);
  EXPECT_NEAR(angle, 0.04, 1e-12);
}

TEST(EncoderBuffer, DiscardKeepsTheBracketingSample) {
  EncoderBuffer buffer;
  for (int i = 0; i < 10; ++i) buffer.add(i * 0.1, i);
  buffer.discardBefore(0.45);
  ASSERT_EQ(buffer.size(), 6u);
  EXPECT_DOUBLE_EQ(buffer[0].time, 0.4);
  double angle = 0.0;
  EXPECT_EQ(buffer.interpolate(0.45, 1.0, 10.0, &angle), LookupStatus::kOk);
  EXPECT_NEAR(angle, 4.5, 1e-12);
}

TEST(PoseBuffer, LinearPositionAndSlerpAttitude) {
  PoseBuffer buffer;
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 2.0, -0.5).normalized();
  // Constant angular rate 0.8 rad/s about `axis`, constant velocity: interpolation is exact.
  for (int i = 0; i <= 4; ++i) {
    const double t = 10.0 + 0.01 * i;
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3 + 0.8 * (t - 10.0), axis));
    // Alternate hemispheres: q and -q are the same attitude, the buffer must not care.
    const Eigen::Quaterniond stored = (i % 2) ? Eigen::Quaterniond(-q.coeffs()) : q;
    ASSERT_EQ(
        buffer.add(t, Eigen::Vector3d(1.0, 2.0, 3.0) + (t - 10.0) * Eigen::Vector3d(0.5, -1.0, 0.2),
                   stored),
        SampleStatus::kAccepted);
  }
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
  for (double t : {10.0, 10.0037, 10.015, 10.0399}) {
    ASSERT_EQ(buffer.interpolate(t, 0.05, &p, &q), LookupStatus::kOk);
    EXPECT_LT((p - (Eigen::Vector3d(1.0, 2.0, 3.0) + (t - 10.0) * Eigen::Vector3d(0.5, -1.0, 0.2)))
                  .norm(),
              1e-12);
    const Eigen::Quaterniond truth(Eigen::AngleAxisd(0.3 + 0.8 * (t - 10.0), axis));
    EXPECT_LT(q.angularDistance(truth), 1e-9) << t;
  }
  EXPECT_EQ(buffer.interpolate(9.99, 0.05, &p, &q), LookupStatus::kOutside);
  EXPECT_EQ(buffer.interpolate(10.05, 0.05, &p, &q), LookupStatus::kOutside);
}

TEST(PoseBuffer, RejectsBadSamples) {
  PoseBuffer buffer;
  const Eigen::Quaterniond id = Eigen::Quaterniond::Identity();
  EXPECT_EQ(buffer.add(0.0, Eigen::Vector3d(NAN, 0, 0), id), SampleStatus::kNonFinite);
  EXPECT_EQ(buffer.add(0.0, Eigen::Vector3d::Zero(), Eigen::Quaterniond(2.0, 0, 0, 0)),
            SampleStatus::kBadQuaternion);
  EXPECT_EQ(buffer.add(0.0, Eigen::Vector3d::Zero(), Eigen::Quaterniond(0, 0, 0, 0)),
            SampleStatus::kBadQuaternion);
  EXPECT_EQ(buffer.add(0.0, Eigen::Vector3d::Zero(), id), SampleStatus::kAccepted);
  EXPECT_EQ(buffer.add(0.0, Eigen::Vector3d::Zero(), id), SampleStatus::kDuplicateStamp);
  EXPECT_EQ(buffer.add(-1.0, Eigen::Vector3d::Zero(), id), SampleStatus::kOutOfOrder);
  EXPECT_EQ(buffer.add(0.2, Eigen::Vector3d::Zero(), id), SampleStatus::kAccepted);
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
  EXPECT_EQ(buffer.interpolate(0.1, 0.05, &p, &q), LookupStatus::kGap);
  EXPECT_EQ(buffer.size(), 2u);
}

}  // namespace
}  // namespace asv_laser_assembler
