// The session pose graph against known corrections: a pose source whose error drifts slowly, a few
// registrations to a fixed map and many sweep-to-sweep ones; an outlier must be dropped, bad input
// refused with a message.
#include "asv_map_maintenance/session_pose_graph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace mm = asv_map_maintenance;

namespace {

using Corrections = std::vector<mm::Vector6d, Eigen::aligned_allocator<mm::Vector6d>>;

// 60 sweeps, 10 s apart, along a 300 m pass; the true correction drifts from (1.5, -0.8, 0.2) m
// and 0.03 rad of yaw by a few centimetres and milliradians per sweep.
struct Scenario {
  std::vector<mm::GraphNode> nodes;
  Corrections truth;
};

Scenario drift(std::size_t sweeps) {
  Scenario s;
  for (std::size_t i = 0; i < sweeps; ++i) {
    mm::GraphNode n;
    n.stamp_s = 10.0 * static_cast<double>(i);
    n.position_m = Eigen::Vector3d(5.0 * static_cast<double>(i), 20.0, 0.0);
    s.nodes.push_back(n);
    const double t = static_cast<double>(i) / static_cast<double>(sweeps);
    mm::Vector6d c;
    c << 1.5 + 0.3 * t, -0.8 + 0.2 * std::sin(3.0 * t), 0.2, 0.0, 0.002 * t, 0.03 - 0.01 * t;
    s.truth.push_back(c);
  }
  return s;
}

Eigen::Isometry3d transformOf(const Scenario& s, std::size_t i) {
  return mm::correctionTransform(s.truth[i], s.nodes[i].position_m);
}

mm::GraphRegistration absolute(const Scenario& s, std::size_t i, double sigma_m) {
  mm::GraphRegistration g;
  g.node = static_cast<int>(i);
  g.measured = s.truth[i];
  g.covariance = mm::Matrix6d::Identity() * sigma_m * sigma_m;
  g.covariance.bottomRightCorner<3, 3>() *= 1e-4;
  return g;
}

// C_j = C_i o T  =>  T = C_i^-1 C_j, written about p_j.
mm::GraphRegistration relative(const Scenario& s, std::size_t i, std::size_t j, double sigma_m) {
  mm::GraphRegistration g;
  g.from = static_cast<int>(i);
  g.node = static_cast<int>(j);
  g.measured =
      mm::correctionVector(transformOf(s, i).inverse() * transformOf(s, j), s.nodes[j].position_m);
  g.covariance = mm::Matrix6d::Identity() * sigma_m * sigma_m;
  g.covariance.bottomRightCorner<3, 3>() *= 1e-4;
  return g;
}

double worstTranslationError(const Scenario& s, const mm::PoseGraphSolution& solution) {
  double worst = 0.0;
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    const Eigen::Vector3d probe = s.nodes[i].position_m + Eigen::Vector3d(0.0, 15.0, 2.0);
    const Eigen::Isometry3d found =
        mm::correctionTransform(solution.corrections[i], s.nodes[i].position_m);
    worst = std::max(worst, (found * probe - transformOf(s, i) * probe).norm());
  }
  return worst;
}

}  // namespace

TEST(SessionPoseGraph, CorrectionVectorAndTransformAreInverse) {
  const Eigen::Vector3d about(12.0, -3.0, 1.0);
  mm::Vector6d c;
  c << 0.4, -1.2, 0.05, 0.01, -0.02, 0.2;
  const mm::Vector6d back = mm::correctionVector(mm::correctionTransform(c, about), about);
  EXPECT_LT((back - c).norm(), 1e-12);
  // The translation part is the displacement of the point it is written about.
  EXPECT_LT((mm::correctionTransform(c, about) * about - about - c.head<3>()).norm(), 1e-12);
}

TEST(SessionPoseGraph, RecoversDriftingCorrectionsFromFewMapAndManySweepRegistrations) {
  const Scenario s = drift(60);
  std::vector<mm::GraphRegistration> regs;
  // The earlier map is seen only at the start and the end of the pass.
  for (std::size_t i : {0u, 1u, 2u, 57u, 58u, 59u}) regs.push_back(absolute(s, i, 0.02));
  for (std::size_t j = 1; j < s.nodes.size(); ++j) regs.push_back(relative(s, j - 1, j, 0.01));
  mm::PoseGraphParams params;
  params.registration_floor_m = 0.01;
  params.registration_floor_rad = 1e-4;
  const mm::PoseGraphSolution solution = mm::solvePoseGraph(s.nodes, regs, params);
  ASSERT_TRUE(solution.solved);
  EXPECT_EQ(solution.dropped, 0u);
  // The source prior (2 m) alone would leave the corrections near zero: metres off.
  EXPECT_LT(worstTranslationError(s, solution), 0.10);
}

TEST(SessionPoseGraph, WithoutRegistrationsTheCorrectionsStayAtThePrior) {
  const Scenario s = drift(10);
  const mm::PoseGraphSolution solution = mm::solvePoseGraph(s.nodes, {}, mm::PoseGraphParams());
  ASSERT_TRUE(solution.solved);
  for (const auto& c : solution.corrections) EXPECT_LT(c.norm(), 1e-9);
}

TEST(SessionPoseGraph, DropsAnAliasedRegistrationAndKeepsTheRest) {
  const Scenario s = drift(40);
  std::vector<mm::GraphRegistration> regs;
  for (std::size_t i = 0; i < s.nodes.size(); i += 4) regs.push_back(absolute(s, i, 0.02));
  for (std::size_t j = 1; j < s.nodes.size(); ++j) regs.push_back(relative(s, j - 1, j, 0.01));
  // A registration that locked onto the wrong stretch of bank, 6 m along it.
  mm::GraphRegistration alias = absolute(s, 21, 0.02);
  alias.measured(0) += 6.0;
  regs.push_back(alias);
  const mm::PoseGraphSolution solution = mm::solvePoseGraph(s.nodes, regs, mm::PoseGraphParams());
  ASSERT_TRUE(solution.solved);
  EXPECT_FALSE(solution.registration_kept.back());
  EXPECT_EQ(solution.dropped, 1u);
  EXPECT_LT(worstTranslationError(s, solution), 0.10);
}

TEST(SessionPoseGraph, AnUninformativeDirectionKeepsThePrior) {
  // One sweep, registered to the map with x free (a straight bank along x): x keeps the source's
  // prior (zero), y and z take the measurement.
  const Scenario s = drift(1);
  mm::GraphRegistration g = absolute(s, 0, 0.02);
  g.covariance(0, 0) = 1e8;
  const mm::PoseGraphSolution solution = mm::solvePoseGraph(s.nodes, {g}, mm::PoseGraphParams());
  ASSERT_TRUE(solution.solved);
  EXPECT_NEAR(solution.corrections[0](0), 0.0, 1e-3);
  EXPECT_NEAR(solution.corrections[0](1), s.truth[0](1), 0.01);
  EXPECT_NEAR(solution.corrections[0](2), s.truth[0](2), 0.01);
}

TEST(SessionPoseGraph, RefusesBadInputWithAMessage) {
  Scenario s = drift(5);
  std::vector<mm::GraphRegistration> regs{relative(s, 3, 1, 0.01)};  // backwards in time
  EXPECT_THROW(mm::solvePoseGraph(s.nodes, regs, mm::PoseGraphParams()), std::invalid_argument);
  regs = {absolute(s, 1, 0.01)};
  regs[0].node = 9;  // no such node
  EXPECT_THROW(mm::solvePoseGraph(s.nodes, regs, mm::PoseGraphParams()), std::invalid_argument);
  regs = {absolute(s, 1, 0.01)};
  regs[0].measured(2) = std::nan("");
  EXPECT_THROW(mm::solvePoseGraph(s.nodes, regs, mm::PoseGraphParams()), std::invalid_argument);
  s.nodes[2].position_m.x() = std::nan("");
  EXPECT_THROW(mm::solvePoseGraph(s.nodes, {}, mm::PoseGraphParams()), std::invalid_argument);
  s = drift(5);
  s.nodes[3].stamp_s = s.nodes[2].stamp_s;  // two sweeps at one stamp
  EXPECT_THROW(mm::solvePoseGraph(s.nodes, {}, mm::PoseGraphParams()), std::invalid_argument);
  // A covariance that is not one is ignored (never kept), not a crash.
  s = drift(5);
  regs = {absolute(s, 1, 0.01)};
  regs[0].covariance(0, 0) = -1.0;
  const mm::PoseGraphSolution solution = mm::solvePoseGraph(s.nodes, regs, mm::PoseGraphParams());
  EXPECT_TRUE(solution.solved);
  EXPECT_FALSE(solution.registration_kept[0]);
}
