// Real data: register car_cloud401 onto car_cloud400 (libpointmatcher example scans) from the
// identity and compare with the ground truth of carCloudList.csv.
#include "asv_map_maintenance/icp_registration.h"
#include "asv_map_maintenance/text_cloud_io.h"

#include <asv_common/strict_config.h>
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

using namespace asv_map_maintenance;

namespace {

// Reads the 4x4 row-major ground truth of `name` from carCloudList.csv.
bool readGroundTruth(const std::string& path, const std::string& name, Eigen::Isometry3d* T) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    std::string reading;
    fields >> reading;
    if (reading != name) continue;
    Eigen::Matrix4d m;
    for (int i = 0; i < 16; ++i) fields >> m(i / 4, i % 4);
    if (!fields) return false;
    T->matrix() = m;
    return true;
  }
  return false;
}

}  // namespace

// The chain used on the car park scans: config/car_park.yaml through the strict reader.
MapMaintenanceParams carParkParams() {
  auto config =
      asv_common::StrictConfig::fromFile(std::string(ASV_PACKAGE_DIR) + "/config/car_park.yaml");
  const MapMaintenanceParams p = readParams(&config);
  readNodeParams(&config);
  config.finish();
  return p;
}

TEST(IcpRealData, CarPark401Onto400RecoversGroundTruth) {
  const std::string shared = asv_test::sharedDir();
  const std::string dir = asv_test::sharedDirCandidate() + "/data/real";
  std::ifstream probe(dir + "/car_cloud400.csv");
  if (shared.empty() || !probe) {
    GTEST_SKIP() << "real data folder " << dir << " is absent (set ASV_SHARED_DIR): skipped";
  }
  const TextCloud reference = loadTextCloud(dir + "/car_cloud400.csv");
  const TextCloud reading = loadTextCloud(dir + "/car_cloud401.csv");
  ASSERT_EQ(reference.normals.size(), reference.points.size());
  ASSERT_TRUE(reading.normals.empty());
  Eigen::Isometry3d truth;
  ASSERT_TRUE(readGroundTruth(dir + "/carCloudList.csv", "car_cloud401.csv", &truth));

  const MapMaintenanceParams p = carParkParams();
  const auto t0 = std::chrono::steady_clock::now();
  PointMap map(p.map, p.map_filters);
  for (const auto& q : reference.points) {
    map.appendRaw(q, Eigen::Vector3f::Constant(NAN), 0.5f, 1, 0.0, 0.0);
  }
  map.rebuildIndex();  // our own PCA normals; the file's normals are only used as a check below
  const auto t1 = std::chrono::steady_clock::now();
  IcpRegistration icp(p.reading_filters, p.icp);
  const RegistrationResult r = icp.registerPoints(
      reading.points, map, Eigen::Isometry3d::Identity(), Eigen::Vector3d::Zero());
  const auto t2 = std::chrono::steady_clock::now();

  const double trans_err_m = (r.solution.translation() - truth.translation()).norm();
  const double rot_err_deg =
      Eigen::AngleAxisd(r.solution.linear() * truth.linear().transpose()).angle() * 180.0 / M_PI;
  std::printf(
      "[car pair] accepted=%d reason='%s' iterations=%d reading=%zu pairs=%zu overlap=%.3f "
      "rms=%.4f m min_eig=%.4f\n[car pair] translation error %.4f m, rotation error %.4f deg; "
      "map build %.0f ms, ICP %.0f ms (timing informative only: see bench_asv_map_maintenance)\n",
      r.accepted, r.reason.c_str(), r.iterations, r.reading_points, r.correspondences,
      r.overlap_ratio, r.residual_rms_m, r.min_eigenvalue, trans_err_m, rot_err_deg,
      std::chrono::duration<double, std::milli>(t1 - t0).count(),
      std::chrono::duration<double, std::milli>(t2 - t1).count());
  EXPECT_TRUE(r.accepted) << r.reason;
  EXPECT_LT(trans_err_m, 0.05);
  EXPECT_LT(rot_err_deg, 0.5);
  // Own normals agree with the file's (sign-free) for the majority of points (the file's come
  // from another estimator and neighbourhood, so not all).
  std::size_t agree = 0;
  for (std::size_t i = 0; i < reference.points.size(); ++i) {
    if (std::fabs(map.normals()[i].dot(reference.normals[i].normalized())) > 0.9f) ++agree;
  }
  const double agree_fraction = static_cast<double>(agree) / reference.points.size();
  std::printf("[car pair] %.3f of the PCA normals within 25.8 deg of the file's normals\n",
              agree_fraction);
  EXPECT_GT(agree_fraction, 0.5);
}
