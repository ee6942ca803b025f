// k-d tree against brute force on random points (nearest, k nearest, radius).
#include "asv_map_maintenance/kd_tree.h"
#include "asv_map_maintenance/point_filters.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

using asv_map_maintenance::KdTree;

TEST(KdTree, MatchesBruteForce) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-10.f, 10.f);
  std::vector<Eigen::Vector3f> pts(5000);
  for (auto& p : pts) p = Eigen::Vector3f(u(rng), u(rng), 0.1f * u(rng));
  pts.push_back(pts[10]);  // duplicates must not break the build
  KdTree tree;
  tree.build(pts, 8);
  ASSERT_EQ(tree.size(), pts.size());
  for (int q = 0; q < 300; ++q) {
    const Eigen::Vector3f query(u(rng), u(rng), u(rng));
    std::vector<std::pair<float, int>> brute;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      brute.emplace_back((pts[i] - query).squaredNorm(), static_cast<int>(i));
    }
    std::sort(brute.begin(), brute.end());
    float d2 = 0.f;
    const int nn = tree.nearest(query, 1e9f, &d2);
    ASSERT_GE(nn, 0);
    EXPECT_FLOAT_EQ(d2, brute[0].first);
    std::vector<int> idx;
    std::vector<float> dist;
    tree.knn(query, 7, 1e9f, &idx, &dist);
    ASSERT_EQ(idx.size(), 7u);
    for (int k = 0; k < 7; ++k) EXPECT_FLOAT_EQ(dist[k], brute[k].first);
    tree.radius(query, 1.5f, &idx);
    const auto inside =
        std::count_if(brute.begin(), brute.end(),
                      [](const std::pair<float, int>& b) { return b.first <= 2.25f; });
    EXPECT_EQ(static_cast<long>(idx.size()), inside);
  }
  // A bounded search with nothing in range reports none.
  float d2 = 0.f;
  EXPECT_EQ(tree.nearest(Eigen::Vector3f(100.f, 100.f, 100.f), 1.f, &d2), -1);
}

TEST(PointFilters, VoxelCentroidsAndSubsampleCap) {
  // Two points in one 1 m voxel, one in another: two centroids, the first the mean of its pair.
  const std::vector<Eigen::Vector3f> pts = {
      {0.1f, 0.1f, 0.1f}, {0.3f, 0.5f, 0.9f}, {1.5f, 0.f, 0.f}};
  auto v = asv_map_maintenance::voxelFilter(pts, 1.0);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_TRUE(v[0].isApprox(Eigen::Vector3f(0.2f, 0.3f, 0.5f)));
  std::vector<Eigen::Vector3f> many(1000, Eigen::Vector3f::Zero());
  for (std::size_t i = 0; i < many.size(); ++i) many[i].x() = static_cast<float>(i);
  const auto s = asv_map_maintenance::randomSubsample(many, 100, 1);
  ASSERT_EQ(s.size(), 100u);
  for (std::size_t i = 1; i < s.size(); ++i) EXPECT_LT(s[i - 1].x(), s[i].x());  // order kept
}
