// Registration keeps the map consistent while GPS has metre-level offsets (issue 6): a short windy
// pass along the boathouse, simulated by asv_simulation's simulate_mission, is run through
// process_bag (MBCF poses assemble the laser and prior the ICP). Two maps of the same sweeps:
//   - registered: process_bag's map.pcd (every sweep registered against the map),
//   - estimator only: the sweeps of output.bag merged as assembled, at the estimator's poses,
//     with the same density rule (PointMap::addPoints), i.e. registration disabled.
// Truth: the simulator's ShoreScene (the boathouse box) and /ground_truth/odometry.
//   - boathouse walls: plane-fit RMS of the registered map at least 2x below the estimator map's;
//   - relative pose error over 10 s windows (Eq. 6 style: error of the displacement between two
//     sweeps 10 s apart against the truth's) of the registered poses (/icp_odom) below the
//     estimator's at the same stamps.
#include <asv_common/strict_config.h>
#include <asv_simulation/shore_scene.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/package.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/PointCloud2.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "asv_evaluation/ros/conversions.h"
#include "asv_evaluation/trajectory.h"
#include "asv_map_maintenance/map_io.h"
#include "asv_map_maintenance/params.h"
#include "asv_map_maintenance/point_map.h"
#include "asv_map_maintenance/ros/cloud_conversion.h"

namespace ae = asv_evaluation;
namespace mm = asv_map_maintenance;

namespace {

const std::string kWork = ::testing::TempDir() + "asv_registration_consistency";
constexpr double kWallMargin_m = 1.5;       // [m] points this close to a wall plane are fitted
constexpr double kEdgeInset_m = 0.5;        // [m] corners and roof edges are left out
constexpr double kWindow_s = 10.0;          // [s] relative pose error window
constexpr double kWindowTolerance_s = 0.6;  // [s] sweeps are ~2 s apart

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int run(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

const asv_simulation::ShoreScene::Box& boathouse(const asv_simulation::ShoreScene& scene) {
  const int id = scene.materialIndex("boathouse");
  for (const auto& b : scene.boxes())
    if (b.material == id) return b;
  throw std::runtime_error("scene has no boathouse");
}

// The default windy scenario, shortened to one pass 14 m off the waterline from 60 m before the
// boathouse (the estimators settle over the first tens of seconds) to 35 m past it; its GPS keeps
// the metre-level offsets, white noise and steps.
std::string writeScenario(const asv_simulation::ShoreScene& scene, double* duration_s) {
  YAML::Node root = YAML::LoadFile(ros::package::getPath("asv_simulation") +
                                   "/config/scenarios/windy_waves.yaml");
  const auto& house = boathouse(scene);
  const double track_y = scene.shore().waterline_north_m - 14.0;
  const double x_start = house.center.x() - 60.0, x_end = house.center.x() + 35.0;
  const double speed = 1.0;  // [m/s]
  root["vessel"]["initial_position"] = std::vector<double>{x_start, track_y};
  root["vessel"]["initial_yaw"] = 0.0;
  YAML::Node mission;
  mission["pass"]["type"] = "track";
  mission["pass"]["speed"] = speed;
  mission["pass"]["waypoints"] =
      std::vector<double>{x_start + 10.0, track_y, x_end, track_y, x_end + 20.0, track_y};
  root["mission"] = mission;
  *duration_s = (x_end - x_start) / speed + 5.0;  // acceleration at the start
  const std::string path = kWork + "/scenario.yaml";
  std::ofstream(path) << root;
  return path;
}

struct Pose {
  double t;
  Eigen::Vector3d position;
};

// Wall faces of the boathouse that the laser sees from the water: the south face and the two
// gable ends, each as (point on the face, outward normal, in-plane extent).
struct Face {
  std::string name;
  Eigen::Vector3d center, normal, along;
  double half_along;
};

std::vector<Face> visibleFaces(const asv_simulation::ShoreScene::Box& b) {
  const Eigen::Vector3d ex(std::cos(b.yaw_rad), std::sin(b.yaw_rad), 0.0);
  const Eigen::Vector3d ey(-ex.y(), ex.x(), 0.0);
  const Eigen::Vector3d c = b.center;
  return {{"south", c - ey * b.half_size.y(), -ey, ex, b.half_size.x()},
          {"west", c - ex * b.half_size.x(), -ex, ey, b.half_size.y()},
          {"east", c + ex * b.half_size.x(), ex, ey, b.half_size.y()}};
}

struct WallFit {
  std::size_t points = 0;
  double rms_m = 0.0;  // [m] distance RMS to the least-squares plane
};

// Points of `cloud` (already moved into the truth frame) near the face, plane by PCA.
WallFit fitWall(const std::vector<Eigen::Vector3f>& cloud, const Face& f,
                const asv_simulation::ShoreScene::Box& b,
                const asv_simulation::ShoreScene::SlopedShore& shore) {
  std::vector<Eigen::Vector3d> sel;
  const double z_lo = b.center.z() - b.half_size.z() + kEdgeInset_m;
  const double z_hi = b.center.z() + b.half_size.z() - kEdgeInset_m;
  for (const auto& pf : cloud) {
    const Eigen::Vector3d p = pf.cast<double>();
    const Eigen::Vector3d d = p - f.center;
    if (std::fabs(d.dot(f.normal)) > kWallMargin_m) continue;
    if (std::fabs(d.dot(f.along)) > f.half_along - kEdgeInset_m) continue;
    // Above the sloped bank beside the gable ends, not on it.
    const double ground_z =
        std::max(0.0, (p.y() - shore.waterline_north_m) * std::tan(shore.slope_rad));
    if (p.z() < std::max(z_lo, ground_z + kEdgeInset_m) || p.z() > z_hi) continue;
    sel.push_back(p);
  }
  WallFit fit;
  fit.points = sel.size();
  if (sel.size() < 10) return fit;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : sel) mean += p;
  mean /= static_cast<double>(sel.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : sel) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov / static_cast<double>(sel.size()));
  fit.rms_m = std::sqrt(std::max(0.0, eig.eigenvalues()(0)));
  return fit;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}
double rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return v.empty() ? std::nan("") : std::sqrt(s / static_cast<double>(v.size()));
}

class RegistrationConsistency : public ::testing::Test {
 protected:
  static void SetUpTestCase() {
    ASSERT_EQ(run("rm -rf " + kWork + " && mkdir -p " + kWork), 0);
    const asv_simulation::ShoreScene scene("october");
    double duration_s = 0.0;
    const std::string scenario = writeScenario(scene, &duration_s);
    char duration[32];
    std::snprintf(duration, sizeof(duration), "%.1f", duration_s);
    ASSERT_EQ(
        run("rosrun asv_simulation simulate_mission --scenario " + scenario + " --duration " +
            duration + " --seed 5 --output " + kWork + "/mission.bag > " + kWork + "/sim.txt 2>&1"),
        0)
        << readFile(kWork + "/sim.txt");
    const std::string config = ros::package::getPath("launch_files") + "/config/headless.yaml";
    ASSERT_EQ(
        run(std::string(PROCESS_BAG_EXECUTABLE) + " --quiet --config " + config + " --input " +
            kWork + "/mission.bag --output " + kWork + "/out > " + kWork + "/process.txt 2>&1"),
        0)
        << readFile(kWork + "/process.txt");
  }
};

TEST_F(RegistrationConsistency, RegisteredMapWallsTighterAndRelativePoseErrorLower) {
  const std::string summary = readFile(kWork + "/out/summary.md");
  const std::size_t map_section = summary.find("## Map");
  ASSERT_NE(map_section, std::string::npos) << summary;
  std::printf("%s\n", summary.substr(map_section).c_str());

  auto config = asv_common::StrictConfig::fromFile(ros::package::getPath("asv_map_maintenance") +
                                                   "/config/map_maintenance.yaml");
  const mm::MapMaintenanceParams params = mm::readParams(&config);
  mm::readNodeParams(&config);
  config.finish();

  // ---- What process_bag wrote: sweeps (MBCF poses), MBCF, registered poses, truth.
  ae::Trajectory estimator("mbcf"), truth("truth");
  std::vector<Pose> registered;
  mm::PointMap estimator_map(params.map, params.map_filters);
  std::vector<double> sweep_stamps;
  {
    rosbag::Bag bag(kWork + "/out/output.bag");
    rosbag::View view(
        bag, rosbag::TopicQuery(std::vector<std::string>{"/mbcf/odometry", "/ground_truth/odometry",
                                                         "/icp_odom", "/laser/sweep"}));
    for (const rosbag::MessageInstance& m : view) {
      if (m.getTopic() == "/laser/sweep") {
        const auto cloud = m.instantiate<sensor_msgs::PointCloud2>();
        mm::Sweep sweep;
        std::string error;
        ASSERT_TRUE(cloud && mm::sweepFromCloud(*cloud, &sweep, &error)) << error;
        mm::sanitizeSweep(&sweep, params.reading_filters.min_range_m,
                          params.reading_filters.max_range_m);
        estimator_map.addPoints(sweep.points, sweep.stamp_s, params.dynamic.prior_dynamic);
        estimator_map.rebuildIndexIfStale();
        sweep_stamps.push_back(sweep.stamp_s);
        continue;
      }
      const auto odom = m.instantiate<nav_msgs::Odometry>();
      ASSERT_TRUE(odom);
      const ae::TrajectorySample s = ae::trajectorySampleFromOdometry(*odom);
      if (m.getTopic() == "/mbcf/odometry") estimator.append(s);
      if (m.getTopic() == "/ground_truth/odometry") truth.append(s);
      if (m.getTopic() == "/icp_odom") registered.push_back(Pose{s.t, s.position});
    }
  }
  ASSERT_GT(sweep_stamps.size(), 25u) << "a 75 s pass at ~2 s per half-sweep";
  // The first ~30 s are assembled while the estimators settle (sweeps distorted by decimetres:
  // rightly rejected); along the boathouse the sweeps register.
  ASSERT_GE(registered.size(), 8u) << "too few registrations for 10 s windows";
  const std::unique_ptr<mm::PointMap> registered_map =
      mm::loadMap(kWork + "/out/map.pcd", params.map, params.map_filters);

  // ---- Each map's frame against the truth: the median offset truth - pose over the sweeps (the
  // map is anchored where the first sweeps put it; only the consistency is compared).
  const auto at = [](const ae::Trajectory& tr, double t, Eigen::Vector3d* p) {
    ae::TrajectorySample s;
    if (!tr.interpolate(t, 0.5, &s)) return false;
    *p = s.position;
    return true;
  };
  const auto medianOffset = [&](const std::vector<Pose>& poses) {
    std::vector<double> d[3];
    for (const Pose& pose : poses) {
      Eigen::Vector3d g;
      if (!at(truth, pose.t, &g)) continue;
      for (int k = 0; k < 3; ++k) d[k].push_back(g[k] - pose.position[k]);
    }
    return Eigen::Vector3d(median(d[0]), median(d[1]), median(d[2]));
  };
  std::vector<Pose> estimator_at_sweeps;
  for (double t : sweep_stamps) {
    Eigen::Vector3d p;
    if (at(estimator, t, &p)) estimator_at_sweeps.push_back(Pose{t, p});
  }
  const Eigen::Vector3d offset_registered = medianOffset(registered);
  const Eigen::Vector3d offset_estimator = medianOffset(estimator_at_sweeps);
  const auto shifted = [](const mm::PointMap& map, const Eigen::Vector3d& offset) {
    std::vector<Eigen::Vector3f> out;
    out.reserve(map.size());
    for (const auto& p : map.positions()) out.push_back(p + offset.cast<float>());
    return out;
  };
  const std::vector<Eigen::Vector3f> cloud_registered = shifted(*registered_map, offset_registered);
  const std::vector<Eigen::Vector3f> cloud_estimator = shifted(estimator_map, offset_estimator);
  std::printf("map frames vs truth: registered (%.2f %.2f %.2f) m, estimator (%.2f %.2f %.2f) m\n",
              offset_registered.x(), offset_registered.y(), offset_registered.z(),
              offset_estimator.x(), offset_estimator.y(), offset_estimator.z());

  // ---- Boathouse walls.
  const asv_simulation::ShoreScene scene("october");
  const auto& house = boathouse(scene);
  double sq_registered = 0.0, sq_estimator = 0.0;
  std::size_t n_registered = 0, n_estimator = 0;
  for (const Face& f : visibleFaces(house)) {
    const WallFit r = fitWall(cloud_registered, f, house, scene.shore());
    const WallFit e = fitWall(cloud_estimator, f, house, scene.shore());
    std::printf(
        "wall %-5s: registered %5zu points RMS %.3f m | estimator only %5zu points RMS %.3f m\n",
        f.name.c_str(), r.points, r.rms_m, e.points, e.rms_m);
    if (r.points < 50 || e.points < 50) continue;  // a face the pass hardly saw
    sq_registered += r.rms_m * r.rms_m * static_cast<double>(r.points);
    sq_estimator += e.rms_m * e.rms_m * static_cast<double>(e.points);
    n_registered += r.points;
    n_estimator += e.points;
  }
  ASSERT_GT(n_registered, 200u) << "the south wall at least is seen";
  const double wall_rms_registered = std::sqrt(sq_registered / n_registered);
  const double wall_rms_estimator = std::sqrt(sq_estimator / n_estimator);
  std::printf("boathouse walls: RMS registered %.3f m, estimator only %.3f m (%.1fx)\n",
              wall_rms_registered, wall_rms_estimator, wall_rms_estimator / wall_rms_registered);
  // 2.2x since each registration is weighed against the pose source's prior (pose_source: the
  // fusion takes a part of a correction the walk calls unlikely) instead of taken whole (3.5x
  // then); on the seeds table that trade gives far fewer registrations off (docs/results.md).
  EXPECT_LE(2.0 * wall_rms_registered, wall_rms_estimator);

  // ---- Relative pose error over 10 s windows, registered vs estimator at the same stamps.
  std::vector<double> rpe_registered, rpe_estimator;
  for (std::size_t i = 0; i < registered.size(); ++i) {
    for (std::size_t j = i + 1; j < registered.size(); ++j) {
      const double dt = registered[j].t - registered[i].t;
      if (dt < kWindow_s - kWindowTolerance_s) continue;
      if (dt > kWindow_s + kWindowTolerance_s) break;
      Eigen::Vector3d gi, gj, ei, ej;
      if (!at(truth, registered[i].t, &gi) || !at(truth, registered[j].t, &gj) ||
          !at(estimator, registered[i].t, &ei) || !at(estimator, registered[j].t, &ej))
        continue;
      const Eigen::Vector3d truth_step = gj - gi;
      rpe_registered.push_back(
          ((registered[j].position - registered[i].position) - truth_step).norm());
      rpe_estimator.push_back(((ej - ei) - truth_step).norm());
    }
  }
  std::printf(
      "relative pose error over %.0f s (%zu windows): registered RMS %.3f m median %.3f m | "
      "estimator RMS %.3f m median %.3f m\n",
      kWindow_s, rpe_registered.size(), rms(rpe_registered), median(rpe_registered),
      rms(rpe_estimator), median(rpe_estimator));
  ASSERT_GE(rpe_registered.size(), 5u);
  EXPECT_LT(rms(rpe_registered), rms(rpe_estimator));

  if (!::testing::Test::HasFailure()) run("rm -rf " + kWork);
}

}  // namespace
