#include "bag_input.h"

#include <asv_common/bag_errors.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include <asv_msgs/EncoderAngle.h>
#include <geometry_msgs/PointStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>
#include <tf2_msgs/TFMessage.h>

#include "asv_laser_assembler/file_io.h"
#include "asv_laser_assembler/laser_assembler.h"
#include "asv_laser_assembler/ros/conversions.h"

namespace asv_laser_assembler {

PoseSource PoseSource::parse(const std::string& text) {
  PoseSource s;
  std::string rest = text;
  const std::string flat = ":flat";
  if (rest.size() > flat.size() &&
      rest.compare(rest.size() - flat.size(), flat.size(), flat) == 0) {
    s.ignore_roll_pitch = true;
    rest = rest.substr(0, rest.size() - flat.size());
  }
  if (rest == "tf") {
    s.kind = Kind::kTf;
  } else if (rest.rfind("odom:", 0) == 0 && rest.size() > 5) {
    s.kind = Kind::kOdometryTopic;
    s.location = rest.substr(5);
    const std::size_t at = s.location.find('@');
    if (at != std::string::npos) {
      s.odometry_bag = s.location.substr(at + 1);
      s.location = s.location.substr(0, at);
      if (s.location.empty() || s.odometry_bag.empty())
        throw BagInputError("pose source '" + text + "': expected odom:<topic>@<bag>");
    }
  } else if (rest.rfind("tum:", 0) == 0 && rest.size() > 4) {
    s.kind = Kind::kTumFile;
    s.location = rest.substr(4);
  } else {
    throw BagInputError("pose source '" + text +
                        "': expected odom:<topic>[@<bag>], tf or tum:<file>, optionally + ':flat'");
  }
  return s;
}

std::string PoseSource::describe() const {
  std::string d =
      kind == Kind::kTf ? "tf" : (kind == Kind::kOdometryTopic ? "odom:" : "tum:") + location;
  if (!odometry_bag.empty()) d += " in " + odometry_bag;
  return ignore_roll_pitch ? d + " (roll/pitch ignored)" : d;
}

std::string summarise(const AssemblerCounters& c) {
  std::ostringstream s;
  s << c.scans_processed << "/" << c.scans_received
    << " scans assembled (rejected: " << c.scans_rejected_empty << " empty, "
    << c.scans_rejected_stamp << " stamp, " << c.scans_rejected_time_increment << " timing, "
    << c.scans_rejected_angles << " angles, " << c.scans_rejected_range_limits << " range limits, "
    << c.scans_rejected_intensity_size << " intensities); beams " << c.beams_total << ": "
    << c.points_assembled << " points, " << c.beams_out_of_range << " out of range ("
    << c.beams_no_return << " of them no return), " << c.beams_no_encoder << " no encoder, "
    << c.beams_encoder_stalled << " stalled, " << c.beams_encoder_too_fast << " encoder too fast, "
    << c.beams_no_pose << " no pose, " << c.beams_bad_intensity
    << " bad intensity; samples rejected: " << c.encoder_samples_rejected << " encoder, "
    << c.pose_samples_rejected << " pose; sweeps: " << c.sweeps_emitted << " emitted, "
    << c.sweeps_rejected_too_few_points << " too small, " << c.sweeps_closed_by_gap
    << " closed at an outage, " << c.sweeps_closed_too_long << " closed as too long";
  return s.str();
}

namespace {

struct PoseSample {
  double t;
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
};
using PoseSamples = std::vector<PoseSample, Eigen::aligned_allocator<PoseSample>>;

struct PrismFix {
  double t;
  Eigen::Vector3d p;
};

std::vector<PrismFix> readPrismTrack(rosbag::Bag* bag, const BagAssemblyOptions& options) {
  std::vector<PrismFix> track;
  for (const rosbag::MessageInstance& m :
       rosbag::View(*bag, rosbag::TopicQuery(options.prism_topic))) {
    const geometry_msgs::PointStampedConstPtr point = m.instantiate<geometry_msgs::PointStamped>();
    if (!point)
      throw BagInputError(options.prism_topic + " is " + m.getDataType() +
                          ", not geometry_msgs/PointStamped");
    if (point->header.frame_id != options.node_options.fixed_frame)
      throw BagInputError(options.prism_topic + ": prism in " + point->header.frame_id +
                          ", configuration expects " + options.node_options.fixed_frame);
    const PrismFix fix{point->header.stamp.toSec(),
                       Eigen::Vector3d(point->point.x, point->point.y, point->point.z)};
    if (!std::isfinite(fix.t) || !fix.p.allFinite()) continue;  // a bad fix leaves a gap
    track.push_back(fix);
  }
  if (track.empty())
    throw BagInputError(options.bag_path + ": no messages on " + options.prism_topic);
  std::stable_sort(track.begin(), track.end(),
                   [](const PrismFix& a, const PrismFix& b) { return a.t < b.t; });
  return track;
}

/// Replaces the position of every sample by the prism track's (see BagAssemblyOptions);
/// samples without a prism fix within max_gap_s on both sides are dropped.
PoseSamples withPrismPosition(const PoseSamples& samples, const std::vector<PrismFix>& track,
                              const Eigen::Vector3d& lever_base, double max_gap_s) {
  PoseSamples out;
  out.reserve(samples.size());
  for (const PoseSample& s : samples) {
    const auto after = std::lower_bound(track.begin(), track.end(), s.t,
                                        [](const PrismFix& f, double t) { return f.t < t; });
    if (after == track.end() || after == track.begin()) {
      if (after != track.end() && after->t == s.t) {
        out.push_back({s.t, after->p - s.q * lever_base, s.q});
      }
      continue;
    }
    const PrismFix& a = *(after - 1);
    const PrismFix& b = *after;
    if (s.t - a.t > max_gap_s || b.t - s.t > max_gap_s) continue;
    const double w = b.t > a.t ? (s.t - a.t) / (b.t - a.t) : 0.0;
    out.push_back({s.t, (1.0 - w) * a.p + w * b.p - s.q * lever_base, s.q});
  }
  return out;
}

void loadTf(rosbag::Bag* bag, tf2::BufferCore* buffer, bool static_only) {
  rosbag::View view(
      *bag, rosbag::TopicQuery(static_only ? std::vector<std::string>{"/tf_static"}
                                           : std::vector<std::string>{"/tf", "/tf_static"}));
  for (const rosbag::MessageInstance& m : view) {
    const tf2_msgs::TFMessageConstPtr tf = m.instantiate<tf2_msgs::TFMessage>();
    if (!tf) continue;
    const bool is_static = m.getTopic() == "/tf_static";
    for (const geometry_msgs::TransformStamped& t : tf->transforms) {
      buffer->setTransform(t, "bag", is_static);
    }
  }
}

}  // namespace

AssemblerCounters assembleBag(const BagAssemblyOptions& options,
                              const std::function<void(const Sweep&)>& on_sweep) {
  rosbag::Bag bag;
  try {
    bag.open(options.bag_path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw BagInputError(asv_common::bagReadError("cannot read bag", options.bag_path, e.what()));
  }
  LaserAssembler core(options.config);
  core.setNoReturnRaysWanted(options.no_return_rays_wanted);
  const NodeOptions& frames = options.node_options;
  const PoseSource& source = options.pose_source;

  rosbag::View scans_view(bag, rosbag::TopicQuery(options.scan_topic));
  if (scans_view.size() == 0)
    throw BagInputError(options.bag_path + ": no messages on " + options.scan_topic);
  const double t_first = scans_view.getBeginTime().toSec();
  const double t_last = scans_view.getEndTime().toSec();

  // TF: the whole bag fits in the cache (headless runs follow message stamps, not the wall clock).
  std::unique_ptr<tf2::BufferCore> tf;
  const bool need_dynamic_tf = source.kind == PoseSource::Kind::kTf;
  if (need_dynamic_tf || frames.mount_from_tf || !options.prism_topic.empty()) {
    rosbag::View all(bag);
    const double span = (all.getEndTime() - all.getBeginTime()).toSec() + 10.0;
    tf = std::make_unique<tf2::BufferCore>(ros::Duration(span));
    loadTf(&bag, tf.get(), !need_dynamic_tf);
  }
  if (frames.mount_from_tf) {
    try {
      const geometry_msgs::TransformStamped t =
          tf->lookupTransform(frames.base_frame, frames.mount_frame, ros::Time(0));
      core.setBaseToMount(toIsometry(t.transform));
    } catch (const tf2::TransformException& e) {
      throw BagInputError(options.bag_path + ": no TF " + frames.base_frame + " -> " +
                          frames.mount_frame + " in the bag (" + e.what() +
                          "); set ros.mount_from_tf: false to use the calibration");
    }
  }

  // Encoder stream.
  rosbag::View encoder_view(bag, rosbag::TopicQuery(options.encoder_topic));
  if (encoder_view.size() == 0) {
    throw BagInputError(options.bag_path + ": no messages on " + options.encoder_topic);
  }
  for (const rosbag::MessageInstance& m : encoder_view) {
    const asv_msgs::EncoderAngleConstPtr e = m.instantiate<asv_msgs::EncoderAngle>();
    if (!e)
      throw BagInputError(options.encoder_topic + " is " + m.getDataType() +
                          ", not asv_msgs/EncoderAngle");
    core.addEncoderSample(e->header.stamp.toSec(), e->angle);
  }

  // Pose stream.
  PoseSamples samples;
  switch (source.kind) {
    case PoseSource::Kind::kOdometryTopic: {
      rosbag::Bag odometry_bag;
      if (!source.odometry_bag.empty()) {
        try {
          odometry_bag.open(source.odometry_bag, rosbag::bagmode::Read);
        } catch (const rosbag::BagException& e) {
          throw BagInputError(
              asv_common::bagReadError("cannot read odometry bag", source.odometry_bag, e.what()));
        }
      }
      const std::string& odometry_path =
          source.odometry_bag.empty() ? options.bag_path : source.odometry_bag;
      rosbag::View odom_view(source.odometry_bag.empty() ? bag : odometry_bag,
                             rosbag::TopicQuery(source.location));
      if (odom_view.size() == 0)
        throw BagInputError(odometry_path + ": no messages on " + source.location);
      for (const rosbag::MessageInstance& m : odom_view) {
        const nav_msgs::OdometryConstPtr o = m.instantiate<nav_msgs::Odometry>();
        if (!o)
          throw BagInputError(source.location + " is " + m.getDataType() +
                              ", not nav_msgs/Odometry");
        if (o->header.frame_id != frames.fixed_frame || o->child_frame_id != frames.base_frame) {
          throw BagInputError(source.location + ": odometry of " + o->child_frame_id + " in " +
                              o->header.frame_id + ", configuration expects " + frames.base_frame +
                              " in " + frames.fixed_frame);
        }
        const geometry_msgs::Pose& p = o->pose.pose;
        samples.push_back({o->header.stamp.toSec(),
                           Eigen::Vector3d(p.position.x, p.position.y, p.position.z),
                           Eigen::Quaterniond(p.orientation.w, p.orientation.x, p.orientation.y,
                                              p.orientation.z)});
      }
      break;
    }
    case PoseSource::Kind::kTumFile: {
      Trajectory trajectory;
      try {
        trajectory = readTumTrajectory(source.location);
      } catch (const FileError& e) {
        throw BagInputError(e.what());
      }
      for (const TrajectorySample& s : trajectory)
        samples.push_back({s.time, s.position, s.orientation});
      break;
    }
    case PoseSource::Kind::kTf: {
      // Same sampling as the nodelet: every tf_sample_period over the scans, interpolated per beam.
      const double period = frames.tf_sample_period;
      for (double k = std::floor((t_first - 1.0) / period); k * period <= t_last + 1.0; k += 1.0) {
        try {
          const geometry_msgs::TransformStamped t =
              tf->lookupTransform(frames.fixed_frame, frames.base_frame, ros::Time(k * period));
          const Eigen::Isometry3d pose = toIsometry(t.transform);
          samples.push_back({k * period, pose.translation(), Eigen::Quaterniond(pose.linear())});
        } catch (const tf2::TransformException&) {
          // No TF there: the core counts those beams as without pose.
        }
      }
      break;
    }
  }

  // The 2D baseline knows no roll and pitch, for the prism's lever arm neither.
  if (source.ignore_roll_pitch)
    for (PoseSample& s : samples) s.q = yawOnly(s.q);
  if (!options.prism_topic.empty()) {
    Eigen::Vector3d lever_base;
    try {
      const geometry_msgs::TransformStamped t =
          tf->lookupTransform(frames.base_frame, options.prism_frame, ros::Time(0));
      lever_base = toIsometry(t.transform).translation();
    } catch (const tf2::TransformException& e) {
      throw BagInputError(options.bag_path + ": no TF " + frames.base_frame + " -> " +
                          options.prism_frame + " for the prism lever arm (" + e.what() + ")");
    }
    samples = withPrismPosition(samples, readPrismTrack(&bag, options), lever_base,
                                options.max_prism_gap_s);
  }
  for (const PoseSample& s : samples) core.addPoseSample(s.t, s.p, s.q);

  for (const rosbag::MessageInstance& m : scans_view) {
    const sensor_msgs::LaserScanConstPtr scan = m.instantiate<sensor_msgs::LaserScan>();
    if (!scan)
      throw BagInputError(options.scan_topic + " is " + m.getDataType() +
                          ", not sensor_msgs/LaserScan");
    core.addScan(toScanView(*scan));
    for (const Sweep& sweep : core.takeSweeps()) on_sweep(sweep);
  }
  core.flush();
  for (const Sweep& sweep : core.takeSweeps()) on_sweep(sweep);
  return core.counters();
}

}  // namespace asv_laser_assembler
