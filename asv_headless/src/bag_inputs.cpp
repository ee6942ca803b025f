#include "bag_inputs.h"

#include <asv_common/bag_errors.h>
#include <asv_estimation/frames.h>
#include <rosbag/view.h>

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace asv_headless {

namespace {

std::vector<std::string> bagTopics(const InputOptions& in) {
  return {in.imu,        in.gps,           in.compass,        in.thrusters,
          in.laser_scan, in.laser_encoder, in.truth_odometry, in.truth_prism,
          in.tf_static};
}

bool hasOrientation(const sensor_msgs::Imu& imu) {
  // REP-145 / sensor_msgs: orientation_covariance[0] = -1 says there is no orientation.
  const auto& q = imu.orientation;
  const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  return imu.orientation_covariance[0] != -1.0 && std::isfinite(norm) && std::abs(norm - 1.0) < 0.1;
}

Eigen::Quaterniond orientationOf(const sensor_msgs::Imu& imu) {
  return Eigen::Quaterniond(imu.orientation.w, imu.orientation.x, imu.orientation.y,
                            imu.orientation.z)
      .normalized();
}

}  // namespace

void readInputOptions(asv_common::StrictConfig* c, InputOptions* in) {
  in->imu = c->getString("inputs.imu");
  in->gps = c->getString("inputs.gps");
  in->compass = c->getString("inputs.compass");
  in->thrusters = c->getString("inputs.thrusters");
  in->laser_scan = c->getString("inputs.laser_scan");
  in->laser_encoder = c->getString("inputs.laser_encoder");
  in->truth_odometry = c->getString("inputs.truth_odometry");
  in->truth_prism = c->getString("inputs.truth_prism");
  in->tf_static = c->getString("inputs.tf_static");
  in->heading = c->getString("inputs.heading", {"auto", "compass", "imu_orientation"});
  in->imu_heading_reference =
      c->getString("inputs.imu_heading_reference", {"true_north", "magnetic", "gps_course"});
  in->imu_heading_period_s = c->getDouble("inputs.imu_heading_period_s", 0.0, 10.0);
  in->datum = c->getString("inputs.datum", {"config", "first_fix"});
  in->static_transforms = c->getStringVector("inputs.static_transforms");
  if (in->imu.empty()) c->addError("inputs.imu", "every estimator predicts with the IMU");
  if (in->gps.empty()) c->addError("inputs.gps", "every estimator needs GPS");
  if (in->heading == "compass" && in->compass.empty())
    c->addError("inputs.compass", "is empty, but inputs.heading is compass");
  for (const std::string& t : in->static_transforms) {
    try {
      parseStaticTransform(t);
    } catch (const std::exception& e) {
      c->addError("inputs.static_transforms", e.what());
    }
  }
  std::set<std::string> seen;
  for (const std::string& topic : bagTopics(*in))
    if (!topic.empty() && !seen.insert(topic).second)
      c->addError("inputs", "topic " + topic + " is given for two inputs");
}

geometry_msgs::TransformStamped parseStaticTransform(const std::string& text) {
  std::istringstream in(text);
  std::string parent, child, rest;
  double x, y, z, yaw, pitch, roll;
  if (!(in >> parent >> child >> x >> y >> z >> yaw >> pitch >> roll) || (in >> rest) ||
      !std::isfinite(x + y + z + yaw + pitch + roll))
    throw std::runtime_error("'" + text +
                             "' is not 'parent child x y z yaw pitch roll' ([m], [rad])");
  return asv_estimation::staticTransform(bareFrame(parent), bareFrame(child), x, y, z, yaw, pitch,
                                         roll);
}

std::string bareFrame(const std::string& frame) {
  return !frame.empty() && frame[0] == '/' ? frame.substr(1) : frame;
}

void readMounts(rosbag::Bag* bag, const InputOptions& inputs, const std::set<std::string>& topics,
                Mounts* mounts) {
  std::set<std::string> children;
  if (!inputs.tf_static.empty() && topics.count(inputs.tf_static)) {
    rosbag::View view(*bag, rosbag::TopicQuery(std::vector<std::string>{inputs.tf_static}));
    for (const rosbag::MessageInstance& m : view)
      if (auto t = m.instantiate<tf2_msgs::TFMessage>()) {
        mounts->lookup.add(*t);
        for (const auto& transform : t->transforms)
          children.insert(bareFrame(transform.child_frame_id));
        mounts->from_bag = true;
      }
  }
  for (const std::string& text : inputs.static_transforms) {
    geometry_msgs::TransformStamped t = parseStaticTransform(text);
    if (children.count(t.child_frame_id))
      throw std::runtime_error("frame " + t.child_frame_id + " is mounted both by the bag's " +
                               inputs.tf_static + " and by inputs.static_transforms ('" + text +
                               "'): remove one");
    t.header.stamp = bag ? rosbag::View(*bag).getBeginTime() : ros::Time();
    mounts->lookup.add(t);
    mounts->configured.transforms.push_back(t);
  }
}

bool firstFix(rosbag::Bag* bag, const std::string& topic, double* latitude_deg,
              double* longitude_deg, double* height_m) {
  rosbag::View view(*bag, rosbag::TopicQuery(std::vector<std::string>{topic}));
  for (const rosbag::MessageInstance& m : view) {
    auto fix = m.instantiate<sensor_msgs::NavSatFix>();
    if (!fix || fix->status.status < sensor_msgs::NavSatStatus::STATUS_FIX) continue;
    if (!std::isfinite(fix->latitude) || !std::isfinite(fix->longitude) ||
        !std::isfinite(fix->altitude) || std::abs(fix->latitude) > 90.0 ||
        std::abs(fix->longitude) > 360.0)
      continue;
    *latitude_deg = fix->latitude;
    *longitude_deg = fix->longitude;
    *height_m = fix->altitude;
    return true;
  }
  return false;
}

bool headingFromImu(const sensor_msgs::Imu& imu, const HeadingSource& source,
                    const std::string& base_frame, asv_msgs::CompassHeading* heading) {
  if (!hasOrientation(imu)) return false;
  const double yaw_enu =
      asv_estimation::frames::baseYawFromSensorOrientation(orientationOf(imu), source.q_base_imu) +
      source.imu_reference_yaw_rad;
  heading->header.stamp = imu.header.stamp;
  heading->header.frame_id = base_frame;
  heading->heading = std::remainder(asv_estimation::frames::enuYawFromHeading(yaw_enu), 2.0 * M_PI);
  heading->variance = 0.0;
  heading->true_north = source.imu_true_north;
  return true;
}

namespace {

asv_estimation::HeadingAlignment alignImuWithGpsCourse(rosbag::Bag* bag, const InputOptions& inputs,
                                                       const Eigen::Quaterniond& q_base_imu,
                                                       const FixToEnu& to_enu) {
  std::vector<asv_estimation::TimedPosition> fixes;
  std::vector<asv_estimation::TimedYaw> yaw;
  rosbag::View view(*bag, rosbag::TopicQuery(std::vector<std::string>{inputs.imu, inputs.gps}));
  for (const rosbag::MessageInstance& m : view) {
    if (m.getTopic() == inputs.gps) {
      auto fix = m.instantiate<sensor_msgs::NavSatFix>();
      Eigen::Vector3d enu;
      if (fix && fix->status.status >= sensor_msgs::NavSatStatus::STATUS_FIX &&
          to_enu(*fix, &enu)) {
        // position_covariance is ENU [m^2]; COVARIANCE_TYPE_UNKNOWN: the alignment's default.
        const double variance = 0.5 * (fix->position_covariance[0] + fix->position_covariance[4]);
        const bool known =
            fix->position_covariance_type != sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN &&
            std::isfinite(variance) && variance > 0.0;
        fixes.push_back(
            {fix->header.stamp.toSec(), enu.head<2>(), known ? std::sqrt(variance) : 0.0});
      }
    } else if (auto imu = m.instantiate<sensor_msgs::Imu>()) {
      if (hasOrientation(*imu))
        yaw.push_back(
            {imu->header.stamp.toSec(), asv_estimation::frames::baseYawFromSensorOrientation(
                                            orientationOf(*imu), q_base_imu)});
    }
  }
  auto byTime = [](const auto& a, const auto& b) { return a.t < b.t; };
  std::stable_sort(fixes.begin(), fixes.end(), byTime);
  std::stable_sort(yaw.begin(), yaw.end(), byTime);
  return asv_estimation::alignYawWithGpsCourse(fixes, yaw,
                                               asv_estimation::HeadingAlignmentParams());
}

}  // namespace

HeadingSource decideHeadingSource(rosbag::Bag* bag, const InputOptions& inputs,
                                  const std::set<std::string>& topics,
                                  const asv_estimation::StaticMounts& mounts,
                                  const std::string& base_frame, const FixToEnu& to_enu) {
  HeadingSource source;
  const bool have_compass = !inputs.compass.empty() && topics.count(inputs.compass);
  if (inputs.heading == "compass" || (inputs.heading == "auto" && have_compass)) {
    if (!have_compass)
      throw std::runtime_error("the bag has no " + inputs.compass +
                               " messages (inputs.heading is compass; set it to auto or "
                               "imu_orientation to take the heading from the IMU)");
    return source;
  }
  // The IMU's orientation: its frame from the first message that has one.
  std::string imu_frame;
  {
    rosbag::View view(*bag, rosbag::TopicQuery(std::vector<std::string>{inputs.imu}));
    for (const rosbag::MessageInstance& m : view) {
      auto imu = m.instantiate<sensor_msgs::Imu>();
      if (imu && hasOrientation(*imu)) {
        imu_frame = bareFrame(imu->header.frame_id);
        break;
      }
    }
  }
  const std::string why =
      have_compass ? std::string("inputs.heading is imu_orientation")
                   : "no " + (inputs.compass.empty() ? std::string("compass") : inputs.compass) +
                         " in the bag";
  if (imu_frame.empty())
    throw std::runtime_error(
        "no heading source: " + why + " and no " + inputs.imu +
        " message carries an orientation (orientation_covariance[0] = -1 or no unit quaternion)");
  Eigen::Vector3d t_base_imu;
  std::string error;
  if (!mounts.lookup(base_frame, imu_frame, &source.q_base_imu, &t_base_imu, &error))
    throw std::runtime_error("heading from the IMU's orientation: no mounting " + base_frame +
                             " -> " + imu_frame + " (" + error + ")");
  source.from_imu = true;
  std::ostringstream note;
  note << std::fixed << std::setprecision(1) << "Heading from the orientation of " << inputs.imu
       << " (" << why << "), ";
  if (inputs.imu_heading_reference == "gps_course") {
    source.alignment = alignImuWithGpsCourse(bag, inputs, source.q_base_imu, to_enu);
    if (!source.alignment.ok)
      throw std::runtime_error(
          "heading from the IMU's orientation (inputs.imu_heading_reference "
          "gps_course): " +
          source.alignment.error);
    source.imu_reference_yaw_rad = source.alignment.offset_rad;
    note << "its yaw reference aligned with the GPS course over ground: "
         << source.alignment.offset_rad * 180.0 / M_PI << " deg, spread (MAD) "
         << source.alignment.spread_rad * 180.0 / M_PI << " deg over " << source.alignment.chords
         << " chords.";
  } else {
    source.imu_true_north = inputs.imu_heading_reference == "true_north";
    note << "its yaw taken as " << (source.imu_true_north ? "true north" : "magnetic")
         << " ENU (inputs.imu_heading_reference).";
  }
  source.note = note.str();
  return source;
}

}  // namespace asv_headless
