// score_map's scorer against maps whose truth is known by construction: points cast on the
// October scene's surfaces (exact, no noise), shifted by a known map offset, with states set by
// the test. The scorer must find the offset, label the October boat's place as changed once the
// map has seen April, count SA / DA / unknown exactly, and put floating points on no surface.
#include "map_truth_score.h"

#include <asv_simulation/random.h>
#include <asv_simulation/shore_scene.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace ah = asv_headless;
namespace sim = asv_simulation;
using asv_map_maintenance::PointState;

namespace {

struct CastMap {
  std::vector<Eigen::Vector3f> positions;
  std::vector<std::string> materials;  // of the surface each point was cast on
};

// A fan of beams from a pass 14 m off the waterline, every return kept (porous surfaces drawn).
CastMap castOctober(const Eigen::Vector3d& offset_m) {
  const sim::ShoreScene scene("october");
  sim::Rng rng(11, sim::kStreamLaser);
  CastMap map;
  for (double x = 70.0; x <= 190.0; x += 2.0) {
    const Eigen::Vector3d origin(x, 64.0, 1.5);
    for (double yaw = 0.35; yaw <= 2.8; yaw += 0.02) {
      for (double pitch = -0.08; pitch <= 0.35; pitch += 0.03) {
        const Eigen::Vector3d dir(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
                                  std::sin(pitch));
        const sim::RayHit hit = scene.cast(origin, dir, 60.0, &rng);
        if (!hit.hit || hit.water) continue;
        map.positions.push_back((origin + hit.range_m * dir + offset_m).cast<float>());
        map.materials.push_back(scene.material(hit.material).name);
      }
    }
  }
  return map;
}

const ah::ObjectScore* find(const ah::MapTruthScore& score, const std::string& prefix) {
  for (const ah::ObjectScore& o : score.objects)
    if (o.object.compare(0, prefix.size(), prefix) == 0) return &o;
  return nullptr;
}

}  // namespace

TEST(MapTruthScore, FindsTheOffsetAndCountsStatesPerTruthClass) {
  const Eigen::Vector3d offset(0.9, -0.6, 0.15);  // [m] the map's frame error
  CastMap map = castOctober(offset);
  ASSERT_GT(map.positions.size(), 20000u);
  // States: the boat's points dynamic, every 10th static point dynamic, every 7th unknown.
  std::vector<PointState> states;
  std::size_t expected_static = 0, expected_wrong = 0, boat = 0;
  for (std::size_t i = 0; i < map.positions.size(); ++i) {
    if (map.materials[i] == "moored_boat") {
      states.push_back(PointState::kDynamic);
      ++boat;
    } else if (map.materials[i] == "willow") {
      states.push_back(PointState::kUnknown);
    } else if (i % 7 == 0) {
      states.push_back(PointState::kUnknown);
    } else if (i % 10 == 0) {
      states.push_back(PointState::kDynamic);
      ++expected_wrong;
    } else {
      states.push_back(PointState::kStatic);
      ++expected_static;
    }
  }
  ASSERT_GT(boat, 100u);
  // Points floating 4 m above the water, far from every surface: a smeared shore.
  for (int k = 0; k < 200; ++k) {
    map.positions.emplace_back(75.f + 0.5f * k, 40.f, 4.f);
    states.push_back(PointState::kStatic);
  }
  const ah::MapTruthScore score = ah::scoreMapAgainstScenes(
      map.positions, states, {"october", "april"}, ah::TruthScoreParams());
  std::printf("%s", ah::toMarkdown(score).c_str());
  EXPECT_LT((score.map_offset_m - offset).norm(), 0.03) << score.map_offset_m.transpose();
  EXPECT_EQ(score.points, map.positions.size());
  EXPECT_EQ(score.no_surface_points, 200u);
  const double expected_sa =
      static_cast<double>(expected_static) / static_cast<double>(expected_static + expected_wrong);
  // The few static points within the tolerance of the October boat's place count there.
  EXPECT_NEAR(score.staticAccuracy(), expected_sa, 0.005);
  EXPECT_GT(score.dynamicAccuracy(), 0.97);
  const ah::ObjectScore changed = score.total(ah::TruthClass::kChanged);
  EXPECT_GE(changed.points, boat * 9 / 10);
  EXPECT_EQ(score.total(ah::TruthClass::kSeasonal).static_points, 0u);
  const ah::ObjectScore* house = find(score, "boathouse");
  ASSERT_NE(house, nullptr);
  EXPECT_GT(house->points, 500u);
  EXPECT_LT(score.boathouseRmsM(), 0.01);  // exact returns: walls of no thickness
}

// A session's GPS error at the map's start can be metres, across the shore: along the bank's
// slope a y offset looks like a z offset on most points, and only the structures tell them apart.
TEST(MapTruthScore, FindsAMetresLargeOffsetAcrossTheShore) {
  for (const Eigen::Vector3d& offset :
       {Eigen::Vector3d(0.4, 3.5, -0.2), Eigen::Vector3d(-1.8, -1.7, -1.2)}) {
    const CastMap map = castOctober(offset);
    const std::vector<PointState> states(map.positions.size(), PointState::kStatic);
    const ah::MapTruthScore score =
        ah::scoreMapAgainstScenes(map.positions, states, {"october"}, ah::TruthScoreParams());
    EXPECT_LT((score.map_offset_m - offset).norm(), 0.05)
        << "found " << score.map_offset_m.transpose() << " for " << offset.transpose();
    EXPECT_LT(score.no_surface_points, map.positions.size() / 100);
  }
}

TEST(MapTruthScore, OneSessionHasNoChangeAndBadInputIsRefused) {
  const CastMap map = castOctober(Eigen::Vector3d::Zero());
  const std::vector<PointState> states(map.positions.size(), PointState::kStatic);
  const ah::MapTruthScore score =
      ah::scoreMapAgainstScenes(map.positions, states, {"october"}, ah::TruthScoreParams());
  EXPECT_EQ(score.total(ah::TruthClass::kChanged).points, 0u);  // nothing moved yet
  EXPECT_LT(score.map_offset_m.norm(), 0.02);
  EXPECT_NEAR(score.staticAccuracy(), 1.0, 1e-12);
  EXPECT_THROW(ah::scoreMapAgainstScenes(map.positions, states, {"july"}, ah::TruthScoreParams()),
               std::invalid_argument);
  EXPECT_THROW(ah::scoreMapAgainstScenes(map.positions, {}, {"october"}, ah::TruthScoreParams()),
               std::invalid_argument);
  EXPECT_THROW(ah::scoreMapAgainstScenes(map.positions, states, {}, ah::TruthScoreParams()),
               std::invalid_argument);
}
