// The parallel stages give the same bits for any thread count (`threads`): the k-d tree, the map
// normals, the points a sweep adds, the registration and the P(dynamic) update, each run with one
// thread and with three (more than this machine's cores: the split must not depend on them).
#include "asv_map_maintenance/dynamic_probability.h"
#include "asv_map_maintenance/icp_registration.h"
#include "asv_map_maintenance/point_map.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>

using namespace asv_map_maintenance;

namespace {

MapMaintenanceParams paramsWithThreads(int threads) {
  MapMaintenanceParams p;
  p.threads = p.map_filters.threads = p.icp.threads = p.dynamic.threads = threads;
  return p;
}

// The harbour's surfaces at 15 cm (~310k points) with their normals left to the map.
std::unique_ptr<PointMap> harbourMap(const MapMaintenanceParams& p) {
  std::vector<Eigen::Vector3f> pts, nrm;
  asv_test::sampleSurfaces(asv_test::harbourScene(), 0.15f, &pts, &nrm);
  std::unique_ptr<PointMap> map(new PointMap(p.map, p.map_filters));
  for (const auto& q : pts) map->appendRaw(q, Eigen::Vector3f::Constant(NAN), 0.5f, 1, 0.0, 0.0);
  map->rebuildIndex();
  return map;
}

asv_map_maintenance::Sweep harbourSweep(double stamp_s, bool rays) {
  asv_test::ScanPattern pattern;
  pattern.azimuth_step_rad = 0.012f;
  pattern.elevation_step_rad = 0.012f;
  pattern.range_noise_m = 0.01f;
  pattern.keep_misses = rays;
  return asv_test::castSweep(asv_test::harbourScene(), {0.3f, -0.2f, 1.5f}, {1.3f, 0.1f, 1.5f},
                             pattern, stamp_s);
}

template <typename T>
bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

void expectSameMaps(const PointMap& a, const PointMap& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.index().size(), b.index().size());
  for (std::size_t k = 0; k < a.index().size(); ++k) {
    ASSERT_EQ(a.index().originalIndex(static_cast<int>(k)),
              b.index().originalIndex(static_cast<int>(k)));
  }
  EXPECT_TRUE(sameBytes(a.positions(), b.positions()));
  EXPECT_TRUE(sameBytes(a.normals(), b.normals()));
  EXPECT_TRUE(sameBytes(a.pDynamic(), b.pDynamic()));
  EXPECT_TRUE(sameBytes(a.evidence(), b.evidence()));
  EXPECT_TRUE(sameBytes(a.observations(), b.observations()));
  EXPECT_TRUE(sameBytes(a.lastSeen(), b.lastSeen()));
}

}  // namespace

TEST(ThreadCount, MapTreeAndNormalsAreTheSame) {
  const auto one = harbourMap(paramsWithThreads(1));
  const auto three = harbourMap(paramsWithThreads(3));
  ASSERT_GT(one->size(), 50000u);
  expectSameMaps(*one, *three);
  std::size_t with_normal = 0;
  for (const auto& n : one->normals()) with_normal += n.allFinite();
  EXPECT_GT(with_normal, one->size() * 9 / 10);
}

TEST(ThreadCount, RegistrationAndDynamicUpdateAreTheSame) {
  const MapMaintenanceParams p1 = paramsWithThreads(1), p3 = paramsWithThreads(3);
  const auto map1 = harbourMap(p1);
  const auto map3 = harbourMap(p3);
  asv_map_maintenance::Sweep sweep = harbourSweep(10.0, true);
  Eigen::Isometry3d error = Eigen::Isometry3d::Identity();
  error.linear() = Eigen::AngleAxisd(0.015, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  error.translation() = Eigen::Vector3d(0.3, -0.2, 0.05);
  transformSweep(error, &sweep);

  const IcpRegistration icp1(p1.reading_filters, p1.icp), icp3(p3.reading_filters, p3.icp);
  const RegistrationResult r1 = icp1.registerPoints(
      sweep.points, *map1, Eigen::Isometry3d::Identity(), Eigen::Vector3d::Zero());
  const RegistrationResult r3 = icp3.registerPoints(
      sweep.points, *map3, Eigen::Isometry3d::Identity(), Eigen::Vector3d::Zero());
  ASSERT_TRUE(r1.accepted) << r1.reason;
  // It found the truth (the inverse of the error) to a centimetre: the comparison is of a real
  // registration, not of two failures.
  EXPECT_LT((r1.transform * error).translation().norm(), 0.01);
  EXPECT_EQ(r1.iterations, r3.iterations);
  EXPECT_EQ(r1.correspondences, r3.correspondences);
  EXPECT_EQ(
      std::memcmp(r1.transform.matrix().data(), r3.transform.matrix().data(), 16 * sizeof(double)),
      0);
  EXPECT_EQ(std::memcmp(r1.covariance.data(), r3.covariance.data(), 36 * sizeof(double)), 0);

  // Corrected sweeps with their rays without return update both maps, then add their points.
  transformSweep(r1.transform, &sweep);
  DynamicProbabilityUpdater dyn1(p1.dynamic), dyn3(p3.dynamic);
  const asv_map_maintenance::Sweep readings =
      withNoReturnReadings(sweep, p1.dynamic.no_return_range_m);
  for (int pass = 0; pass < 2; ++pass) {
    const DynamicUpdateStats s1 = dyn1.update(readings, map1.get());
    const DynamicUpdateStats s3 = dyn3.update(readings, map3.get());
    EXPECT_GT(s1.updated, 10000u);
    EXPECT_EQ(s1.matched, s3.matched);
    EXPECT_EQ(s1.updated, s3.updated);
    EXPECT_EQ(s1.occluded, s3.occluded);
    EXPECT_EQ(s1.confirmed, s3.confirmed);
    const AddPointsResult a1 = map1->addPoints(sweep.points, 10.0, 0.5);
    const AddPointsResult a3 = map3->addPoints(sweep.points, 10.0, 0.5);
    EXPECT_EQ(a1.added, a3.added);
    EXPECT_EQ(a1.near_existing, a3.near_existing);
    // Raised by 15 cm, the second pass adds points (and its update reaches the pending ones).
    Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
    shift.translation() = Eigen::Vector3d(0.0, 0.0, 0.15);
    transformSweep(shift, &sweep);
  }
  expectSameMaps(*map1, *map3);
  map1->rebuildIndex();
  map3->rebuildIndex();
  expectSameMaps(*map1, *map3);
}
