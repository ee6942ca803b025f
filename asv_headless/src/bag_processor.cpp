#include "bag_processor.h"

#include <asv_common/bag_errors.h>
#include <asv_common/strict_config.h>
#include <asv_msgs/CompassHeading.h>
#include <asv_msgs/EncoderAngle.h>
#include <asv_msgs/ThrusterCommand.h>
#include <geometry_msgs/PointStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/package.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/NavSatFix.h>
#include <sys/stat.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include "asv_estimation/frames.h"
#include "asv_estimation/ros/estimator_adapter.h"
#include "asv_estimation/ros/static_mounts.h"
#include "asv_evaluation/file_io.h"
#include "asv_evaluation/report.h"
#include "asv_evaluation/ros/conversions.h"
#include "asv_laser_assembler/assembler_config.h"
#include "asv_laser_assembler/laser_assembler.h"
#include "asv_laser_assembler/ros/conversions.h"
#include "asv_map_anchoring/anchor_file.h"
#include "asv_map_maintenance/map_io.h"
#include "asv_map_maintenance/map_maintainer.h"
#include "asv_map_maintenance/params.h"
#include "asv_map_maintenance/ros/cloud_conversion.h"

namespace asv_headless {

namespace ae = asv_evaluation;
namespace la = asv_laser_assembler;
namespace mm = asv_map_maintenance;

namespace {

std::string defaultConfig(const std::string& given, const std::string& package,
                          const std::string& file) {
  if (!given.empty()) return given;
  const std::string share = ros::package::getPath(package);
  if (share.empty())
    throw std::runtime_error("package " + package + " not found (source devel/setup.bash)");
  return share + "/config/" + file;
}

void makeDirectory(const std::string& path) {
  if (::mkdir(path.c_str(), 0755) != 0 && errno != EEXIST)
    throw std::runtime_error(path + ": cannot create folder");
}

Eigen::Isometry3d isometryOf(const ae::TrajectorySample& s) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = s.attitude.toRotationMatrix();
  pose.translation() = s.position;
  return pose;
}

/// The anchor sidecar of a continued map, refused (naming the file) when it belongs to another
/// frame or datum than the map's and the estimators' (it would shift the boat silently).
asv_map_anchoring::AnchorRecord readMapAnchor(const std::string& path, const std::string& map_frame,
                                              const asv_estimation::OutputParams& world) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) throw std::runtime_error(path + ": cannot read the map's anchor file");
  const asv_map_anchoring::AnchorRecord r = asv_map_anchoring::parseAnchorYaml(text.str(), path);
  if (r.frame_id != map_frame)
    throw std::runtime_error(path + ": anchor of frame '" + r.frame_id + "', but the map is in '" +
                             map_frame + "'");
  std::istringstream datum(r.datum);
  std::string kind;
  double lat = 0.0, lon = 0.0, height = 0.0;
  const bool same = static_cast<bool>(datum >> kind >> lat >> lon >> height) && kind == "ENU" &&
                    world.world_frame_type == "local_enu" &&
                    std::abs(lat - world.datum_latitude_deg) < 1e-7 &&
                    std::abs(lon - world.datum_longitude_deg) < 1e-7 &&
                    std::abs(height - world.datum_height_m) < 1e-3;
  if (!same) {
    std::ostringstream expected;
    expected << std::setprecision(10) << world.world_frame_type << " at "
             << world.datum_latitude_deg << " " << world.datum_longitude_deg << " "
             << world.datum_height_m;
    throw std::runtime_error(path + ": anchor datum '" + r.datum +
                             "' is not the estimators' world frame (" + expected.str() + ")");
  }
  return r;
}

/// The base_link positions [m] (map frame) the pose graph gave the session's sweeps, one per
/// sweep: `t,x,y,z` (score_map reads it like registrations.csv).
/// The kind of a rejection for the summary's tally: its first clause ("too little overlap"), and
/// for a failed relocalisation search the cause too ("relocalization: ambiguous", "...: none of
/// 49 priors ... registers"), the one line that tells a new user why a session never found the
/// earlier map.
std::string rejectionKind(const std::string& reason) {
  const std::string search = "relocalization: ";
  const std::size_t at = reason.find(search);
  if (at == std::string::npos) return reason.substr(0, reason.find(':'));
  const std::size_t from = at + search.size();
  return reason.substr(at, reason.find(':', from) - at);
}

std::string sweepPosesCsv(const asv_map_maintenance::SessionOptimisation& r) {
  std::ostringstream csv;
  csv << "t,x,y,z\n" << std::setprecision(17);
  for (std::size_t i = 0; i < r.stamps_s.size(); ++i) {
    const Eigen::Vector3d p = r.corrected_poses[i].translation();
    csv << r.stamps_s[i] << ',' << p.x() << ',' << p.y() << ',' << p.z() << '\n';
  }
  return csv.str();
}

/// The summary line of the session's pose graph (or why the online map was kept).
std::string describeOptimisation(const asv_map_maintenance::SessionOptimisation& r) {
  std::ostringstream line;
  if (!r.optimised) {
    line << "Pose graph: not applied (" << r.error << "); the map is the one built online.";
    return line.str();
  }
  line << std::setprecision(3) << "Pose graph: " << r.sweeps << " sweeps re-inserted at optimised "
       << "poses; registrations kept: " << r.map_registrations_kept << " of " << r.map_registrations
       << " to the earlier map, " << r.sweep_registrations_kept << " of " << r.sweep_registrations
       << " sweep to sweep; change from online: median " << r.median_change_m << " m, max "
       << r.max_change_m << " m.";
  return line.str();
}

std::string notesMarkdown(const std::vector<std::string>& notes) {
  std::string text;
  for (const std::string& note : notes) text += note + "\n\n";
  return text;
}

}  // namespace

void loadProcessConfig(const std::string& path, ProcessOptions* o) {
  asv_common::StrictConfig c = asv_common::StrictConfig::fromFile(path);
  o->filters = c.getStringVector("filters");
  for (const std::string& f : o->filters)
    if (f != "ic" && f != "mb3d" && f != "mbcf")
      c.addError("filters", "unknown filter '" + f + "'");
  o->pose_source = c.getString("pose_source", {"ic", "mb3d", "mbcf"});
  o->ic_config = c.getString("estimator_configs.ic");
  o->mb3d_config = c.getString("estimator_configs.mb3d");
  o->mbcf_config = c.getString("estimator_configs.mbcf");
  o->laser_enabled = c.getBool("laser.enabled");
  o->assembler_config = c.getString("laser.config");
  o->scan_pose_margin_s = c.getDouble("laser.scan_pose_margin_s", 0.0, 5.0);
  o->map_enabled = c.getBool("map.enabled");
  o->map_config = c.getString("map.config");
  o->map_feedback = c.getBool("map.feedback");
  o->compare_without_map = c.getBool("evaluation.compare_without_map");
  o->truth_source = c.getString("evaluation.truth", {"odometry", "prism", "none"});
  const std::vector<double> lever = c.getDoubleVector("evaluation.prism_lever_arm", 3, -10.0, 10.0);
  if (lever.size() == 3) o->prism_lever_arm = Eigen::Vector3d(lever[0], lever[1], lever[2]);
  o->discontinuity_period_s = c.getDouble("evaluation.discontinuity_period_s", 0.0, 10.0);
  o->write_bag = c.getBool("output.write_bag");
  o->bag_sweeps = c.getBool("output.bag_sweeps");
  readInputOptions(&c, &o->inputs);
  bool source_selected = false;
  for (const std::string& f : o->filters) source_selected = source_selected || f == o->pose_source;
  if (!source_selected && !o->filters.empty())
    c.addError("pose_source", "'" + o->pose_source + "' is not among the selected filters");
  if (o->map_enabled && !o->laser_enabled)
    c.addError("map.enabled", "the map needs the laser (laser.enabled: true)");
  c.finish();
}

BagProcessor::BagProcessor(ProcessOptions options) : options_(std::move(options)) {}

ProcessSummary BagProcessor::run() {
  const auto wall_start = std::chrono::steady_clock::now();
  const ProcessOptions& o = options_;

  rosbag::Bag input;
  try {
    input.open(o.input_bag, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(asv_common::bagReadError("cannot read bag", o.input_bag, e.what()));
  }

  // ---- What the bag holds, and refusal of what it cannot be processed without.
  std::set<std::string> topics;
  {
    rosbag::View all(input);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) topics.insert(c->topic);
  }
  const InputOptions& in = o.inputs;
  auto require = [&](const std::string& topic, const std::string& key, const std::string& why) {
    if (topic.empty() || !topics.count(topic))
      throw std::runtime_error(o.input_bag + " has no " + (topic.empty() ? key : topic) +
                               " messages (" + why + "; the topic is " + key +
                               " in the headless "
                               "YAML)");
  };
  require(in.imu, "inputs.imu", "every estimator predicts with the IMU");
  require(in.gps, "inputs.gps", "every estimator needs GPS");
  if (o.laser_enabled) {
    const std::string why = "laser.enabled is true; set it false to process without the laser";
    require(in.laser_scan, "inputs.laser_scan", why);
    require(in.laser_encoder, "inputs.laser_encoder", why);
  }
  std::vector<std::string> notes;  // what the bag lacked and what was done instead
  // Without thruster commands the model-based filters estimate the thrust as an unknown force
  // (model.thrust_commands false, asv_estimation/boat_model.h) instead of being left out.
  asv_estimation::ConfigOverrides overrides;
  if (in.thrusters.empty() || !topics.count(in.thrusters)) {
    overrides.no_thrust_commands = true;
    notes.push_back("No thruster commands (" +
                    (in.thrusters.empty() ? std::string("inputs.thrusters is empty")
                                          : in.thrusters + " is not in the bag") +
                    "): MB3D and MBCF estimate the thrust as an unknown force "
                    "(model.thrust_commands false).");
  }
  if (in.datum == "first_fix") {
    if (!firstFix(&input, in.gps, &overrides.datum_latitude_deg, &overrides.datum_longitude_deg,
                  &overrides.datum_height_m))
      throw std::runtime_error(o.input_bag + ": no fix with a solution on " + in.gps +
                               " (inputs.datum is first_fix)");
    overrides.datum_given = true;
    std::ostringstream note;
    note << std::setprecision(10)
         << "Datum (local ENU) at the first fix: " << overrides.datum_latitude_deg << " deg, "
         << overrides.datum_longitude_deg << " deg, " << overrides.datum_height_m
         << " m (inputs.datum first_fix).";
    notes.push_back(note.str());
  }
  Mounts mounts;
  readMounts(&input, in, topics, &mounts);
  const asv_estimation::StaticMounts& tf_static = mounts.lookup;
  const asv_estimation::EstimatorAdapter::MountLookup lookup = tf_static.asLookup();

  // ---- The estimators, exactly as the nodelets build them.
  struct Filter {
    std::string name;
    std::unique_ptr<asv_estimation::EstimatorAdapter> adapter;
    ae::Trajectory trajectory;
    std::size_t odometry_count = 0;
    bool fed_by_map = false;      // receives the accepted registrations as map fixes
    bool without_map = false;     // the copy that never does ("<name>_own"): not in the bag
    std::ostringstream offsets;   // online GPS and map offsets, 1 Hz (fed filters)
    double last_offset_t = -1.0;  // [s]
    std::uint64_t fixes_at_last_offset = 0;
  };
  std::vector<Filter> filters;
  Filter* pose_source = nullptr;
  for (const std::string& name : o.filters) {
    const std::string given =
        name == "ic" ? o.ic_config : (name == "mb3d" ? o.mb3d_config : o.mbcf_config);
    Filter f;
    f.name = name;
    f.adapter.reset(new asv_estimation::EstimatorAdapter(
        name, defaultConfig(given, "asv_estimation", name + ".yaml"), lookup, overrides));
    f.trajectory = ae::Trajectory(name);
    f.fed_by_map = o.map_enabled && o.map_feedback && f.adapter->usesMapFixes();
    const bool copy = f.fed_by_map && o.compare_without_map;
    filters.push_back(std::move(f));
    if (copy) {
      Filter own;
      own.name = name + "_own";
      own.adapter.reset(new asv_estimation::EstimatorAdapter(
          name, defaultConfig(given, "asv_estimation", name + ".yaml"), lookup, overrides));
      own.trajectory = ae::Trajectory(own.name);
      own.without_map = true;
      filters.push_back(std::move(own));
    }
  }
  for (Filter& f : filters)
    if (f.name == o.pose_source) pose_source = &f;
  if (filters.empty()) throw std::runtime_error("no filter selected (filters is empty)");
  const std::string& base_frame = filters.front().adapter->output().base_frame_id;
  const asv_estimation::EstimatorAdapter& converter = *filters.front().adapter;
  const HeadingSource heading_source =
      decideHeadingSource(&input, in, topics, tf_static, base_frame,
                          [&](const sensor_msgs::NavSatFix& fix, Eigen::Vector3d* enu) {
                            return converter.worldPosition(fix, enu);
                          });
  if (!heading_source.note.empty()) notes.push_back(heading_source.note);
  for (const std::string& note : notes) std::cerr << "process_bag: " << note << "\n";

  // ---- Laser assembler and map, from their shipped configurations.
  std::unique_ptr<la::LaserAssembler> assembler;
  la::NodeOptions laser_frames;
  if (o.laser_enabled) {
    asv_common::StrictConfig c = asv_common::StrictConfig::fromFile(
        defaultConfig(o.assembler_config, "asv_laser_assembler", "assembler.yaml"));
    const la::AssemblerConfig config = la::readAssemblerConfig(&c);
    laser_frames = la::readNodeOptions(&c);
    c.finish();
    assembler.reset(new la::LaserAssembler(config));
    if (laser_frames.mount_from_tf) {
      Eigen::Quaterniond q;
      Eigen::Vector3d t;
      std::string error;
      if (!tf_static.lookup(laser_frames.base_frame, laser_frames.mount_frame, &q, &t, &error))
        throw std::runtime_error("the static transforms (bag, inputs.static_transforms) have no " +
                                 laser_frames.base_frame + " -> " + laser_frames.mount_frame +
                                 " (the laser mounting): " + error);
      Eigen::Isometry3d base_to_mount = Eigen::Isometry3d::Identity();
      base_to_mount.linear() = q.normalized().toRotationMatrix();
      base_to_mount.translation() = t;
      assembler->setBaseToMount(base_to_mount);
    }
  }
  std::unique_ptr<mm::MapMaintainer> maintainer;
  if (o.map_enabled) {
    asv_common::StrictConfig c = asv_common::StrictConfig::fromFile(
        defaultConfig(o.map_config, "asv_map_maintenance", "map_maintenance.yaml"));
    const mm::MapMaintenanceParams params = mm::readParams(&c);
    mm::readNodeParams(&c);  // the node's keys are valid here too, but unused without a node
    c.finish();
    maintainer.reset(new mm::MapMaintainer(params));
    if (!o.previous_map.empty()) maintainer->loadMap(o.previous_map);  // throws naming the file
  }
  // The anchor of a continued map: asv_map_anchoring's sidecar when it exists, else the GPS-offset
  // statistics (the map was built from GPS-based poses). A new map is anchored when it starts.
  std::string anchor_note = "new map: anchored to the pose source's estimate when it started";
  if (maintainer && !o.previous_map.empty()) {
    const std::string anchor_path = asv_map_anchoring::anchorSidecarPath(o.previous_map);
    struct stat st;
    if (::stat(anchor_path.c_str(), &st) == 0) {
      const asv_map_anchoring::AnchorRecord anchor =
          readMapAnchor(anchor_path, laser_frames.fixed_frame, filters.front().adapter->output());
      for (Filter& f : filters)
        if (f.fed_by_map) f.adapter->setMapOffsetPrior(anchor.anchor_m, anchor.covariance_m2);
      std::ostringstream note;
      note << std::setprecision(3) << "anchor from `" << anchor_path << "`: ("
           << anchor.anchor_m.x() << ", " << anchor.anchor_m.y() << ", " << anchor.anchor_m.z()
           << ") m, std (" << std::sqrt(anchor.covariance_m2(0, 0)) << ", "
           << std::sqrt(anchor.covariance_m2(1, 1)) << ", " << std::sqrt(anchor.covariance_m2(2, 2))
           << ") m";
      anchor_note = note.str();
    } else {
      for (Filter& f : filters)
        if (f.fed_by_map) f.adapter->setMapOffsetPriorFromGpsStatistics();
      anchor_note = "no anchor file beside the map (" + anchor_path +
                    "): its offset taken as uncertain as the GPS offset";
    }
  }

  // ---- Outputs.
  makeDirectory(o.output_dir);
  makeDirectory(o.output_dir + "/trajectories");
  const std::string bag_path = o.output_dir + "/output.bag";
  const std::string bag_tmp = bag_path + ".partial";
  rosbag::Bag output;
  if (o.write_bag) output.open(bag_tmp, rosbag::bagmode::Write);

  ae::Trajectory truth_odometry("ground_truth"), prism("prism"), gps("gps");
  std::string gps_frame;  // frame_id of the first fix: the antenna, mounted per /tf_static
  std::deque<sensor_msgs::LaserScan::ConstPtr> pending_scans;
  double newest_pose_time = -std::numeric_limits<double>::infinity();
  std::size_t sweeps = 0, sweep_points = 0, registrations_accepted = 0, registrations_rejected = 0,
              sweeps_refused = 0, sweeps_extending = 0;
  std::map<std::string, std::size_t> rejection_reasons;
  std::vector<double> icp_correction_m;
  // Accepted registrations (position and its covariance in the map frame) for
  // asv_map_anchoring's anchor_session, and the stamp of the sweep that started a new map.
  std::ostringstream registrations_csv;
  registrations_csv << "t,x,y,z,cov_xx,cov_xy,cov_xz,cov_yy,cov_yz,cov_zz\n"
                    << std::setprecision(17);
  double map_started_at_s = std::numeric_limits<double>::quiet_NaN();

  auto processSweeps = [&]() {
    for (la::Sweep& sweep : assembler->takeSweeps()) {
      ++sweeps;
      sweep_points += sweep.points.size();
      const sensor_msgs::PointCloud2Ptr cloud = la::toPointCloud2(sweep, laser_frames.fixed_frame);
      if (o.write_bag && o.bag_sweeps) output.write("/laser/sweep", cloud->header.stamp, *cloud);
      if (!maintainer) continue;
      mm::Sweep map_sweep;
      std::string error;
      ae::TrajectorySample prior;
      if (!mm::sweepFromCloud(*cloud, &map_sweep, &error) ||
          !mm::addNoReturnFromCloud(*la::noReturnToPointCloud2(sweep, laser_frames.fixed_frame),
                                    &map_sweep, &error) ||
          !pose_source->trajectory.interpolate(map_sweep.stamp_s, 0.5, &prior)) {
        ++sweeps_refused;
        continue;
      }
      const Eigen::Isometry3d prior_pose = isometryOf(prior);  // the sweep was assembled with it
      if (pose_source->fed_by_map) {
        // The estimator carries the map's offset and fuses the registrations: the correction from
        // its world frame to the map's is its offset estimate, not the maintainer's last
        // registration, which the estimator has already absorbed.
        const asv_estimation::NavState st = pose_source->adapter->filter().state();
        Eigen::Isometry3d in_map = prior_pose;
        if (st.map_offset_known)
          in_map.translation() += asv_estimation::frames::enuFromNed(st.map_offset_ned);
        maintainer->correctPose(in_map, prior_pose);
      }
      const mm::SweepOutcome out = maintainer->processSweep(std::move(map_sweep), prior_pose);
      if (!out.processed) {
        ++sweeps_refused;
        ++rejection_reasons["refused: " + out.error];
        continue;
      }
      if (out.map_initialised) {
        map_started_at_s = cloud->header.stamp.toSec();
        for (Filter& f : filters)
          if (f.fed_by_map) f.adapter->anchorMapToEstimateOf(pose_source->adapter->filter());
        continue;
      }
      if (!out.registration.accepted) {
        ++registrations_rejected;
        if (out.extended_unregistered) ++sweeps_extending;
        ++rejection_reasons[rejectionKind(out.registration.reason)];
        continue;
      }
      ++registrations_accepted;
      icp_correction_m.push_back(out.registration.correction_translation_m);
      {
        const Eigen::Vector3d p = out.corrected_pose.translation();
        const auto& c = out.registration.covariance;  // translation block first
        registrations_csv << cloud->header.stamp.toSec() << ',' << p.x() << ',' << p.y() << ','
                          << p.z() << ',' << c(0, 0) << ',' << c(0, 1) << ',' << c(0, 2) << ','
                          << c(1, 1) << ',' << c(1, 2) << ',' << c(2, 2) << '\n';
      }
      {
        nav_msgs::Odometry icp;
        icp.header.stamp = cloud->header.stamp;
        icp.header.frame_id = laser_frames.fixed_frame;
        icp.child_frame_id = laser_frames.base_frame;
        const Eigen::Vector3d p = out.corrected_pose.translation();
        const Eigen::Quaterniond q(out.corrected_pose.linear());
        icp.pose.pose.position.x = p.x();
        icp.pose.pose.position.y = p.y();
        icp.pose.pose.position.z = p.z();
        icp.pose.pose.orientation.x = q.x();
        icp.pose.pose.orientation.y = q.y();
        icp.pose.pose.orientation.z = q.z();
        icp.pose.pose.orientation.w = q.w();
        for (int r = 0; r < 6; ++r)
          for (int k = 0; k < 6; ++k)
            icp.pose.covariance[6 * r + k] = out.registration.covariance(r, k);
        // Fused at once: the filters are ahead of the sweep's stamp, and bridge the delay.
        for (Filter& f : filters)
          if (f.fed_by_map) f.adapter->onMapFix(icp);
        if (o.write_bag) output.write("/icp_odom", icp.header.stamp, icp);
      }
    }
  };
  auto releaseScans = [&](bool all) {
    if (!assembler) return;
    while (!pending_scans.empty()) {
      const sensor_msgs::LaserScan& scan = *pending_scans.front();
      const double scan_end =
          scan.header.stamp.toSec() + scan.time_increment * static_cast<double>(scan.ranges.size());
      if (!all && !(scan_end + o.scan_pose_margin_s <= newest_pose_time)) break;
      assembler->addScan(la::toScanView(scan));
      pending_scans.pop_front();
      processSweeps();
    }
  };
  // The filter's online GPS offset and map offset (ENU), 1 Hz, in the columns of
  // asv_map_anchoring's states CSV so that plot_offsets.py draws either.
  auto recordOffsets = [&](Filter* f, double t) {
    namespace fr = asv_estimation::frames;
    const asv_estimation::NavState st = f->adapter->filter().state();
    const std::uint64_t fixes =
        f->adapter->filter().counters(asv_estimation::Sensor::kMapFix).accepted;
    if (f->last_offset_t < 0.0)
      f->offsets << "t,offset_x,offset_y,offset_z,offset_std_x,offset_std_y,offset_std_z,"
                    "map_offset_x,map_offset_y,map_offset_z,map_offset_std_x,map_offset_std_y,"
                    "map_offset_std_z,registrations\n"
                 << std::setprecision(12);
    const Eigen::Vector3d g = fr::enuFromNed(st.gps_offset_ned);
    const Eigen::Vector3d gs = fr::enuFromNed(st.gps_offset_variance_ned).cwiseAbs().cwiseSqrt();
    const Eigen::Vector3d m = fr::enuFromNed(st.map_offset_ned);
    const Eigen::Vector3d ms = fr::enuFromNed(st.map_offset_variance_ned).cwiseAbs().cwiseSqrt();
    f->offsets << t;
    for (const Eigen::Vector3d* v : {&g, &gs, &m, &ms})
      f->offsets << ',' << v->x() << ',' << v->y() << ',' << v->z();
    f->offsets << ',' << (fixes - f->fixes_at_last_offset) << '\n';
    f->last_offset_t = t;
    f->fixes_at_last_offset = fixes;
  };
  auto drain = [&](Filter& f) {
    while (nav_msgs::OdometryPtr odom = f.adapter->takeOdometry()) {
      ++f.odometry_count;
      const ae::TrajectorySample s = ae::trajectorySampleFromOdometry(*odom);
      f.trajectory.append(s);
      if (f.fed_by_map && s.t >= f.last_offset_t + 1.0) recordOffsets(&f, s.t);
      if (f.without_map) continue;
      if (o.write_bag) output.write("/" + f.name + "/odometry", odom->header.stamp, *odom);
      if (&f != pose_source) continue;
      if (o.write_bag) {
        tf2_msgs::TFMessage tf;
        geometry_msgs::TransformStamped t;
        t.header = odom->header;
        t.child_frame_id = odom->child_frame_id;
        t.transform.translation.x = s.position.x();
        t.transform.translation.y = s.position.y();
        t.transform.translation.z = s.position.z();
        t.transform.rotation = odom->pose.pose.orientation;
        tf.transforms.push_back(t);
        output.write("/tf", odom->header.stamp, tf);
      }
      if (assembler) assembler->addPoseSample(s.t, s.position, s.attitude);
      newest_pose_time = s.t;
      releaseScans(false);
    }
  };

  // ---- The pass over the bag, in the bag's (record-time) order.
  rosbag::View view(input);
  const double bag_start = view.getBeginTime().toSec(), bag_end = view.getEndTime().toSec();
  const double bag_duration = std::max(1e-9, bag_end - bag_start);
  auto last_report = std::chrono::steady_clock::now();
  double last_status_time = -1.0;
  std::size_t messages = 0;
  double last_imu_heading_t = -std::numeric_limits<double>::infinity();
  if (o.write_bag && !mounts.configured.transforms.empty())
    output.write("/tf_static", view.getBeginTime(), mounts.configured);
  for (const rosbag::MessageInstance& m : view) {
    ++messages;
    const std::string& topic = m.getTopic();
    if (topic == in.imu) {
      if (auto msg = m.instantiate<sensor_msgs::Imu>()) {
        asv_msgs::CompassHeading heading;
        const bool with_heading =
            heading_source.from_imu &&
            msg->header.stamp.toSec() - last_imu_heading_t >= in.imu_heading_period_s &&
            headingFromImu(*msg, heading_source.q_base_imu, heading_source, base_frame, &heading);
        if (with_heading) last_imu_heading_t = msg->header.stamp.toSec();
        for (Filter& f : filters) {
          f.adapter->onImu(*msg);
          if (with_heading) f.adapter->onCompass(heading);
          drain(f);
        }
      }
    } else if (topic == in.gps) {
      if (auto msg = m.instantiate<sensor_msgs::NavSatFix>()) {
        Eigen::Vector3d enu;
        if (msg->status.status >= sensor_msgs::NavSatStatus::STATUS_FIX &&
            filters.front().adapter->worldPosition(*msg, &enu)) {
          ae::TrajectorySample s;
          s.t = msg->header.stamp.toSec();
          s.position = enu;
          gps.append(s);
          if (gps_frame.empty()) gps_frame = bareFrame(msg->header.frame_id);
        }
        for (Filter& f : filters) {
          f.adapter->onGps(*msg);
          drain(f);
        }
      }
    } else if (topic == in.compass && !heading_source.from_imu) {
      if (auto msg = m.instantiate<asv_msgs::CompassHeading>())
        for (Filter& f : filters) {
          f.adapter->onCompass(*msg);
          drain(f);
        }
    } else if (topic == in.thrusters) {
      if (auto msg = m.instantiate<asv_msgs::ThrusterCommand>())
        for (Filter& f : filters) f.adapter->onThrust(*msg);
    } else if (topic == in.laser_encoder && assembler) {
      if (auto msg = m.instantiate<asv_msgs::EncoderAngle>())
        assembler->addEncoderSample(msg->header.stamp.toSec(), msg->angle);
    } else if (topic == in.laser_scan && assembler) {
      if (auto msg = m.instantiate<sensor_msgs::LaserScan>()) {
        pending_scans.push_back(msg);
        releaseScans(false);
      }
    } else if (topic == in.truth_odometry) {
      if (auto msg = m.instantiate<nav_msgs::Odometry>()) {
        truth_odometry.append(ae::trajectorySampleFromOdometry(*msg));
        if (o.write_bag) output.write(topic, m.getTime(), *msg);
      }
    } else if (topic == in.truth_prism) {
      if (auto msg = m.instantiate<geometry_msgs::PointStamped>()) {
        ae::TrajectorySample s;
        s.t = msg->header.stamp.toSec();
        s.position = Eigen::Vector3d(msg->point.x, msg->point.y, msg->point.z);
        prism.append(s);
        if (o.write_bag) output.write(topic, m.getTime(), *msg);
      }
    } else if (topic == in.tf_static && o.write_bag) {
      if (auto msg = m.instantiate<tf2_msgs::TFMessage>())
        output.write("/tf_static", m.getTime(), *msg);
    }
    const double bag_time = m.getTime().toSec();
    if (o.write_bag && bag_time - last_status_time >= 1.0) {
      last_status_time = bag_time;
      for (Filter& f : filters)
        if (!f.without_map)
          output.write("/" + f.name + "/status", m.getTime(), *f.adapter->status(m.getTime()));
    }
    if (o.show_progress && messages % 2000 == 0) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_report > std::chrono::seconds(1)) {
        last_report = now;
        const double wall = std::chrono::duration<double>(now - wall_start).count();
        const double done = (bag_time - bag_start) / bag_duration;
        const double rate = (bag_time - bag_start) / std::max(1e-9, wall);
        std::fprintf(stderr,
                     "\rprocess_bag: %5.1f%%  %.0f/%.0f s of bag  %.1fx real time  %.0f s left ",
                     100.0 * done, bag_time - bag_start, bag_duration, rate,
                     (bag_duration - (bag_time - bag_start)) / std::max(1e-9, rate));
      }
    }
  }
  for (Filter& f : filters) {
    f.adapter->flush();
    drain(f);
  }
  releaseScans(true);
  if (assembler) {
    assembler->flush();
    processSweeps();
  }
  if (o.show_progress) std::fprintf(stderr, "\n");

  // ---- Files.
  for (const Filter& f : filters) {
    if (!f.adapter->mounted())
      throw std::runtime_error(f.name +
                               ": a sensor mounting is missing from the static "
                               "transforms (the bag's " +
                               in.tf_static +
                               ", inputs.static_transforms): " + f.adapter->lastMountError() + ")");
    if (!f.adapter->imuRefusal().empty())
      throw std::runtime_error(f.name +
                               ": every IMU sample was refused: " + f.adapter->imuRefusal());
    if (f.adapter->fixesBeyondDatumBound() > 0 &&
        f.adapter->filter().counters(asv_estimation::Sensor::kGps).accepted == 0) {
      std::ostringstream why;
      why << f.name << ": every GPS fix was refused, " << f.adapter->fixesBeyondDatumBound()
          << " of them up to " << f.adapter->farthestFixFromDatumM()
          << " m from the datum (world_frame.max_datum_distance_m "
          << f.adapter->output().max_datum_distance_m
          << "): set world_frame.datum_latitude_deg / datum_longitude_deg / datum_height_m of "
             "the estimator configs to where the boat works";
      throw std::runtime_error(why.str());
    }
    ae::writeTum(o.output_dir + "/trajectories/" + f.name + ".tum", f.trajectory);
    ae::writeFileAtomically(o.output_dir + "/trajectories/" + f.name + ".csv",
                            ae::toTrajectoryCsv(f.trajectory));
    if (f.fed_by_map)
      ae::writeFileAtomically(o.output_dir + "/online_offsets_" + f.name + ".csv", f.offsets.str());
  }
  ae::Trajectory truth("ground_truth");
  if (o.truth_source == "odometry") {
    truth = truth_odometry;
  } else if (o.truth_source == "prism") {
    truth = ae::mountedPointToBaseLink(prism, o.prism_lever_arm, &pose_source->trajectory, false,
                                       ae::AlignmentOptions());
  }
  // The GPS baseline is judged at base_link, where the truth and the estimates are: the antenna
  // track moved by its mounting with the truth's attitude (a prism truth has none: the pose
  // source's attitude then). At the antenna it would carry the lever arm as error.
  if (!gps.empty()) {
    Eigen::Quaterniond q_base_antenna;
    Eigen::Vector3d lever_base;
    std::string error;
    const std::string base_frame = filters.empty()
                                       ? std::string("base_link")
                                       : filters.front().adapter->output().base_frame_id;
    if (!tf_static.lookup(base_frame, gps_frame, &q_base_antenna, &lever_base, &error))
      throw std::runtime_error("the static transforms have no mounting of the GPS antenna (" +
                               error + ")");
    const bool truth_has_attitude = !truth.empty() && truth.samples().front().has_attitude;
    const ae::Trajectory* attitude =
        truth_has_attitude ? &truth : (pose_source ? &pose_source->trajectory : nullptr);
    gps = ae::mountedPointToBaseLink(gps, lever_base, attitude, attitude != nullptr,
                                     ae::AlignmentOptions());
    ae::writeTum(o.output_dir + "/trajectories/gps.tum", gps);
    ae::writeFileAtomically(o.output_dir + "/trajectories/gps.csv", ae::toTrajectoryCsv(gps));
  }
  std::ostringstream md;
  md << std::setprecision(4);
  md << "# Session " << o.output_dir.substr(o.output_dir.find_last_of('/') + 1) << "\n\n"
     << "Input: `" << o.input_bag << "`, " << bag_duration << " s, " << messages << " messages.\n\n"
     << notesMarkdown(notes)
     << "## Estimators\n\n| filter | odometry messages | IMU/GPS/compass accepted | "
        "rejected (invalid / out of order / gate) | diverged (reset) |\n|---|---|---|---|---|\n";
  ProcessSummary summary;
  std::ostringstream divergence_notes, refusal_notes;
  for (const Filter& f : filters) {
    using asv_estimation::Sensor;
    const auto& est = f.adapter->filter();
    std::uint64_t acc = 0, inv = 0, ord = 0, gate = 0;
    for (Sensor s : {Sensor::kImu, Sensor::kGps, Sensor::kCompass}) {
      acc += est.counters(s).accepted;
      inv += est.counters(s).rejected_invalid;
      ord += est.counters(s).rejected_out_of_order;
      gate += est.counters(s).rejected_gate;
    }
    md << "| " << f.name << " | " << f.odometry_count << " | " << acc << " | " << inv << " / "
       << ord << " / " << gate << " | " << est.divergences() << " |\n";
    if (f.adapter->fixesBeyondDatumBound() > 0)
      refusal_notes << "- " << f.name << " refused " << f.adapter->fixesBeyondDatumBound()
                    << " GPS fixes up to " << f.adapter->farthestFixFromDatumM()
                    << " m from the datum (world_frame.max_datum_distance_m)\n";
    if (est.divergences() == 0) continue;
    summary.diverged_filters.push_back(f.name);
    for (const auto& d : est.divergenceLog())
      divergence_notes << "- " << f.name << " diverged " << std::fixed << std::setprecision(2)
                       << d.stamp - bag_start << std::defaultfloat << std::setprecision(4)
                       << " s into the bag: " << d.reason << "\n";
  }
  if (!refusal_notes.str().empty()) md << "\n" << refusal_notes.str();
  if (!summary.diverged_filters.empty())
    md << "\n**Diverged** (reset each time; their errors below are not results; the first "
       << asv_estimation::Estimator::kDivergencesLogged << " of each):\n"
       << divergence_notes.str();
  if (!truth.empty()) {
    std::map<std::string, ae::Trajectory> estimates;
    for (const Filter& f : filters) estimates.emplace(f.name, f.trajectory);
    ae::EvaluationOptions eval;
    eval.discontinuity_period = o.discontinuity_period_s;
    const ae::EvaluationReport report = ae::evaluate(truth, gps, estimates, eval);
    ae::writeTum(o.output_dir + "/trajectories/ground_truth.tum", truth);
    ae::writeFileAtomically(o.output_dir + "/trajectories/ground_truth.csv",
                            ae::toTrajectoryCsv(truth));
    ae::writeFileAtomically(o.output_dir + "/metrics.csv", report.toCsv());
    ae::writeFileAtomically(o.output_dir + "/evaluation.md",
                            "# Evaluation\n\n" + report.toMarkdown());
    md << "\n## Against ground truth (" << o.truth_source
       << ")\n\n| series | median e_pos [m] | "
          "median e_vel [m/s] | e_vel vs GPS |\n|---|---|---|---|\n";
    const auto diverged = [&](const std::string& series) {
      // "mbcf_own" is the copy of "mbcf" without map fixes: its own entry decides.
      return std::find(summary.diverged_filters.begin(), summary.diverged_filters.end(), series) !=
             summary.diverged_filters.end();
    };
    for (const auto& s : report.summaries.at("e_pos")) {
      if (diverged(s.first)) {
        md << "| " << s.first << " | diverged | diverged | |\n";
        continue;
      }
      md << "| " << s.first << " | " << s.second.median << " | ";
      const auto& vel = report.summaries.at("e_vel");
      if (vel.count(s.first)) md << vel.at(s.first).median;
      md << " | ";
      const double gain = report.improvementOverGps("e_vel", s.first);
      if (s.first != "gps" && std::isfinite(gain))
        md << std::setprecision(3) << 100.0 * gain << "%" << std::setprecision(4);
      md << " |\n";
    }
    md << "\nFull tables: `evaluation.md`; per-sample metrics: `metrics.csv`.\n";
  }
  if (truth.empty() && gps.samples().size() >= 3) {
    std::map<std::string, ae::Trajectory> estimates;
    for (const Filter& f : filters)
      if (std::find(summary.diverged_filters.begin(), summary.diverged_filters.end(), f.name) ==
          summary.diverged_filters.end())
        estimates.emplace(f.name, f.trajectory);
    const ae::GpsAgreement agreement = ae::agreementWithGps(gps, estimates);
    md << "\n## Without ground truth: next to the GPS fixes\n\nDistance to the fixes (at base_"
          "link; their noise is in it) and Eq. 7-8 on the fixes' median interval, "
       << agreement.period_s << " s (diverged filters left out):\n\n"
       << agreement.toMarkdown();
  }
  if (assembler) {
    const la::AssemblerCounters& c = assembler->counters();
    md << "\n## Laser\n\n"
       << c.scans_processed << " of " << c.scans_received << " scans assembled into " << sweeps
       << " sweeps (" << sweep_points << " points); beams dropped: " << c.beams_out_of_range
       << " out of range, " << c.beams_no_encoder << " without encoder, " << c.beams_no_pose
       << " without pose.\n";
  }
  if (maintainer) {
    // The session's sweep poses optimised together and the map rebuilt at them (pose_graph).
    std::string pose_graph_line;
    if (maintainer->params().pose_graph.enabled) {
      const mm::SessionOptimisation graph = maintainer->optimiseSession();
      pose_graph_line = describeOptimisation(graph);
      if (graph.optimised)
        ae::writeFileAtomically(o.output_dir + "/sweep_poses.csv", sweepPosesCsv(graph));
    }
    const mm::PointMap& map = maintainer->map();
    const auto static_idx = map.staticIndices();
    const auto dynamic_idx = map.dynamicIndices();
    mm::saveMap(map, o.output_dir + "/map.pcd");
    ae::writeFileAtomically(o.output_dir + "/registrations.csv", registrations_csv.str());
    if (std::isfinite(map_started_at_s)) {
      std::ostringstream started;
      started << std::setprecision(17) << map_started_at_s << '\n';
      ae::writeFileAtomically(o.output_dir + "/map_started_at.txt", started.str());
    }
    mm::saveMap(map, o.output_dir + "/map_static.pcd", &static_idx);
    mm::saveMap(map, o.output_dir + "/map_dynamic.pcd", &dynamic_idx);
    md << "\n## Map\n\n"
       << map.size() << " points (" << static_idx.size() << " static, " << dynamic_idx.size()
       << " dynamic, " << map.size() - static_idx.size() - dynamic_idx.size()
       << " unknown: not re-observed enough to say)"
       << (o.previous_map.empty() ? ", new map" : ", continued from `" + o.previous_map + "`")
       << "; registrations: " << registrations_accepted << " accepted, " << registrations_rejected
       << " rejected (" << sweeps_extending << " of them, on unmapped shore, extended the map at "
       << "the prior pose), " << sweeps_refused << " sweeps refused";
    if (!icp_correction_m.empty())
      md << "; median correction " << ae::quantile(icp_correction_m, 0.5) << " m";
    md << ".\n";
    for (const auto& r : rejection_reasons) md << "- " << r.second << " x " << r.first << "\n";
    if (!pose_graph_line.empty()) md << "\n" << pose_graph_line << "\n";
    std::ostringstream fed;
    for (const Filter& f : filters) {
      if (!f.fed_by_map) continue;
      const auto& c = f.adapter->filter().counters(asv_estimation::Sensor::kMapFix);
      fed << (fed.tellp() > 0 ? ", " : " ") << f.name << " " << c.accepted << " fused, "
          << c.rejected_gate << " gated, " << (c.rejected_invalid + c.rejected_out_of_order)
          << " refused";
    }
    if (fed.tellp() > 0)
      md << "\nMap fixes (accepted registrations fused online; " << anchor_note << "):" << fed.str()
         << ".\n";
    else
      md << "\nMap fixes: none (map.feedback false, or no filter with a map-offset state).\n";
  }
  if (o.write_bag) {
    output.close();
    if (std::rename(bag_tmp.c_str(), bag_path.c_str()) != 0)
      throw std::runtime_error(bag_path + ": cannot move the output bag into place");
  }
  ae::writeFileAtomically(o.output_dir + "/summary.md", md.str());

  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::ostringstream timing;
  timing << std::setprecision(3) << "process_bag: " << bag_duration << " s of bag in " << wall
         << " s (" << bag_duration / wall << "x real time)\n";
  std::cerr << timing.str();
  summary.markdown = md.str();
  return summary;
}

}  // namespace asv_headless
