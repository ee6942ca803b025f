// IC on a real recording nobody on this project produced (/work/shared/data/real/README.md):
// husky_parking_lot_gps_imu.bag, driven through EstimatorAdapter like the nodelets. Skipped with a
// message when the folder is absent.
//
// The recording has no compass. Heading adapter (documented choice): a CompassHeading is built
// from the IMU's own orientation. The README's mounting (base_link -> imu_link, static TF
// "0 -0.3 0.52 yaw -pi/2 pitch 0 roll pi/2") is applied, q_ref_base = q_ref_imu * q_base_imu^-1,
// and the yaw of base_link's x axis in the IMU's reference frame is taken. That reference frame
// is the sensor's own (magnetic, unknown declination), so its yaw offset to ENU is aligned once
// with the GPS course over the first 60 s of driving (alignYawWithGpsCourse, the alignment
// process_bag's inputs.imu_heading_reference gps_course uses over the whole bag), as one would
// calibrate a compass; the offset is printed. No other tuning: the shipped ic.yaml is
// used with only the local datum moved to the first fix (Zurich's would tilt the tangent plane).
// The GPS antenna's position on the Husky is not given: its mounting is taken at base_link.
#include <asv_evaluation/metrics.h>
#include <asv_evaluation/statistics.h>
#include <asv_msgs/CompassHeading.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <tf2/LinearMath/Quaternion.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "asv_estimation/heading_alignment.h"
#include "bag_replay.h"

namespace asv_estimation {
namespace {

namespace ae = asv_evaluation;

std::string huskyBag() {
  const char* env = std::getenv("ASV_SHARED_DIR");
  const std::string shared = env ? env : ASV_SHARED_DIR_DEFAULT;
  return shared + "/data/real/husky_parking_lot_gps_imu.bag";
}

/// ic.yaml with the local_enu datum moved to (lat, lon, h); every other value as shipped.
std::string icConfigAtDatum(double lat_deg, double lon_deg, double height_m) {
  std::ifstream in(std::string(ASV_ESTIMATION_CONFIG_DIR) + "/ic.yaml");
  std::ostringstream out;
  out.precision(12);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find("datum_latitude_deg:") != std::string::npos)
      out << "  datum_latitude_deg: " << lat_deg << "\n";
    else if (line.find("datum_longitude_deg:") != std::string::npos)
      out << "  datum_longitude_deg: " << lon_deg << "\n";
    else if (line.find("datum_height_m:") != std::string::npos)
      out << "  datum_height_m: " << height_m << "\n";
    else
      out << line << "\n";
  }
  const std::string path = ::testing::TempDir() + "asv_estimation_husky_ic.yaml";
  const std::string tmp = path + ".tmp";
  std::ofstream(tmp) << out.str();
  std::rename(tmp.c_str(), path.c_str());
  return path;
}

struct Stamped {
  double t, value;
};

TEST(RegressionReal, HuskyIcFollowsGpsSmoothlyWithoutPilingUpRejections) {
  const std::string path = huskyBag();
  if (!std::ifstream(path).good())
    GTEST_SKIP() << "real data not found at " << path << " (set ASV_SHARED_DIR)";
  rosbag::Bag bag(path);
  rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{"/imu/data", "/fix"}));

  StaticMounts mounts;
  mounts.add(
      staticTransform("base_link", "imu_link", 0.0, -0.3, 0.52, -M_PI / 2.0, 0.0, M_PI / 2.0));
  mounts.add(staticTransform("base_link", "gps", 0.0, 0.0, 0.0, 0.0, 0.0, 0.0));
  mounts.add(staticTransform("base_link", "compass_link", 0.0, 0.0, 0.0, 0.0, 0.0, 0.0));
  tf2::Quaternion tq;
  tq.setRPY(M_PI / 2.0, 0.0, -M_PI / 2.0);
  const Eigen::Quaterniond q_base_imu(tq.w(), tq.x(), tq.y(), tq.z());

  // Pass 1: fixes and the IMU's base_link yaw (ENU convention, its own reference) for alignment.
  std::vector<sensor_msgs::NavSatFix> fixes;
  std::vector<Stamped> imu_yaw;
  for (const rosbag::MessageInstance& m : view) {
    if (auto fix = m.instantiate<sensor_msgs::NavSatFix>()) {
      fixes.push_back(*fix);
    } else if (auto imu = m.instantiate<sensor_msgs::Imu>()) {
      const Eigen::Quaterniond q_ref_imu(imu->orientation.w, imu->orientation.x, imu->orientation.y,
                                         imu->orientation.z);
      const Eigen::Vector3d x_axis = (q_ref_imu * q_base_imu.inverse()) * Eigen::Vector3d::UnitX();
      imu_yaw.push_back({imu->header.stamp.toSec(), std::atan2(x_axis.y(), x_axis.x())});
    }
  }
  ASSERT_GT(fixes.size(), 500u);
  ASSERT_GT(imu_yaw.size(), 5000u);
  const std::string config =
      icConfigAtDatum(fixes.front().latitude, fixes.front().longitude, fixes.front().altitude);
  test::FedFilter ic("ic", config, mounts);

  ae::Trajectory gps("gps");
  for (const auto& fix : fixes) {
    ae::TrajectorySample s;
    s.t = fix.header.stamp.toSec();
    ASSERT_TRUE(ic.adapter->worldPosition(fix, &s.position));
    gps.append(s);
  }
  // Yaw offset IMU reference -> ENU from the GPS course while driving (the first 60 s).
  std::vector<TimedPosition> early_fixes;
  const auto& g = gps.samples();
  for (std::size_t k = 0; k < g.size() && g[k].t < g.front().t + 60.0; ++k)
    early_fixes.push_back(
        {g[k].t, g[k].position.head<2>(), std::sqrt(fixes[k].position_covariance[0])});
  std::vector<TimedYaw> yaw_samples;
  for (const Stamped& y : imu_yaw) yaw_samples.push_back({y.t, y.value});
  const HeadingAlignment alignment =
      alignYawWithGpsCourse(early_fixes, yaw_samples, HeadingAlignmentParams());
  ASSERT_TRUE(alignment.ok) << alignment.error;
  const double yaw_offset = alignment.offset_rad;
  std::printf("[husky] IMU yaw reference -> ENU offset %.1f deg (%zu GPS chords)\n",
              yaw_offset * 180.0 / M_PI, alignment.chords);

  // Pass 2: the filter, fed in bag order; a heading message with every IMU message.
  std::size_t compass_messages = 0;
  for (const rosbag::MessageInstance& m : view) {
    if (auto fix = m.instantiate<sensor_msgs::NavSatFix>()) {
      ic.adapter->onGps(*fix);
    } else if (auto imu = m.instantiate<sensor_msgs::Imu>()) {
      ic.adapter->onImu(*imu);
      const Eigen::Quaterniond q_ref_imu(imu->orientation.w, imu->orientation.x, imu->orientation.y,
                                         imu->orientation.z);
      const Eigen::Vector3d x_axis = (q_ref_imu * q_base_imu.inverse()) * Eigen::Vector3d::UnitX();
      const double yaw_enu = std::atan2(x_axis.y(), x_axis.x()) + yaw_offset;
      asv_msgs::CompassHeading heading;
      heading.header.stamp = imu->header.stamp;
      heading.header.frame_id = "compass_link";
      heading.heading = std::remainder(M_PI / 2.0 - yaw_enu, 2.0 * M_PI);  // clockwise from north
      heading.variance = 0.0;     // unknown: the configured compass noise is used
      heading.true_north = true;  // the offset above already aligns it with the map
      ic.adapter->onCompass(heading);
      ++compass_messages;
    }
    ic.drain();
  }
  ic.adapter->flush();
  ic.drain();
  ASSERT_TRUE(ic.adapter->mounted()) << ic.adapter->lastMountError();

  const Estimator& f = ic.adapter->filter();
  const SensorCounters& gps_c = f.counters(Sensor::kGps);
  const SensorCounters& compass_c = f.counters(Sensor::kCompass);
  const double gps_rejected = static_cast<double>(
      gps_c.rejected_invalid + gps_c.rejected_out_of_order + gps_c.rejected_gate);
  const double compass_rejected = static_cast<double>(
      compass_c.rejected_invalid + compass_c.rejected_out_of_order + compass_c.rejected_gate);
  const auto& traj = ic.trajectory.samples();
  ASSERT_FALSE(traj.empty());
  std::printf(
      "[husky] IC: %zu estimates over %.1f s (recording %.1f s), resets %llu; GPS accepted %llu, "
      "rejected %.0f (%.2f%%); heading accepted %llu, rejected %.0f (%.2f%%)\n",
      traj.size(), traj.back().t - traj.front().t, g.back().t - g.front().t,
      static_cast<unsigned long long>(f.resets()), static_cast<unsigned long long>(gps_c.accepted),
      gps_rejected, 100.0 * gps_rejected / fixes.size(),
      static_cast<unsigned long long>(compass_c.accepted), compass_rejected,
      100.0 * compass_rejected / compass_messages);

  // Start to end: the estimate covers the recording and never reset.
  EXPECT_LT(traj.front().t - g.front().t, 5.0);
  EXPECT_LT(g.back().t - traj.back().t, 1.0);
  EXPECT_EQ(f.resets(), 0u);
  EXPECT_LT(gps_rejected, 0.05 * fixes.size());
  EXPECT_LT(compass_rejected, 0.05 * compass_messages);

  // Within a few metres of the fixes (3-D distance at every fix stamp).
  const ae::Summary distance =
      ae::summarize(ae::positionError(ic.trajectory, gps, ae::AlignmentOptions()).value);
  std::printf("[husky] IC to GPS distance: median %.2f m, q3 %.2f m, max %.2f m\n", distance.median,
              distance.q3, distance.max);
  EXPECT_LT(distance.median, 3.0);

  // Smoother than the fixes at the GPS rate (0.4 s): Eq. 7 on positions, Eq. 8 on velocities
  // (GPS velocity differentiated over +-0.4 s, as the paper's baseline).
  const double period = 0.4;
  const double ic_dpos =
      ae::summarize(ae::positionDiscontinuity(ic.trajectory, period).value).median;
  const double gps_dpos = ae::summarize(ae::positionDiscontinuity(gps, period).value).median;
  const double ic_dvel =
      ae::summarize(ae::velocityDiscontinuity(ic.trajectory, period).value).median;
  const double gps_dvel =
      ae::summarize(ae::velocityDiscontinuity(gps.withDifferentiatedVelocity(period), period).value)
          .median;
  std::printf(
      "[husky] median d_pos at %.1f s: IC %.4f m, GPS %.4f m; median d_vel: IC %.4f m/s, "
      "GPS %.4f m/s\n",
      period, ic_dpos, gps_dpos, ic_dvel, gps_dvel);
  EXPECT_LT(ic_dvel, gps_dvel);
  if (!(ic_dpos < gps_dpos))
    std::printf("NOT MET: IC median d_pos %.4f m not below GPS %.4f m\n", ic_dpos, gps_dpos);
  EXPECT_LT(ic_dpos, gps_dpos);
}

}  // namespace
}  // namespace asv_estimation
