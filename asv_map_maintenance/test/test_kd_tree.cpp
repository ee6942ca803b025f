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

// The hinted search (ICP's): whatever the hint (none, the previous answer, another query's, a
// wrong one), the answer is the brute-force nearest point, among equally near points the first in
// leaf order. A lattice makes exact ties common; the queries drift as ICP's do.
TEST(KdTree, HintedNearestIsExactWhateverTheHint) {
  std::vector<Eigen::Vector3f> pts;
  for (int x = 0; x < 30; ++x)
    for (int y = 0; y < 30; ++y)
      for (int z = 0; z < 3; ++z) pts.emplace_back(0.25f * x, 0.25f * y, 0.5f * z);
  pts.push_back(pts[77]);  // a duplicate: two points at distance 0
  KdTree tree;
  tree.build(pts, 6);
  std::vector<int> leaf_of(pts.size());  // caller index -> leaf order
  for (std::size_t k = 0; k < pts.size(); ++k) leaf_of[tree.originalIndex(static_cast<int>(k))] = k;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-0.5f, 7.75f), step(-0.06f, 0.06f);
  std::uniform_int_distribution<int> pick(-1, static_cast<int>(pts.size()) - 1);
  const auto brute = [&](const Eigen::Vector3f& q, float max_d2) {
    std::pair<float, int> best(max_d2, -1);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const std::pair<float, int> c((pts[i] - q).squaredNorm(), leaf_of[i]);
      if (c.first < max_d2 && (best.second < 0 || c < best)) best = c;
    }
    return best;
  };
  KdTree::NearestHint other;
  int shortcut_cases = 0;
  for (int walk = 0; walk < 200; ++walk) {
    // Lattice points, midpoints (ties between 2-8 points) and random positions.
    Eigen::Vector3f q(u(rng), u(rng), 0.25f * static_cast<float>(walk % 5));
    if (walk % 3 == 0) q = (q / 0.125f).array().round().matrix() * 0.125f;
    KdTree::NearestHint hint;
    for (int it = 0; it < 8; ++it) {
      const float max_d2 = it == 7 ? 0.01f : 4.f;
      KdTree::NearestHint used = hint;
      if (it == 3) used = other;                         // a neighbouring query's answer
      if (it == 5) used.point = leaf_of[pick(rng) + 1];  // a wrong point in its cell's place
      if (it == 6) used = KdTree::NearestHint{pick(rng), pick(rng) % 50};  // anything
      float d2 = -1.f;
      const int got = tree.nearestLeaf(q, max_d2, &used, &d2);
      const std::pair<float, int> want = brute(q, max_d2);
      ASSERT_EQ(got, want.second) << "walk " << walk << " step " << it;
      if (got >= 0) {
        ASSERT_EQ(d2, want.first);
      }
      ASSERT_EQ(used.point, got);
      if (got >= 0) {
        // The returned hint's cell is usable: the same query again takes the shortcut or not,
        // with the same answer.
        KdTree::NearestHint again = used;
        float d2_again = -1.f;
        ASSERT_EQ(tree.nearestLeaf(q, max_d2, &again, &d2_again), got);
        shortcut_cases += again.cell == used.cell;
      }
      hint = used;
      other = used;
      if (walk % 3 != 0) q += Eigen::Vector3f(step(rng), step(rng), step(rng));
    }
  }
  EXPECT_GT(shortcut_cases, 100);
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
