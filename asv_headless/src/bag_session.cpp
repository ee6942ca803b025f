#include "bag_session.h"

#include <asv_common/bag_errors.h>
#include <asv_common/strict_config.h>
#include <asv_msgs/CompassHeading.h>
#include <asv_msgs/EncoderAngle.h>
#include <asv_msgs/ThrusterCommand.h>
#include <geometry_msgs/PointStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/package.h>
#include <sys/stat.h>
#include <tf2_msgs/TFMessage.h>
#include <unistd.h>

#include <boost/make_shared.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <future>
#include <iomanip>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "asv_estimation/frames.h"
#include "asv_evaluation/file_io.h"
#include "asv_evaluation/report.h"
#include "asv_evaluation/ros/conversions.h"
#include "asv_laser_assembler/ros/conversions.h"
#include "asv_map_anchoring/anchor_file.h"
#include "asv_map_maintenance/map_io.h"
#include "asv_map_maintenance/params.h"
#include "asv_map_maintenance/ros/cloud_conversion.h"

namespace asv_headless {

namespace ae = asv_evaluation;
namespace la = asv_laser_assembler;
namespace mm = asv_map_maintenance;

namespace {

// The bounds of the read-ahead and of the writer's queue [bytes]: ~100 scans, ~3000 odometry
// messages, enough to let each thread run ahead; peak RSS on the demo session within ~1 MB of
// the single-threaded pass (8 + 16 MB added ~10 MB).
constexpr std::size_t kReadAheadBytes = 1u << 20;
constexpr std::size_t kWriteQueueBytes = 2u << 20;

/// `m` as a Message into `r` (tagged `kind`); `r` stays kOther when it is of another type.
template <class Message>
void instantiateAs(const rosbag::MessageInstance& m, int kind, ReadMessage* r) {
  if (boost::shared_ptr<const Message> msg = m.instantiate<Message>()) {
    r->kind = kind;
    r->bytes = ros::serialization::serializationLength(*msg);  // m.size() may read the file
    r->message = std::move(msg);
  }
}

template <class Message>
boost::shared_ptr<const Message> as(const ReadMessage& m) {
  return boost::static_pointer_cast<const Message>(m.message);
}

std::string defaultConfig(const std::string& given, const std::string& package,
                          const std::string& file) {
  if (!given.empty()) return given;
  const std::string share = ros::package::getPath(package);
  if (share.empty())
    throw std::runtime_error("package " + package + " not found (source devel/setup.bash)");
  return share + "/config/" + file;
}

// mkdir -p: --output results/2026-12-24/run1 on a fresh machine needs its parents too.
void makeDirectory(const std::string& path) {
  for (std::size_t slash = path.find('/', 1);; slash = path.find('/', slash + 1)) {
    const std::string prefix = path.substr(0, slash);
    if (!prefix.empty() && ::mkdir(prefix.c_str(), 0755) != 0 && errno != EEXIST)
      throw std::runtime_error(prefix + ": cannot create folder: " + std::strerror(errno));
    if (slash == std::string::npos) break;
  }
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

/// The base_link positions [m] (map frame) the pose graph gave the session's sweeps, one per
/// sweep: `t,x,y,z` (score_map reads it like registrations.csv).
std::string sweepPosesCsv(const mm::SessionOptimisation& r) {
  std::ostringstream csv;
  csv << "t,x,y,z\n" << std::setprecision(17);
  for (std::size_t i = 0; i < r.stamps_s.size(); ++i) {
    const Eigen::Vector3d p = r.corrected_poses[i].translation();
    csv << r.stamps_s[i] << ',' << p.x() << ',' << p.y() << ',' << p.z() << '\n';
  }
  return csv.str();
}

/// The summary line of the session's pose graph (or why the online map was kept).
std::string describeOptimisation(const mm::SessionOptimisation& r) {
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

}  // namespace

BagSession::BagSession(const ProcessOptions& options)
    : o_(options), in_(options.inputs), wall_start_(std::chrono::steady_clock::now()) {
  registrations_csv_ << "t,x,y,z,cov_xx,cov_xy,cov_xz,cov_yy,cov_yz,cov_zz\n"
                     << std::setprecision(17);
}

ProcessSummary BagSession::run() {
  openInput();
  planInputs();
  buildFilters();
  buildLaser();
  buildMap();
  // Rays without return are evidence for the map's P(dynamic) only (the output bag holds the
  // sweeps alone): not made when nothing uses them.
  if (assembler_)
    assembler_->setNoReturnRaysWanted(maintainer_ &&
                                      maintainer_->params().dynamic.use_no_return_rays);
  anchorContinuedMap();
  openOutputs();
  try {
    ProcessSummary summary = passAndWriteResults();
    writeManifest(true, "");
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
    std::ostringstream timing;
    timing << std::setprecision(3) << "process_bag: " << bag_duration_ << " s of bag in " << wall
           << " s (" << bag_duration_ / wall << "x real time)\n";
    std::cerr << timing.str();
    return summary;
  } catch (const std::exception& e) {
    abandonOutputBag();
    try {
      writeManifest(false, e.what());
    } catch (const std::exception&) {
      // The disk that failed the run may refuse this too: the manifest of the start stays.
    }
    throw;
  }
}

ProcessSummary BagSession::passAndWriteResults() {
  passOverBag();
  // The bags' indexes (~56 B per message read or written: 150 MB each way for a 2 h bag) are not
  // needed by the evaluation, whose series are the peak of a long bag's memory.
  input_.close();
  closeOutputBag();
  for (Filter& f : filters_) f.trajectory.shrinkToFit();
  for (ae::Trajectory* t : {&truth_odometry_, &prism_, &gps_}) t->shrinkToFit();
  checkFilters();
  // The estimates' files (text of every sample: ~6 of a 600 s session's 15 s) are written on a
  // second thread while the evaluation reads the same, now unchanging, trajectories.
  std::future<void> trajectories_written =
      std::async(std::launch::async, [this] { writeTrajectories(); });
  const ae::Trajectory truth = truthTrajectory();
  moveGpsToBaseLink(truth);
  ProcessSummary summary;
  std::ostringstream md;
  md << std::setprecision(4);
  md << "# Session " << o_.output_dir.substr(o_.output_dir.find_last_of('/') + 1) << "\n\n"
     << "Input: `" << o_.input_bag << "`, " << bag_duration_ << " s, " << messages_
     << " messages.\n\n";
  for (const std::string& note : notes_) md << note << "\n\n";
  md << estimatorsMarkdown(&summary) << truthMarkdown(truth, summary)
     << gpsAgreementMarkdown(truth, summary) << laserMarkdown() << writeMapAndDescribe();
  trajectories_written.get();  // rethrows a failed write
  ae::writeFileAtomically(outputFile("summary.md"), md.str());
  summary.markdown = md.str();
  return summary;
}

// ---- Set-up.

void BagSession::openInput() {
  try {
    input_.open(o_.input_bag, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(asv_common::bagReadError("cannot read bag", o_.input_bag, e.what()));
  }
  rosbag::View all(input_);
  for (const rosbag::ConnectionInfo* c : all.getConnections()) topics_.insert(c->topic);
}

void BagSession::planInputs() {
  auto require = [&](const std::string& topic, const std::string& key, const std::string& why) {
    if (topic.empty() || !topics_.count(topic))
      throw std::runtime_error(o_.input_bag + " has no " + (topic.empty() ? key : topic) +
                               " messages (" + why + "; the topic is " + key +
                               " in the headless YAML)");
  };
  require(in_.imu, "inputs.imu", "every estimator predicts with the IMU");
  require(in_.gps, "inputs.gps", "every estimator needs GPS");
  if (o_.laser_enabled) {
    const std::string why = "laser.enabled is true; set it false to process without the laser";
    require(in_.laser_scan, "inputs.laser_scan", why);
    require(in_.laser_encoder, "inputs.laser_encoder", why);
  }
  // Without thruster commands the model-based filters estimate the thrust as an unknown force
  // (model.thrust_commands false, asv_estimation/boat_model.h) instead of being left out.
  if (in_.thrusters.empty() || !topics_.count(in_.thrusters)) {
    overrides_.no_thrust_commands = true;
    notes_.push_back("No thruster commands (" +
                     (in_.thrusters.empty() ? std::string("inputs.thrusters is empty")
                                            : in_.thrusters + " is not in the bag") +
                     "): MB3D and MBCF estimate the thrust as an unknown force "
                     "(model.thrust_commands false).");
  }
  if (in_.datum == "first_fix") {
    if (!firstFix(&input_, in_.gps, &overrides_.datum_latitude_deg, &overrides_.datum_longitude_deg,
                  &overrides_.datum_height_m))
      throw std::runtime_error(o_.input_bag + ": no fix with a solution on " + in_.gps +
                               " (inputs.datum is first_fix)");
    overrides_.datum_given = true;
    std::ostringstream note;
    note << std::setprecision(10)
         << "Datum (local ENU) at the first fix: " << overrides_.datum_latitude_deg << " deg, "
         << overrides_.datum_longitude_deg << " deg, " << overrides_.datum_height_m
         << " m (inputs.datum first_fix).";
    notes_.push_back(note.str());
  }
  readMounts(&input_, in_, topics_, &mounts_);
}

void BagSession::buildFilters() {
  const asv_estimation::EstimatorAdapter::MountLookup lookup = mounts_.lookup.asLookup();
  for (const std::string& name : o_.filters) {
    const std::string given =
        name == "ic" ? o_.ic_config : (name == "mb3d" ? o_.mb3d_config : o_.mbcf_config);
    const std::string path = defaultConfig(given, "asv_estimation", name + ".yaml");
    Filter f;
    f.name = name;
    f.adapter.reset(new asv_estimation::EstimatorAdapter(name, path, lookup, overrides_));
    f.trajectory = ae::Trajectory(name);
    f.fed_by_map = o_.map_enabled && o_.map_feedback && f.adapter->usesMapFixes();
    const bool copy = f.fed_by_map && o_.compare_without_map;
    filters_.push_back(std::move(f));
    if (copy) {
      Filter own;
      own.name = name + "_own";
      own.adapter.reset(new asv_estimation::EstimatorAdapter(name, path, lookup, overrides_));
      own.trajectory = ae::Trajectory(own.name);
      own.without_map = true;
      filters_.push_back(std::move(own));
    }
  }
  for (Filter& f : filters_)
    if (f.name == o_.pose_source) pose_source_ = &f;
  if (filters_.empty()) throw std::runtime_error("no filter selected (filters is empty)");
  base_frame_ = filters_.front().adapter->output().base_frame_id;
  const asv_estimation::EstimatorAdapter& converter = *filters_.front().adapter;
  heading_source_ =
      decideHeadingSource(&input_, in_, topics_, mounts_.lookup, base_frame_,
                          [&](const sensor_msgs::NavSatFix& fix, Eigen::Vector3d* enu) {
                            return converter.worldPosition(fix, enu);
                          });
  if (!heading_source_.note.empty()) notes_.push_back(heading_source_.note);
  for (const std::string& note : notes_) std::cerr << "process_bag: " << note << "\n";
}

void BagSession::buildLaser() {
  if (!o_.laser_enabled) return;
  asv_common::StrictConfig c = asv_common::StrictConfig::fromFile(
      defaultConfig(o_.assembler_config, "asv_laser_assembler", "assembler.yaml"));
  const la::AssemblerConfig config = la::readAssemblerConfig(&c);
  laser_frames_ = la::readNodeOptions(&c);
  c.finish();
  assembler_.reset(new la::LaserAssembler(config));
  if (!laser_frames_.mount_from_tf) return;
  Eigen::Quaterniond q;
  Eigen::Vector3d t;
  std::string error;
  if (!mounts_.lookup.lookup(laser_frames_.base_frame, laser_frames_.mount_frame, &q, &t, &error))
    throw std::runtime_error("the static transforms (bag, inputs.static_transforms) have no " +
                             laser_frames_.base_frame + " -> " + laser_frames_.mount_frame +
                             " (the laser mounting): " + error);
  Eigen::Isometry3d base_to_mount = Eigen::Isometry3d::Identity();
  base_to_mount.linear() = q.normalized().toRotationMatrix();
  base_to_mount.translation() = t;
  assembler_->setBaseToMount(base_to_mount);
}

void BagSession::buildMap() {
  if (!o_.map_enabled) return;
  asv_common::StrictConfig c = asv_common::StrictConfig::fromFile(
      defaultConfig(o_.map_config, "asv_map_maintenance", "map_maintenance.yaml"));
  const mm::MapMaintenanceParams params = mm::readParams(&c);
  mm::readNodeParams(&c);  // the node's keys are valid here too, but unused without a node
  c.finish();
  maintainer_.reset(new mm::MapMaintainer(params));
  if (!o_.previous_map.empty()) maintainer_->loadMap(o_.previous_map);  // throws naming the file
}

// The anchor of a continued map: asv_map_anchoring's sidecar when it exists, else the GPS-offset
// statistics (the map was built from GPS-based poses). A new map is anchored when it starts.
void BagSession::anchorContinuedMap() {
  if (!maintainer_ || o_.previous_map.empty()) return;
  const std::string anchor_path = asv_map_anchoring::anchorSidecarPath(o_.previous_map);
  struct stat st;
  if (::stat(anchor_path.c_str(), &st) != 0) {
    for (Filter& f : filters_)
      if (f.fed_by_map) f.adapter->setMapOffsetPriorFromGpsStatistics();
    anchor_note_ = "no anchor file beside the map (" + anchor_path +
                   "): its offset taken as uncertain as the GPS offset";
    return;
  }
  const asv_map_anchoring::AnchorRecord anchor =
      readMapAnchor(anchor_path, laser_frames_.fixed_frame, filters_.front().adapter->output());
  for (Filter& f : filters_)
    if (f.fed_by_map) f.adapter->setMapOffsetPrior(anchor.anchor_m, anchor.covariance_m2);
  std::ostringstream note;
  note << std::setprecision(3) << "anchor from `" << anchor_path << "`: (" << anchor.anchor_m.x()
       << ", " << anchor.anchor_m.y() << ", " << anchor.anchor_m.z() << ") m, std ("
       << std::sqrt(anchor.covariance_m2(0, 0)) << ", " << std::sqrt(anchor.covariance_m2(1, 1))
       << ", " << std::sqrt(anchor.covariance_m2(2, 2)) << ") m";
  anchor_note_ = note.str();
}

void BagSession::openOutputs() {
  makeDirectory(o_.output_dir);
  writeManifest(false, "");  // before anything else: a run killed from here on says so
  makeDirectory(o_.output_dir + "/trajectories");
  bag_path_ = o_.output_dir + "/output.bag";
  bag_tmp_ = bag_path_ + ".partial";
  if (!o_.write_bag) return;
  std::unique_ptr<rosbag::Bag> bag(new rosbag::Bag);
  try {
    bag->open(bag_tmp_, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    bag.release();  // see abandonOutputBag
    throw std::runtime_error(bag_tmp_ + ": cannot create the output bag: " + e.what());
  }
  // Serialised and written on a thread of its own (rosbag writes every record unbuffered).
  output_.reset(new AsyncBagWriter(std::move(bag), kWriteQueueBytes));
}

// A write that failed on the writer thread surfaces at the next write (or at closeOutputBag),
// with the reason read there: the run fails as if this write had.
template <class Message>
void BagSession::writeOutput(const std::string& topic, const ros::Time& stamp,
                             const boost::shared_ptr<Message>& msg) {
  try {
    output_->write<typename std::remove_const<Message>::type>(topic, stamp, msg);
  } catch (const AsyncBagWriter::WriteFailed& e) {
    failOutputBag(e.what());
  }
}

void BagSession::failOutputBag(const std::string& reason) {
  abandonOutputBag();
  throw std::runtime_error(bag_tmp_ + ": cannot write the output bag (" + reason +
                           "; is the disk full?): removed");
}

// ---- The pass over the bag, in the bag's (record-time) order.

void BagSession::passOverBag() {
  rosbag::View view(input_);
  bag_start_ = view.getBeginTime().toSec();
  bag_duration_ = std::max(1e-9, view.getEndTime().toSec() - bag_start_);
  last_report_ = std::chrono::steady_clock::now();
  if (o_.write_bag && !mounts_.configured.transforms.empty())
    writeOutput("/tf_static", view.getBeginTime(),
                boost::make_shared<const tf2_msgs::TFMessage>(mounts_.configured));
  {
    // Read and deserialised on a thread of its own, dispatched here in the bag's order; what the
    // reader throws comes out of next(). Joined on every way out, this thread's throws included.
    BagReadAhead input(
        &view, [this](const rosbag::MessageInstance& m) { return decode(m); }, kReadAheadBytes);
    ReadMessage m;
    while (input.next(&m)) {
      ++messages_;
      dispatch(m);
      const double bag_time = m.time.toSec();
      if (o_.write_bag && bag_time - last_status_time_ >= 1.0) {
        last_status_time_ = bag_time;
        for (Filter& f : filters_)
          if (!f.without_map)
            writeOutput("/" + f.name + "/status", m.time, f.adapter->status(m.time));
      }
      if (o_.show_progress && messages_ % 2000 == 0) reportProgress(bag_time);
    }
  }
  for (Filter& f : filters_) {
    f.adapter->flush();
    drain(f);
  }
  releaseScans(true);
  if (assembler_) {
    assembler_->flush();
    processSweeps();
  }
  if (o_.show_progress) std::fprintf(stderr, "\n");
}

// On the reader thread: the topics and types dispatch() handles, by what the set-up fixed (the
// topics, the heading source, whether there is a laser), never by the pass's state.
ReadMessage BagSession::decode(const rosbag::MessageInstance& m) const {
  ReadMessage r;
  r.time = m.getTime();
  const std::string& topic = m.getTopic();
  if (topic == in_.imu) {
    instantiateAs<sensor_msgs::Imu>(m, kImu, &r);
  } else if (topic == in_.gps) {
    instantiateAs<sensor_msgs::NavSatFix>(m, kGps, &r);
  } else if (topic == in_.compass && !heading_source_.from_imu) {
    instantiateAs<asv_msgs::CompassHeading>(m, kCompass, &r);
  } else if (topic == in_.thrusters) {
    instantiateAs<asv_msgs::ThrusterCommand>(m, kThrusters, &r);
  } else if (topic == in_.laser_encoder && assembler_) {
    instantiateAs<asv_msgs::EncoderAngle>(m, kEncoder, &r);
  } else if (topic == in_.laser_scan && assembler_) {
    instantiateAs<sensor_msgs::LaserScan>(m, kScan, &r);
  } else if (topic == in_.truth_odometry) {
    instantiateAs<nav_msgs::Odometry>(m, kTruthOdometry, &r);
  } else if (topic == in_.truth_prism) {
    instantiateAs<geometry_msgs::PointStamped>(m, kTruthPrism, &r);
  } else if (topic == in_.tf_static && o_.write_bag) {
    instantiateAs<tf2_msgs::TFMessage>(m, kTfStatic, &r);
  }
  return r;
}

void BagSession::dispatch(const ReadMessage& m) {
  switch (m.kind) {
    case kImu:
      onImu(*as<sensor_msgs::Imu>(m));
      break;
    case kGps:
      onGps(*as<sensor_msgs::NavSatFix>(m));
      break;
    case kCompass:
      for (Filter& f : filters_) {
        f.adapter->onCompass(*as<asv_msgs::CompassHeading>(m));
        drain(f);
      }
      break;
    case kThrusters:
      for (Filter& f : filters_) f.adapter->onThrust(*as<asv_msgs::ThrusterCommand>(m));
      break;
    case kEncoder: {
      const auto msg = as<asv_msgs::EncoderAngle>(m);
      assembler_->addEncoderSample(msg->header.stamp.toSec(), msg->angle);
      break;
    }
    case kScan:
      pending_scans_.push_back(as<sensor_msgs::LaserScan>(m));
      releaseScans(false);
      break;
    case kTruthOdometry: {
      const auto msg = as<nav_msgs::Odometry>(m);
      truth_odometry_.append(ae::trajectorySampleFromOdometry(*msg));
      if (o_.write_bag) writeOutput(in_.truth_odometry, m.time, msg);
      break;
    }
    case kTruthPrism: {
      const auto msg = as<geometry_msgs::PointStamped>(m);
      ae::TrajectorySample s;
      s.t = msg->header.stamp.toSec();
      s.position = Eigen::Vector3d(msg->point.x, msg->point.y, msg->point.z);
      prism_.append(s);
      if (o_.write_bag) writeOutput(in_.truth_prism, m.time, msg);
      break;
    }
    case kTfStatic:
      writeOutput("/tf_static", m.time, as<tf2_msgs::TFMessage>(m));
      break;
    default:
      break;
  }
}

void BagSession::onImu(const sensor_msgs::Imu& msg) {
  // Without a compass the heading comes from the IMU's orientation (inputs.heading).
  asv_msgs::CompassHeading heading;
  const bool with_heading =
      heading_source_.from_imu &&
      msg.header.stamp.toSec() - last_imu_heading_t_ >= in_.imu_heading_period_s &&
      headingFromImu(msg, heading_source_, base_frame_, &heading);
  if (with_heading) last_imu_heading_t_ = msg.header.stamp.toSec();
  for (Filter& f : filters_) {
    f.adapter->onImu(msg);
    if (with_heading) f.adapter->onCompass(heading);
    drain(f);
  }
}

void BagSession::onGps(const sensor_msgs::NavSatFix& msg) {
  Eigen::Vector3d enu;
  if (msg.status.status >= sensor_msgs::NavSatStatus::STATUS_FIX &&
      filters_.front().adapter->worldPosition(msg, &enu)) {
    ae::TrajectorySample s;
    s.t = msg.header.stamp.toSec();
    s.position = enu;
    gps_.append(s);
    if (gps_frame_.empty()) gps_frame_ = bareFrame(msg.header.frame_id);
  }
  for (Filter& f : filters_) {
    f.adapter->onGps(msg);
    drain(f);
  }
}

void BagSession::drain(Filter& f) {
  while (nav_msgs::OdometryPtr odom = f.adapter->takeOdometry()) {
    ++f.odometry_count;
    const ae::TrajectorySample s = ae::trajectorySampleFromOdometry(*odom);
    f.trajectory.append(s);
    if (f.fed_by_map && s.t >= f.last_offset_t + 1.0) recordOffsets(&f, s.t);
    if (f.without_map) continue;
    if (o_.write_bag) writeOutput("/" + f.name + "/odometry", odom->header.stamp, odom);
    if (&f != pose_source_) continue;
    if (o_.write_bag) writePoseSourceTf(*odom, s.position);
    if (assembler_) assembler_->addPoseSample(s.t, s.position, s.attitude);
    newest_pose_time_ = s.t;
    releaseScans(false);
  }
}

void BagSession::writePoseSourceTf(const nav_msgs::Odometry& odom, const Eigen::Vector3d& p) {
  const boost::shared_ptr<tf2_msgs::TFMessage> tf = boost::make_shared<tf2_msgs::TFMessage>();
  geometry_msgs::TransformStamped t;
  t.header = odom.header;
  t.child_frame_id = odom.child_frame_id;
  t.transform.translation.x = p.x();
  t.transform.translation.y = p.y();
  t.transform.translation.z = p.z();
  t.transform.rotation = odom.pose.pose.orientation;
  tf->transforms.push_back(t);
  writeOutput("/tf", odom.header.stamp, tf);
}

// The filter's online GPS offset and map offset (ENU), 1 Hz, in the columns of
// asv_map_anchoring's states CSV so that plot_offsets.py draws either.
void BagSession::recordOffsets(Filter* f, double t) {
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
}

// A scan is assembled once the pose source has passed its last beam by the margin (each beam is
// posed at its own time); at the end of the bag, all that remain.
void BagSession::releaseScans(bool all) {
  if (!assembler_) return;
  while (!pending_scans_.empty()) {
    const sensor_msgs::LaserScan& scan = *pending_scans_.front();
    const double scan_end =
        scan.header.stamp.toSec() + scan.time_increment * static_cast<double>(scan.ranges.size());
    if (!all && !(scan_end + o_.scan_pose_margin_s <= newest_pose_time_)) break;
    assembler_->addScan(la::toScanView(scan));
    pending_scans_.pop_front();
    processSweeps();
  }
}

void BagSession::processSweeps() {
  for (la::Sweep& sweep : assembler_->takeSweeps()) {
    processSweep(sweep);
    assembler_->recycle(std::move(sweep));  // its storage refilled by a later sweep
  }
}

void BagSession::processSweep(la::Sweep& sweep) {
  ++sweeps_;
  sweep_points_ += sweep.points.size();
  const sensor_msgs::PointCloud2Ptr cloud = la::toPointCloud2(sweep, laser_frames_.fixed_frame);
  if (o_.write_bag && o_.bag_sweeps) writeOutput("/laser/sweep", cloud->header.stamp, cloud);
  if (!maintainer_) return;
  mm::Sweep map_sweep;
  std::string error;
  ae::TrajectorySample prior;
  if (!mm::sweepFromCloud(*cloud, &map_sweep, &error) ||
      !mm::addNoReturnFromCloud(*la::noReturnToPointCloud2(sweep, laser_frames_.fixed_frame),
                                &map_sweep, &error) ||
      !pose_source_->trajectory.interpolate(map_sweep.stamp_s, 0.5, &prior)) {
    ++sweeps_refused_;
    return;
  }
  const Eigen::Isometry3d prior_pose = isometryOf(prior);  // the sweep was assembled with it
  if (pose_source_->fed_by_map) {
    // The estimator carries the map's offset and fuses the registrations: the correction from
    // its world frame to the map's is its offset estimate, not the maintainer's last
    // registration, which the estimator has already absorbed.
    Eigen::Vector3d offset_enu = Eigen::Vector3d::Zero();
    pose_source_->adapter->mapOffsetEnu(&offset_enu);  // zero until the map is anchored
    maintainer_->correctPoseByOffset(offset_enu, prior_pose);
  }
  const mm::SweepOutcome out = maintainer_->processSweep(std::move(map_sweep), prior_pose);
  if (!out.processed) {
    ++sweeps_refused_;
    ++rejection_reasons_["refused: " + out.error];
  } else if (out.map_initialised) {
    map_started_at_s_ = cloud->header.stamp.toSec();
    for (Filter& f : filters_)
      if (f.fed_by_map) f.adapter->anchorMapToEstimateOf(pose_source_->adapter->filter());
  } else if (!out.registration.accepted) {
    ++registrations_rejected_;
    if (out.extended_unregistered) ++sweeps_extending_;
    ++rejection_reasons_[rejectionKind(out.registration.reason)];
  } else {
    fuseRegistration(out, cloud->header.stamp);
  }
}

void BagSession::fuseRegistration(const mm::SweepOutcome& out, const ros::Time& stamp) {
  ++registrations_accepted_;
  icp_correction_m_.push_back(out.registration.correction_translation_m);
  const Eigen::Vector3d p = out.corrected_pose.translation();
  const auto& c = out.registration.covariance;  // translation block first
  registrations_csv_ << stamp.toSec() << ',' << p.x() << ',' << p.y() << ',' << p.z() << ','
                     << c(0, 0) << ',' << c(0, 1) << ',' << c(0, 2) << ',' << c(1, 1) << ','
                     << c(1, 2) << ',' << c(2, 2) << '\n';
  const auto icp = boost::make_shared<const nav_msgs::Odometry>(
      mm::registrationOdometry(out, stamp, laser_frames_.fixed_frame, laser_frames_.base_frame));
  // Fused at once: the filters are ahead of the sweep's stamp, and bridge the delay.
  for (Filter& f : filters_)
    if (f.fed_by_map) f.adapter->onMapFix(*icp);
  if (o_.write_bag) writeOutput("/icp_odom", icp->header.stamp, icp);
}

void BagSession::reportProgress(double bag_time) {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_report_ <= std::chrono::seconds(1)) return;
  last_report_ = now;
  const double wall = std::chrono::duration<double>(now - wall_start_).count();
  const double done = (bag_time - bag_start_) / bag_duration_;
  const double rate = (bag_time - bag_start_) / std::max(1e-9, wall);
  std::fprintf(stderr, "\rprocess_bag: %5.1f%%  %.0f/%.0f s of bag  %.1fx real time  %.0f s left ",
               100.0 * done, bag_time - bag_start_, bag_duration_, rate,
               (bag_duration_ - (bag_time - bag_start_)) / std::max(1e-9, rate));
}

// ---- Results.

void BagSession::checkFilters() const {
  for (const Filter& f : filters_) {
    if (!f.adapter->mounted())
      throw std::runtime_error(f.name + ": a sensor mounting is missing from the static " +
                               "transforms (the bag's " + in_.tf_static +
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
  }
}

void BagSession::writeTrajectories() {
  for (const Filter& f : filters_) {
    ae::writeTum(outputFile("trajectories/" + f.name + ".tum"), f.trajectory);
    ae::writeTrajectoryCsv(outputFile("trajectories/" + f.name + ".csv"), f.trajectory);
    if (f.fed_by_map)
      ae::writeFileAtomically(outputFile("online_offsets_" + f.name + ".csv"), f.offsets.str());
  }
}

// Called once, after the pass: the odometry truth is handed over, not copied (~70 MB for 2 h).
ae::Trajectory BagSession::truthTrajectory() {
  if (o_.truth_source == "odometry") return std::move(truth_odometry_);
  if (o_.truth_source == "prism")
    return ae::mountedPointToBaseLink(prism_, o_.prism_lever_arm, &pose_source_->trajectory, false,
                                      ae::AlignmentOptions());
  return ae::Trajectory("ground_truth");
}

// The GPS baseline is judged at base_link, where the truth and the estimates are: the antenna
// track moved by its mounting with the truth's attitude (a prism truth has none: the pose
// source's attitude then). At the antenna it would carry the lever arm as error.
void BagSession::moveGpsToBaseLink(const ae::Trajectory& truth) {
  if (gps_.empty()) return;
  Eigen::Quaterniond q_base_antenna;
  Eigen::Vector3d lever_base;
  std::string error;
  if (!mounts_.lookup.lookup(base_frame_, gps_frame_, &q_base_antenna, &lever_base, &error))
    throw std::runtime_error("the static transforms have no mounting of the GPS antenna (" + error +
                             ")");
  const bool truth_has_attitude = !truth.empty() && truth.samples().front().has_attitude;
  const ae::Trajectory* attitude =
      truth_has_attitude ? &truth : (pose_source_ ? &pose_source_->trajectory : nullptr);
  gps_ = ae::mountedPointToBaseLink(gps_, lever_base, attitude, attitude != nullptr,
                                    ae::AlignmentOptions());
  ae::writeTum(outputFile("trajectories/gps.tum"), gps_);
  ae::writeTrajectoryCsv(outputFile("trajectories/gps.csv"), gps_);
}

std::string BagSession::estimatorsMarkdown(ProcessSummary* summary) const {
  std::ostringstream md, divergence_notes, refusal_notes;
  md << std::setprecision(4)
     << "## Estimators\n\n| filter | odometry messages | IMU/GPS/compass accepted | "
        "rejected (invalid / out of order / gate) | diverged (reset) |\n|---|---|---|---|---|\n";
  for (const Filter& f : filters_) {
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
    summary->diverged_filters.push_back(f.name);
    for (const auto& d : est.divergenceLog())
      divergence_notes << "- " << f.name << " diverged " << std::fixed << std::setprecision(2)
                       << d.stamp - bag_start_ << std::defaultfloat << std::setprecision(4)
                       << " s into the bag: " << d.reason << "\n";
  }
  if (!refusal_notes.str().empty()) md << "\n" << refusal_notes.str();
  if (!summary->diverged_filters.empty())
    md << "\n**Diverged** (reset each time; their errors below are not results; the first "
       << asv_estimation::Estimator::kDivergencesLogged << " of each):\n"
       << divergence_notes.str();
  return md.str();
}

std::string BagSession::truthMarkdown(const ae::Trajectory& truth,
                                      const ProcessSummary& summary) const {
  if (truth.empty()) return "";
  ae::TrajectoryRefs estimates;
  for (const Filter& f : filters_) estimates.emplace(f.name, &f.trajectory);
  ae::EvaluationOptions eval;
  eval.discontinuity_period = o_.discontinuity_period_s;
  const ae::EvaluationReport report = ae::evaluate(truth, gps_, estimates, eval);
  ae::writeTum(outputFile("trajectories/ground_truth.tum"), truth);
  ae::writeTrajectoryCsv(outputFile("trajectories/ground_truth.csv"), truth);
  report.writeCsv(outputFile("metrics.csv"));
  ae::writeFileAtomically(outputFile("evaluation.md"), "# Evaluation\n\n" + report.toMarkdown());
  std::ostringstream md;
  md << std::setprecision(4) << "\n## Against ground truth (" << o_.truth_source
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
  return md.str();
}

std::string BagSession::gpsAgreementMarkdown(const ae::Trajectory& truth,
                                             const ProcessSummary& summary) const {
  if (!truth.empty() || gps_.samples().size() < 3) return "";
  ae::TrajectoryRefs estimates;
  for (const Filter& f : filters_)
    if (std::find(summary.diverged_filters.begin(), summary.diverged_filters.end(), f.name) ==
        summary.diverged_filters.end())
      estimates.emplace(f.name, &f.trajectory);
  const ae::GpsAgreement agreement = ae::agreementWithGps(gps_, estimates);
  std::ostringstream md;
  md << std::setprecision(4)
     << "\n## Without ground truth: next to the GPS fixes\n\nDistance to the fixes (at base_"
        "link; their noise is in it) and Eq. 7-8 on the fixes' median interval, "
     << agreement.period_s << " s (diverged filters left out):\n\n"
     << agreement.toMarkdown();
  return md.str();
}

std::string BagSession::laserMarkdown() const {
  if (!assembler_) return "";
  const la::AssemblerCounters& c = assembler_->counters();
  std::ostringstream md;
  md << std::setprecision(4) << "\n## Laser\n\n"
     << c.scans_processed << " of " << c.scans_received << " scans assembled into " << sweeps_
     << " sweeps (" << sweep_points_ << " points); beams dropped: " << c.beams_out_of_range
     << " out of range, " << c.beams_no_encoder << " without encoder, " << c.beams_no_pose
     << " without pose.\n";
  return md.str();
}

// map.pcd (+ static, dynamic), registrations.csv, map_started_at.txt, sweep_poses.csv (pose
// graph), and the summary's map section.
std::string BagSession::writeMapAndDescribe() const {
  if (!maintainer_) return "";
  // The session's sweep poses optimised together and the map rebuilt at them (pose_graph).
  std::string pose_graph_line;
  if (maintainer_->params().pose_graph.enabled) {
    const mm::SessionOptimisation graph = maintainer_->optimiseSession();
    pose_graph_line = describeOptimisation(graph);
    if (graph.optimised)
      ae::writeFileAtomically(outputFile("sweep_poses.csv"), sweepPosesCsv(graph));
  }
  const mm::PointMap& map = maintainer_->map();
  const auto static_idx = map.staticIndices();
  const auto dynamic_idx = map.dynamicIndices();
  mm::saveMap(map, outputFile("map.pcd"));
  ae::writeFileAtomically(outputFile("registrations.csv"), registrations_csv_.str());
  if (std::isfinite(map_started_at_s_)) {
    std::ostringstream started;
    started << std::setprecision(17) << map_started_at_s_ << '\n';
    ae::writeFileAtomically(outputFile("map_started_at.txt"), started.str());
  }
  mm::saveMap(map, outputFile("map_static.pcd"), &static_idx);
  mm::saveMap(map, outputFile("map_dynamic.pcd"), &dynamic_idx);
  std::ostringstream md;
  md << std::setprecision(4) << "\n## Map\n\n"
     << map.size() << " points (" << static_idx.size() << " static, " << dynamic_idx.size()
     << " dynamic, " << map.size() - static_idx.size() - dynamic_idx.size()
     << " unknown: not re-observed enough to say)"
     << (o_.previous_map.empty() ? ", new map" : ", continued from `" + o_.previous_map + "`")
     << "; registrations: " << registrations_accepted_ << " accepted, " << registrations_rejected_
     << " rejected (" << sweeps_extending_ << " of them, on unmapped shore, extended the map at "
     << "the prior pose), " << sweeps_refused_ << " sweeps refused";
  if (!icp_correction_m_.empty())
    md << "; median correction " << ae::quantile(icp_correction_m_, 0.5) << " m";
  md << ".\n";
  for (const auto& r : rejection_reasons_) md << "- " << r.second << " x " << r.first << "\n";
  if (!pose_graph_line.empty()) md << "\n" << pose_graph_line << "\n";
  md << mapFixesMarkdown();
  return md.str();
}

std::string BagSession::mapFixesMarkdown() const {
  std::ostringstream fed;
  for (const Filter& f : filters_) {
    if (!f.fed_by_map) continue;
    const auto& c = f.adapter->filter().counters(asv_estimation::Sensor::kMapFix);
    fed << (fed.tellp() > 0 ? ", " : " ") << f.name << " " << c.accepted << " fused, "
        << c.rejected_gate << " gated, " << (c.rejected_invalid + c.rejected_out_of_order)
        << " refused";
  }
  if (fed.tellp() == 0)
    return "\nMap fixes: none (map.feedback false, or no filter with a map-offset state).\n";
  return "\nMap fixes (accepted registrations fused online; " + anchor_note_ + "):" + fed.str() +
         ".\n";
}

void BagSession::closeOutputBag() {
  if (!output_) return;
  try {
    output_->close();  // the queued messages, then the index: the disk may fill here too
  } catch (const AsyncBagWriter::WriteFailed& e) {
    failOutputBag(e.what());
  } catch (const rosbag::BagException& e) {
    const std::string reason = e.what();
    abandonOutputBag();
    throw std::runtime_error(bag_tmp_ + ": cannot write the output bag's index (" + reason +
                             "; is the disk full?): removed");
  }
  output_.reset();
  if (std::rename(bag_tmp_.c_str(), bag_path_.c_str()) != 0)
    throw std::runtime_error(bag_path_ +
                             ": cannot move the output bag into place: " + std::strerror(errno));
  written_.insert("output.bag");
}

// A rosbag::Bag that failed to write throws again from its destructor (close() writes the index),
// which would terminate the process: the writer releases it unclosed on purpose (the process ends
// soon; its descriptor goes with it) and the partial file is removed so that it cannot fill the
// disk or be taken for a result.
void BagSession::abandonOutputBag() {
  if (!output_) return;
  output_->abandon();  // the writer thread joined, the bag released unclosed
  output_.reset();
  // Truncated first: the blocks of a file still open are freed only then, and the manifest that
  // says why the run failed needs them on a full disk.
  if (::truncate(bag_tmp_.c_str(), 0) != 0) {
    // Nothing more to free; the unlink below still removes the name.
  }
  ::unlink(bag_tmp_.c_str());
}

std::string BagSession::outputFile(const std::string& relative) const {
  written_.insert(relative);
  return o_.output_dir + "/" + relative;
}

// manifest.yaml says whether the folder holds one whole run: written first (complete: false) so
// that a run killed at any point leaves a folder that says so, rewritten at the end with the
// files of the run (a re-run into a used folder may leave older ones beside them).
void BagSession::writeManifest(bool complete, const std::string& error) const {
  auto quoted = [](const std::string& text) {
    std::string q = "\"";
    for (char c : text) {
      if (c == '"' || c == '\\') q += '\\';
      q += c == '\n' ? ' ' : c;
    }
    return q + "\"";
  };
  std::ostringstream y;
  y << "# process_bag run folder. complete: false while the run goes on, after a failure (error\n"
       "# says why) or when it was killed; true once every file listed was written.\n"
    << "complete: " << (complete ? "true" : "false") << "\n"
    << "input: " << quoted(o_.input_bag) << "\n"
    << "previous_map: " << quoted(o_.previous_map) << "\n"
    << "error: " << quoted(error) << "\n"
    << "files:" << (written_.empty() ? " []" : "") << "\n";
  for (const std::string& f : written_) y << "  - " << quoted(f) << "\n";
  ae::writeFileAtomically(o_.output_dir + "/manifest.yaml", y.str());
}

}  // namespace asv_headless
