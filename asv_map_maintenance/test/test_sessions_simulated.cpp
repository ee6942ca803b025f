// Two simulated sessions months apart (October, then April) along the shore past the boathouse,
// the moored boat and the willow. Each mission is written by asv_simulation's simulate_mission,
// assembled into sweeps by asv_laser_assembler's assemble_bag (ground-truth poses), and run
// through MapMaintainer: session 1 builds the map, which is saved; session 2 reloads it and
// registers its sweeps against it. Truth: the simulator's own scene (ShoreScene primitives by
// material name), so nothing here can drift from the simulator.
//   - boathouse points (static in both sessions) end static: >= 90 %, dynamic <= 1 %
//   - session-1 map points on the October boat (it swung away by April): >= 98 % of those decided
//     dynamic, <= 1 % static, <= a third unknown (with the assembler's rays without return,
//     /laser/sweep_no_return, as seen-through evidence)
//   - the willow's foliage (bare in October, leafy in April) is an appeared change cluster, and so
//     is the boat where it lies in April.
#include "asv_map_maintenance/change_report.h"
#include "asv_map_maintenance/map_io.h"
#include "asv_map_maintenance/map_maintainer.h"
#include "asv_map_maintenance/ros/cloud_conversion.h"

#include <asv_common/strict_config.h>
#include <asv_simulation/shore_scene.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/PointCloud2.h>
#include <stdlib.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

using namespace asv_map_maintenance;

namespace {

constexpr double kSurfaceTolerance_m = 0.15;  // map points this close to a primitive belong to it
const char* const kOctoberEpoch = "2013-10-10T10:00:00Z";
const char* const kAprilEpoch = "2014-04-16T10:00:00Z";

const asv_simulation::ShoreScene::Box& boxOfMaterial(const asv_simulation::ShoreScene& scene,
                                                     const std::string& material) {
  const int id = scene.materialIndex(material);
  for (const auto& b : scene.boxes())
    if (b.material == id) return b;
  throw std::runtime_error("scene has no box of material " + material);
}

const asv_simulation::ShoreScene::Sphere& sphereOfMaterial(const asv_simulation::ShoreScene& scene,
                                                           const std::string& material) {
  const int id = scene.materialIndex(material);
  for (const auto& s : scene.spheres())
    if (s.material == id) return s;
  throw std::runtime_error("scene has no sphere of material " + material);
}

// Point within `tol` of the oriented box (inside it or near its faces).
bool nearBox(const asv_simulation::ShoreScene::Box& b, const Eigen::Vector3f& p, double tol) {
  const Eigen::Vector3d d = p.cast<double>() - b.center;
  const double c = std::cos(b.yaw_rad), s = std::sin(b.yaw_rad);
  const Eigen::Vector3d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
  return (local.cwiseAbs() - b.half_size).maxCoeff() <= tol;
}

int run(const std::string& command) {
  std::printf("[sessions] $ %s\n", command.c_str());
  std::fflush(stdout);
  return std::system(command.c_str());
}

// calm_day with the laser on and one track past the three objects, placed from the scene: on the
// water kShoreOffset_m south of the waterline, from before the boathouse to past the willow.
std::string writeScenario(const std::string& dir, const asv_simulation::ShoreScene& scene,
                          double* duration_s) {
  YAML::Node root = YAML::LoadFile(std::string(ASV_SIM_SCENARIO_DIR) + "/calm_day.yaml");
  const auto& boathouse = boxOfMaterial(scene, "boathouse");
  const auto& willow = sphereOfMaterial(scene, "willow");
  const double track_y = scene.shore().waterline_north_m - 14.0;  // [m] within the 30 m range
  const double x_start = boathouse.center.x() - 12.0;
  const double x_end = willow.center.x() + 10.0;
  const double speed = 1.5;  // [m/s]
  root["laser"]["enabled"] = true;
  root["vessel"]["initial_position"] = std::vector<double>{x_start, track_y};
  root["vessel"]["initial_yaw"] = 0.0;
  YAML::Node mission;
  mission["pass"]["type"] = "track";
  mission["pass"]["speed"] = speed;
  mission["pass"]["waypoints"] =
      std::vector<double>{x_start + 10.0, track_y, x_end, track_y, x_end + 20.0, track_y};
  root["mission"] = mission;
  *duration_s = (x_end - x_start) / speed + 4.0;  // acceleration at the start
  const std::string path = dir + "/scenario.yaml";
  std::ofstream(path) << root;
  return path;
}

struct Session {
  std::vector<Sweep> sweeps;
  std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>> truth;  // at stamps
};

Eigen::Isometry3d poseOf(const nav_msgs::Odometry& o) {
  const auto& p = o.pose.pose;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() =
      Eigen::Quaterniond(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z)
          .normalized()
          .toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

// Simulates, assembles and reads one session. Empty on failure (the test asserts).
Session simulateSession(const std::string& dir, const std::string& scenario, double duration_s,
                        const std::string& label, const std::string& epoch, int seed) {
  Session s;
  const std::string mission_bag = dir + "/" + label + ".bag";
  const std::string sweep_bag = dir + "/" + label + "_sweeps.bag";
  char duration[32];
  std::snprintf(duration, sizeof(duration), "%.1f", duration_s);
  if (run(std::string(SIMULATE_MISSION_EXE) + " --scenario " + scenario + " --output " +
          mission_bag + " --session " + label + " --start-epoch " + epoch + " --seed " +
          std::to_string(seed) + " --duration " + duration) != 0)
    return s;
  if (run(std::string(ASSEMBLE_BAG_EXE) + " --bag " + mission_bag + " --config " +
          ASV_ASSEMBLER_CONFIG + " --pose odom:/ground_truth/odometry --out-bag " + sweep_bag) != 0)
    return s;
  std::map<double, Eigen::Isometry3d, std::less<double>,
           Eigen::aligned_allocator<std::pair<const double, Eigen::Isometry3d>>>
      truth;
  {
    rosbag::Bag bag(mission_bag);
    rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{"/ground_truth/odometry"}));
    for (const auto& m : view) {
      const auto o = m.instantiate<nav_msgs::Odometry>();
      if (o) truth[o->header.stamp.toSec()] = poseOf(*o);
    }
  }
  rosbag::Bag bag(sweep_bag);
  std::map<double, sensor_msgs::PointCloud2ConstPtr> no_return;  // by stamp
  for (const auto& m :
       rosbag::View(bag, rosbag::TopicQuery(std::vector<std::string>{"/laser/sweep_no_return"}))) {
    const auto cloud = m.instantiate<sensor_msgs::PointCloud2>();
    if (cloud) no_return[cloud->header.stamp.toSec()] = cloud;
  }
  rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{"/laser/sweep"}));
  for (const auto& m : view) {
    const auto cloud = m.instantiate<sensor_msgs::PointCloud2>();
    if (!cloud || truth.empty()) continue;
    Sweep sweep;
    std::string error;
    if (!sweepFromCloud(*cloud, &sweep, &error)) {
      ADD_FAILURE() << "malformed sweep from assemble_bag: " << error;
      continue;
    }
    const auto rays = no_return.find(sweep.stamp_s);
    if (rays == no_return.end()) {
      ADD_FAILURE() << "assemble_bag wrote no /laser/sweep_no_return for the sweep at "
                    << sweep.stamp_s;
    } else if (!addNoReturnFromCloud(*rays->second, &sweep, &error)) {
      ADD_FAILURE() << "malformed no-return cloud from assemble_bag: " << error;
    }
    auto it = truth.lower_bound(sweep.stamp_s);  // ground truth at 100 Hz: nearest sample
    if (it == truth.end()) --it;
    s.truth.push_back(it->second);
    s.sweeps.push_back(std::move(sweep));
  }
  return s;
}

}  // namespace

TEST(SimulatedSessions, OctoberThenAprilBoathouseStaticBoatDynamicWillowAppeared) {
  char dir_template[] = "/tmp/asv_map_sessions_XXXXXX";
  ASSERT_NE(mkdtemp(dir_template), nullptr);
  const std::string dir = dir_template;
  const asv_simulation::ShoreScene october("october"), april("april");
  double duration_s = 0.0;
  const std::string scenario = writeScenario(dir, october, &duration_s);

  auto config = asv_common::StrictConfig::fromFile(std::string(ASV_PACKAGE_DIR) +
                                                   "/config/map_maintenance.yaml");
  const MapMaintenanceParams params = readParams(&config);
  readNodeParams(&config);
  config.finish();

  // Session 1 (October): mapping from an empty map, then saved.
  const Session s1 = simulateSession(dir, scenario, duration_s, "october", kOctoberEpoch, 1);
  ASSERT_GT(s1.sweeps.size(), 10u) << "simulate_mission / assemble_bag produced too few sweeps";
  const std::string map_path = dir + "/october_map.pcd";
  {
    MapMaintainer mm(params);
    std::size_t accepted = 0;
    for (std::size_t k = 0; k < s1.sweeps.size(); ++k) {
      const SweepOutcome out = mm.processSweep(s1.sweeps[k], s1.truth[k]);
      ASSERT_TRUE(out.processed) << out.error;
      accepted += out.registration.accepted ? 1 : 0;
    }
    std::printf("[sessions] october: %zu sweeps, %zu registrations accepted, map %zu points\n",
                s1.sweeps.size(), accepted, mm.map().size());
    mm.saveMap(map_path);
  }

  // Session 2 (April): the reloaded October map, every sweep registered against it.
  const Session s2 = simulateSession(dir, scenario, duration_s, "april", kAprilEpoch, 2);
  ASSERT_GT(s2.sweeps.size(), 10u) << "simulate_mission / assemble_bag produced too few sweeps";
  MapMaintainer mm(params);
  mm.loadMap(map_path);
  const std::unique_ptr<PointMap> before = loadMap(map_path, params.map, params.map_filters);
  std::size_t accepted = 0;
  double max_err_m = 0.0, sum_err_m = 0.0;
  for (std::size_t k = 0; k < s2.sweeps.size(); ++k) {
    const SweepOutcome out = mm.processSweep(s2.sweeps[k], s2.truth[k]);
    ASSERT_TRUE(out.processed) << out.error;
    if (!out.registration.accepted) continue;
    ++accepted;
    // Assembled with the truth: a registration against last season's map must stay on it.
    const double err_m = (out.corrected_pose.translation() - s2.truth[k].translation()).norm();
    max_err_m = std::max(max_err_m, err_m);
    sum_err_m += err_m;
  }
  std::printf(
      "[sessions] april: %zu sweeps, %zu registered against the october map, pose "
      "error mean %.3f m max %.3f m, map %zu points\n",
      s2.sweeps.size(), accepted, accepted ? sum_err_m / accepted : 0.0, max_err_m,
      mm.map().size());
  EXPECT_EQ(mm.map().metadata().sessions_seen, 2u);
  EXPECT_GE(accepted, s2.sweeps.size() * 8 / 10);
  // Degeneracy-aware ICP keeps the prior (here the truth) along unconstrained directions; along
  // weakly constrained ones (the 12 deg bank seen from 15-20 m, 3 cm map noise) single sweeps
  // move by up to ~0.1 m (measured mean 0.04 m, max 0.11 m; 0.08 m before, when the weak
  // directions slid freely and half of October's sweeps were rejected).
  EXPECT_LT(max_err_m, 0.15);

  const PointMap& map = mm.map();
  const auto& pos = map.positions();
  const auto& first_seen = map.firstSeen();
  const double april_start_s = s2.sweeps.front().stamp_s - 1.0;

  // Boathouse: identical in both sessions, in both scenes.
  const auto& boathouse = boxOfMaterial(october, "boathouse");
  ASSERT_TRUE(boathouse.center.isApprox(boxOfMaterial(april, "boathouse").center));
  std::size_t house = 0, house_static = 0, house_dynamic = 0;
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (!nearBox(boathouse, pos[i], kSurfaceTolerance_m)) continue;
    ++house;
    house_static += map.state(i) == PointState::kStatic ? 1 : 0;
    house_dynamic += map.state(i) == PointState::kDynamic ? 1 : 0;
  }
  const double house_ratio = house ? static_cast<double>(house_static) / house : 0.0;
  std::printf("[sessions] boathouse: %zu map points, %zu static (%.1f %%), %zu dynamic\n", house,
              house_static, 100.0 * house_ratio, house_dynamic);
  EXPECT_GT(house, 200u);
  EXPECT_GE(house_ratio, 0.90);
  EXPECT_LE(house_dynamic, house / 100);  // unchanged structure is never change

  // Moored boat: session-1 points where it lay in October (and not where it lies in April).
  // The rule needs a return behind a map point to call it dynamic; the water returns nothing, so
  // hull points whose every April line of sight runs on into the water (the waterline band) can
  // not be decided by any sweep. The simulator's own ray caster (April scene, April sensor
  // origins) tells which points had a surface behind them within the laser's range.
  const auto& boat_october = boxOfMaterial(october, "moored_boat");
  const auto& boat_april = boxOfMaterial(april, "moored_boat");
  asv_simulation::Rng rng(7, 0);
  // Returns beyond the assembler's scan.range_max [m] are dropped.
  const double laser_range_m =
      YAML::LoadFile(ASV_ASSEMBLER_CONFIG)["scan"]["range_max"].as<double>();
  const auto seenThrough = [&](const Eigen::Vector3f& q) {
    for (const Sweep& sw : s2.sweeps) {
      const Eigen::Vector3d o = sw.origins[sw.origins.size() / 2].cast<double>();
      const Eigen::Vector3d ray = q.cast<double>() - o;
      const double range_m = ray.norm();
      if (range_m > laser_range_m) continue;
      const asv_simulation::RayHit hit = april.cast(o, ray / range_m, laser_range_m, &rng);
      if (hit.hit && !hit.water && hit.range_m > range_m + 0.1) return true;
    }
    return false;
  };
  std::size_t boat = 0, boat_dynamic = 0, boat_static = 0, boat_seen = 0, boat_seen_dynamic = 0;
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (first_seen[i] >= april_start_s) continue;
    if (!nearBox(boat_october, pos[i], kSurfaceTolerance_m)) continue;
    if (nearBox(boat_april, pos[i], kSurfaceTolerance_m)) continue;
    const bool dynamic = map.state(i) == PointState::kDynamic;
    ++boat;
    boat_dynamic += dynamic ? 1 : 0;
    boat_static += map.state(i) == PointState::kStatic ? 1 : 0;
    if (!seenThrough(pos[i])) continue;
    ++boat_seen;
    boat_seen_dynamic += dynamic ? 1 : 0;
  }
  const std::size_t boat_unknown = boat - boat_static - boat_dynamic;
  const std::size_t boat_decided = boat_static + boat_dynamic;
  const double boat_ratio = boat_decided ? static_cast<double>(boat_dynamic) / boat_decided : 0.0;
  const double boat_seen_ratio =
      boat_seen ? static_cast<double>(boat_seen_dynamic) / boat_seen : 0.0;
  std::printf(
      "[sessions] october boat: %zu session-1 map points: %zu dynamic, %zu static, %zu unknown; "
      "%.1f %% of those decided dynamic; %zu with a surface behind them in April, %zu of them "
      "dynamic (%.1f %%)\n",
      boat, boat_dynamic, boat_static, boat_unknown, 100.0 * boat_ratio, boat_seen,
      boat_seen_dynamic, 100.0 * boat_seen_ratio);
  EXPECT_GT(boat_seen, 150u);
  // The persistence rule (dynamic.rule) wants about four clear misses of a point before calling
  // it gone; this April pass is 55 s and sees the top of the hull only at grazing angles (w_v
  // ~0.05 a sweep), so a third of those points stay unknown rather than dynamic.
  EXPECT_GE(boat_seen_ratio, 0.6);
  // The figure, over the points the map has decided: the waterline band has only water
  // behind it, which returns nothing, and is seen through by the beams without return
  // (dynamic.use_no_return_rays); with the reference rule alone it kept the prior. Points seen
  // through only at grazing angles stay unknown (between the thresholds): never called change,
  // never called static, and counted.
  EXPECT_GE(boat_ratio, 0.98);
  EXPECT_LE(boat_static, boat / 100);  // a boat that left is not "still there"
  EXPECT_LE(boat_unknown, boat / 3);

  // Willow: its April foliage appears in the change report.
  const ChangeReport report =
      compareSessions(*before, map, params.map.change_voxel_m,
                      static_cast<std::size_t>(params.map.change_min_points));
  const auto& willow = sphereOfMaterial(october, "willow");
  std::size_t willow_clusters = 0, willow_points = 0;
  for (const ChangeCluster& c : report.appeared) {
    const bool at_willow = (c.centroid_m - willow.center).norm() <= willow.radius_m + 1.0;
    std::printf("[sessions] appeared cluster: %zu points at (%.1f %.1f %.1f)%s\n", c.points,
                c.centroid_m.x(), c.centroid_m.y(), c.centroid_m.z(),
                at_willow ? " <- willow" : "");
    if (at_willow) {
      ++willow_clusters;
      willow_points += c.points;
    }
  }
  for (const ChangeCluster& c : report.vanished) {
    std::printf("[sessions] vanished cluster: %zu points at (%.1f %.1f %.1f)\n", c.points,
                c.centroid_m.x(), c.centroid_m.y(), c.centroid_m.z());
  }
  std::printf(
      "[sessions] change report: %zu appeared, %zu vanished; %zu appeared at the willow "
      "(%zu points)\n",
      report.appeared.size(), report.vanished.size(), willow_clusters, willow_points);
  EXPECT_GE(willow_clusters, 1u);
  // The boat where it lies in April is new static structure too.
  const bool april_boat_appeared =
      std::any_of(report.appeared.begin(), report.appeared.end(), [&](const ChangeCluster& c) {
        return (c.centroid_m - boat_april.center).norm() < boat_april.half_size.norm();
      });
  std::printf("[sessions] april boat in the change report: %s\n",
              april_boat_appeared ? "appeared" : "missing");
  EXPECT_TRUE(april_boat_appeared);

  // Bags are large: keep /tmp clean when the test passed.
  if (!::testing::Test::HasFailure()) run("rm -rf " + dir);
}
