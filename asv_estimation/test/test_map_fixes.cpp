// Registrations to the shore map as position fixes in MB3D and MBCF (Estimator::addMapFix),
// against a Fossen truth with a Gauss-Markov GPS offset drawn independently of the filters:
//   - against an anchored map (offset known to 0.3 m) the GPS offset becomes observable: the
//     position error falls well below the same filter's without the map, and below the GPS's;
//     the estimated map offset lies within 2 sigma of the true one;
//   - fixes that arrive 2 s late (a sweep is registered after it ended) do nearly as well as
//     on-time ones;
//   - a map started from the filter's own estimate (anchorMapToCurrentEstimate) keeps the filter
//     consistent: its offset is the filter's error at that moment, within the stated 2 sigma;
//   - disabled (map_fix.enabled false) every fix is refused and the estimate is bit for bit the
//     filter's own; invalid, too late, premature and unanchored fixes are refused and counted.
#include <gtest/gtest.h>

#include "asv_estimation/ic_filter.h"
#include "asv_estimation/mb3d_filter.h"
#include "asv_estimation/mbcf_filter.h"
#include "scenario.h"

#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <random>
#include <vector>

namespace asv_estimation {
namespace {

constexpr double kDuration = 300.0;                      // [s]
constexpr double kEvalFrom = 60.0;                       // [s]
constexpr double kFixPeriod = 3.0;                       // [s] one registered sweep every 3 s
const Eigen::Vector3d kTrueMapOffset(0.35, -0.25, 0.1);  // [m] map minus world, NED
constexpr double kAnchorStd = 0.3;                       // [m] stated prior of the anchor

/// The Fossen scenario with a Gauss-Markov GPS offset (1.5 m horizontal, 2.5 m vertical per
/// axis, 300 s) added to every fix; `offsets` receives the true offset per GPS event stamp.
test::Scenario offsetScenario(std::vector<std::pair<double, Eigen::Vector3d>>* offsets) {
  test::SensorSimulator sim;
  test::Scenario sc = test::fossenScenario(kDuration, &sim, test::ThrustProfile::kSlowTurns);
  std::mt19937 rng(7);
  std::normal_distribution<double> unit(0.0, 1.0);
  const Eigen::Vector3d sigma(1.5, 1.5, 2.5);
  Eigen::Vector3d b(sigma.x() * unit(rng), sigma.y() * unit(rng), sigma.z() * unit(rng));
  double last = 0.0;
  for (test::Event& e : sc.events) {
    if (e.sensor != Sensor::kGps) continue;
    const double phi = std::exp(-(e.stamp - last) / 300.0);
    last = e.stamp;
    for (int i = 0; i < 3; ++i)
      b(i) = phi * b(i) + std::sqrt(1.0 - phi * phi) * sigma(i) * unit(rng);
    e.gps.antenna_position_ned += b;
    offsets->emplace_back(e.stamp, b);
  }
  return sc;
}

struct Outcome {
  double horizontal_rms_m = 0.0;      // position error after kEvalFrom
  double gps_horizontal_rms_m = 0.0;  // raw GPS at the CoG (lever arm removed with the truth)
  double horizontal_nees = 0.0;       // mean, 2 dof
  double offset_rms_m = 0.0;          // horizontal GPS-offset estimate error
  Eigen::Vector3d map_offset = Eigen::Vector3d::Zero(), map_offset_std = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> positions;  // estimate after each IMU sample (bitwise checks)
  SensorCounters map_counters;
};

enum class Anchor { kNone, kPrior, kOwnEstimateAt60s };

/// Feeds the scenario; map fixes every kFixPeriod from 30 s on, z = truth + map offset + noise,
/// delivered `delay_s` after their stamp. With Anchor::kOwnEstimateAt60s the map starts at 60 s
/// from the estimate, so its true offset is the estimate's error then (fixes begin after it).
template <class Filter>
Outcome run(Filter* filter, const test::Scenario& sc,
            const std::vector<std::pair<double, Eigen::Vector3d>>& offsets, bool feed_fixes,
            double delay_s, Anchor anchor) {
  Outcome o;
  std::mt19937 rng(11);
  std::normal_distribution<double> unit(0.0, 0.1);
  if (anchor == Anchor::kPrior)
    filter->setMapOffsetPrior(Eigen::Vector3d::Zero(),
                              Eigen::Matrix3d::Identity() * kAnchorStd * kAnchorStd);
  Eigen::Vector3d true_map_offset = kTrueMapOffset;
  bool anchored = anchor == Anchor::kPrior;
  std::deque<MapFixSample> in_flight;
  double next_fix = 30.0;
  std::size_t offset_index = 0;
  double sq = 0.0, gps_sq = 0.0, nees = 0.0, offset_sq = 0.0;
  int n = 0, gps_n = 0, offset_n = 0;
  for (const test::Event& e : sc.events) {
    test::feed(filter, e);
    if (e.sensor == Sensor::kGps) {
      const test::Truth s = sc.truth(e.stamp);
      const Eigen::Vector3d d = e.gps.antenna_position_ned -
                                s.r_ned_frd * filter->frontend().gps_lever_arm_frd - s.position_ned;
      if (e.stamp >= kEvalFrom) {
        gps_sq += d.head<2>().squaredNorm();
        ++gps_n;
      }
    }
    if (e.sensor != Sensor::kImu || !filter->initialized()) continue;
    const NavState est = filter->state();
    o.positions.push_back(est.position_ned);
    const test::Truth s = sc.truth(est.stamp);
    if (anchor == Anchor::kOwnEstimateAt60s && !anchored && est.stamp >= 60.0) {
      EXPECT_TRUE(filter->anchorMapToCurrentEstimate());
      true_map_offset = est.position_ned - s.position_ned;
      anchored = true;
      next_fix = std::max(next_fix, 61.0);
    }
    if (feed_fixes && anchored && est.stamp >= next_fix) {
      MapFixSample fix;
      fix.stamp = est.stamp;
      fix.position_ned =
          s.position_ned + true_map_offset + Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
      fix.covariance_ned = Eigen::Matrix3d::Identity() * 0.01;
      in_flight.push_back(fix);
      next_fix += kFixPeriod;
    }
    while (!in_flight.empty() && in_flight.front().stamp + delay_s <= est.stamp + 1e-9) {
      filter->addMapFix(in_flight.front());
      in_flight.pop_front();
    }
    if (est.stamp < kEvalFrom) continue;
    const Eigen::Vector2d dp = (est.position_ned - s.position_ned).head<2>();
    sq += dp.squaredNorm();
    nees += dp.dot(est.pose_covariance.topLeftCorner<2, 2>().inverse() * dp);
    ++n;
    while (offset_index + 1 < offsets.size() && offsets[offset_index + 1].first <= est.stamp)
      ++offset_index;
    offset_sq += (est.gps_offset_ned - offsets[offset_index].second).head<2>().squaredNorm();
    ++offset_n;
  }
  o.horizontal_rms_m = std::sqrt(sq / std::max(1, n));
  o.gps_horizontal_rms_m = std::sqrt(gps_sq / std::max(1, gps_n));
  o.horizontal_nees = nees / std::max(1, n);
  o.offset_rms_m = std::sqrt(offset_sq / std::max(1, offset_n));
  const NavState last = filter->state();
  o.map_offset = last.map_offset_ned - true_map_offset;
  o.map_offset_std = last.map_offset_variance_ned.cwiseSqrt();
  o.map_counters = filter->counters(Sensor::kMapFix);
  return o;
}

template <class Filter, class Params>
void checkAnchoredMap(const char* name, const Params& base) {
  std::vector<std::pair<double, Eigen::Vector3d>> offsets;
  const test::Scenario sc = offsetScenario(&offsets);
  Params params = base;
  params.frontend.gps_lever_arm_frd = test::SensorSimulator().lever_frd;
  params.map_fix.map_offset_random_walk_m_per_sqrt_s = 0.0;  // the simulated map is rigid
  Filter own(params), on_time(params), late(params);
  const Outcome without = run(&own, sc, offsets, false, 0.0, Anchor::kPrior);
  const Outcome with = run(&on_time, sc, offsets, true, 0.0, Anchor::kPrior);
  const Outcome delayed = run(&late, sc, offsets, true, 2.0, Anchor::kPrior);
  std::printf(
      "[%s] horizontal RMS: GPS %.2f m, own %.2f m, map fixes %.2f m (2 s late %.2f m); NEES %.2f "
      "/ %.2f; GPS-offset RMS %.2f -> %.2f m; map offset error (%.2f, %.2f, %.2f) m, std (%.2f, "
      "%.2f, %.2f) m; fixes accepted %llu, gated %llu\n",
      name, with.gps_horizontal_rms_m, without.horizontal_rms_m, with.horizontal_rms_m,
      delayed.horizontal_rms_m, with.horizontal_nees, delayed.horizontal_nees, without.offset_rms_m,
      with.offset_rms_m, with.map_offset.x(), with.map_offset.y(), with.map_offset.z(),
      with.map_offset_std.x(), with.map_offset_std.y(), with.map_offset_std.z(),
      static_cast<unsigned long long>(with.map_counters.accepted),
      static_cast<unsigned long long>(with.map_counters.rejected_gate));
  EXPECT_EQ(without.map_counters.accepted, 0u);
  EXPECT_GE(with.map_counters.accepted, 85u);  // (300 - 30) / 3 fixes, none gated
  EXPECT_EQ(with.map_counters.rejected_gate, 0u);
  EXPECT_GE(delayed.map_counters.accepted, 85u);
  // The map (anchored to 0.3 m) against a 1.5 m GPS offset: the position is as good as the
  // anchor, far better than the filter's own and the GPS.
  EXPECT_LT(with.horizontal_rms_m, 0.5 * without.horizontal_rms_m);
  EXPECT_LT(with.horizontal_rms_m, 0.5 * with.gps_horizontal_rms_m);
  EXPECT_LT(with.offset_rms_m, 0.5 * without.offset_rms_m);
  EXPECT_LT(delayed.horizontal_rms_m, 1.2 * with.horizontal_rms_m + 0.02);
  for (const Outcome* o : {&with, &delayed}) {
    EXPECT_LT(o->horizontal_nees, 4.0);  // 2 dof: consistent (the anchor's error is stated)
    for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(o->map_offset(i)), 2.0 * o->map_offset_std(i));
  }
}

TEST(MapFixes, Mb3dAgainstAnAnchoredMapEstimatesTheGpsOffset) {
  checkAnchoredMap<Mb3dFilter>("mb3d", Mb3dParams());
}

TEST(MapFixes, MbcfAgainstAnAnchoredMapEstimatesTheGpsOffset) {
  checkAnchoredMap<MbcfFilter>("mbcf", MbcfParams());
}

template <class Filter, class Params>
void checkOwnMap(const char* name, const Params& base) {
  std::vector<std::pair<double, Eigen::Vector3d>> offsets;
  const test::Scenario sc = offsetScenario(&offsets);
  Params params = base;
  params.frontend.gps_lever_arm_frd = test::SensorSimulator().lever_frd;
  Filter f(params);
  const Outcome o = run(&f, sc, offsets, true, 2.0, Anchor::kOwnEstimateAt60s);
  std::printf(
      "[%s, own map from 60 s] horizontal RMS %.2f m (GPS %.2f m), NEES %.2f; map offset "
      "error (%.2f, %.2f) m, std (%.2f, %.2f) m\n",
      name, o.horizontal_rms_m, o.gps_horizontal_rms_m, o.horizontal_nees, o.map_offset.x(),
      o.map_offset.y(), o.map_offset_std.x(), o.map_offset_std.y());
  EXPECT_GE(o.map_counters.accepted, 70u);
  EXPECT_LT(o.horizontal_nees, 4.0);
  for (int i = 0; i < 2; ++i) EXPECT_LT(std::abs(o.map_offset(i)), 2.0 * o.map_offset_std(i));
}

TEST(MapFixes, Mb3dStaysConsistentOnAMapStartedFromItsOwnEstimate) {
  checkOwnMap<Mb3dFilter>("mb3d", Mb3dParams());
}

TEST(MapFixes, MbcfStaysConsistentOnAMapStartedFromItsOwnEstimate) {
  checkOwnMap<MbcfFilter>("mbcf", MbcfParams());
}

template <class Filter, class Params>
void checkDisabled(Params params) {
  std::vector<std::pair<double, Eigen::Vector3d>> offsets;
  const test::Scenario sc = offsetScenario(&offsets);
  params.frontend.gps_lever_arm_frd = test::SensorSimulator().lever_frd;
  params.map_fix.enabled = false;
  Filter fed(params), own(params);
  const Outcome with = run(&fed, sc, offsets, true, 0.0, Anchor::kPrior);
  const Outcome without = run(&own, sc, offsets, false, 0.0, Anchor::kNone);
  EXPECT_FALSE(fed.fusesMapFixes());
  EXPECT_EQ(with.map_counters.accepted, 0u);
  EXPECT_GE(with.map_counters.rejected_invalid, 85u);
  ASSERT_EQ(with.positions.size(), without.positions.size());
  for (std::size_t i = 0; i < with.positions.size(); ++i)
    ASSERT_EQ(with.positions[i], without.positions[i]) << "sample " << i;
}

TEST(MapFixes, DisabledTheFiltersAreExactlyTheirOwn) {
  checkDisabled<Mb3dFilter>(Mb3dParams());
  checkDisabled<MbcfFilter>(MbcfParams());
}

TEST(MapFixes, BadFixesAreRefusedAndCounted) {
  std::vector<std::pair<double, Eigen::Vector3d>> offsets;
  const test::Scenario sc = offsetScenario(&offsets);
  Mb3dParams params;
  params.frontend.gps_lever_arm_frd = test::SensorSimulator().lever_frd;
  Mb3dFilter f(params);
  MapFixSample early;
  early.stamp = 0.5;
  EXPECT_FALSE(f.addMapFix(early));  // no timeline yet
  for (const test::Event& e : sc.events) {
    if (e.stamp > 50.0) break;
    test::feed(&f, e);
  }
  ASSERT_TRUE(f.initialized());
  const double now = f.releasedUntil();
  MapFixSample fix;
  fix.position_ned = f.state().position_ned;
  fix.covariance_ned = Eigen::Matrix3d::Identity() * 0.01;
  fix.stamp = now - 1.0;
  f.addMapFix(fix);  // before any anchor: refused by the filter
  EXPECT_EQ(f.counters(Sensor::kMapFix).rejected_invalid, 1u);
  f.setMapOffsetPrior(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity() * 0.09);
  fix.stamp = now - 0.9;
  EXPECT_TRUE(f.addMapFix(fix));
  EXPECT_EQ(f.counters(Sensor::kMapFix).accepted, 1u);
  MapFixSample duplicate = fix;
  EXPECT_FALSE(f.addMapFix(duplicate));
  MapFixSample older = fix;  // older than the last fused one: it would be fused out of order
  older.stamp = now - 0.95;
  EXPECT_FALSE(f.addMapFix(older));
  MapFixSample nan = fix;
  nan.stamp = now - 0.5;
  nan.position_ned.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(f.addMapFix(nan));
  MapFixSample not_spd = fix;
  not_spd.stamp = now - 0.4;
  not_spd.covariance_ned(0, 0) = -1.0;
  EXPECT_FALSE(f.addMapFix(not_spd));
  MapFixSample stale = fix;
  stale.stamp = now - params.map_fix.max_delay_s - 0.5;
  EXPECT_FALSE(f.addMapFix(stale));
  MapFixSample future = fix;
  future.stamp = now + 100.0;
  EXPECT_FALSE(f.addMapFix(future));
  const SensorCounters& c = f.counters(Sensor::kMapFix);
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(c.rejected_invalid, 3u);       // unanchored, NaN, not positive definite
  EXPECT_EQ(c.rejected_out_of_order, 5u);  // before the timeline, duplicate, older, stale, future
  EXPECT_TRUE(f.state().position_ned.allFinite());

  IcFilter ic{IcParams()};
  EXPECT_FALSE(ic.fusesMapFixes());
  EXPECT_FALSE(ic.addMapFix(fix));
  EXPECT_EQ(ic.counters(Sensor::kMapFix).rejected_invalid, 1u);
}

}  // namespace
}  // namespace asv_estimation
