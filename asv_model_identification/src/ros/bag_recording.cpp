#include "bag_recording.h"

#include <asv_common/bag_errors.h>
#include <asv_estimation/boat_model.h>
#include <asv_estimation/frames.h>
#include <asv_estimation/so3.h>
#include <asv_msgs/ThrusterCommand.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <cmath>
#include <vector>

namespace asv_model_identification {
namespace {

constexpr const char* kOdometryTopic = "/ground_truth/odometry";
constexpr const char* kThrustTopic = "/thrusters/command";

bool thrustInConfiguredOrder(const asv_msgs::ThrusterCommand& msg,
                             const asv_estimation::BoatModelParams& model,
                             std::vector<double>* thrust) {
  if (msg.names.size() != msg.thrust.size() || msg.names.size() != model.thrusters.size()) {
    return false;
  }
  thrust->assign(model.thrusters.size(), 0.0);
  for (std::size_t i = 0; i < model.thrusters.size(); ++i) {
    bool found = false;
    for (std::size_t j = 0; j < msg.names.size(); ++j) {
      if (msg.names[j] == model.thrusters[i].name) {
        (*thrust)[i] = msg.thrust[j];
        found = true;
      }
    }
    if (!found || !std::isfinite((*thrust)[i]) || std::abs((*thrust)[i]) > model.max_thrust_n) {
      return false;
    }
  }
  return true;
}

}  // namespace

Recording readTruthRecording(const std::string& bag_path,
                             const asv_estimation::BoatModelParams& model, BagReadReport* report) {
  BagReadReport local;
  BagReadReport& r = report ? *report : local;
  rosbag::Bag bag;
  try {
    bag.open(bag_path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw IdentificationError(asv_common::bagReadError("cannot open bag", bag_path, e.what()));
  }
  Recording recording;
  try {
    rosbag::View view(bag,
                      rosbag::TopicQuery(std::vector<std::string>{kOdometryTopic, kThrustTopic}));
    for (const rosbag::MessageInstance& m : view) {
      if (m.getTopic() == kOdometryTopic) {
        const nav_msgs::Odometry::ConstPtr odom = m.instantiate<nav_msgs::Odometry>();
        if (!odom) continue;
        ++r.odometry_messages;
        const auto& p = odom->pose.pose.position;
        const auto& q = odom->pose.pose.orientation;
        const auto& v = odom->twist.twist.linear;
        const auto& w = odom->twist.twist.angular;
        MotionSample s;
        s.stamp = odom->header.stamp.toSec();
        const Eigen::Quaterniond q_enu_flu(q.w, q.x, q.y, q.z);
        const Eigen::Vector3d euler = asv_estimation::eulerFromRotation(
            asv_estimation::frames::nedFrdFromEnuFlu(q_enu_flu).toRotationMatrix());
        s.state << asv_estimation::frames::nedFromEnu(Eigen::Vector3d(p.x, p.y, p.z)), euler,
            asv_estimation::frames::frdFromFlu(Eigen::Vector3d(v.x, v.y, v.z)),
            asv_estimation::frames::frdFromFlu(Eigen::Vector3d(w.x, w.y, w.z));
        if (!(std::abs(q_enu_flu.norm() - 1.0) < 1e-3)) s.state.setConstant(std::nan(""));
        recording.addMotion(s);  // non-finite or out-of-order samples are counted there
      } else {
        const asv_msgs::ThrusterCommand::ConstPtr cmd = m.instantiate<asv_msgs::ThrusterCommand>();
        if (!cmd) continue;
        ++r.thrust_messages;
        std::vector<double> thrust;
        if (!thrustInConfiguredOrder(*cmd, model, &thrust)) {
          ++r.rejected_thrust;
          continue;
        }
        WrenchSample s;
        s.stamp = cmd->header.stamp.toSec();
        s.wrench = asv_estimation::thrusterWrench(model.thrusters, thrust);
        for (double t : thrust) s.max_abs_thrust_n = std::max(s.max_abs_thrust_n, std::abs(t));
        if (!recording.addWrench(s)) ++r.rejected_thrust;
      }
    }
  } catch (const std::exception& e) {
    throw IdentificationError(asv_common::bagReadError("cannot read bag", bag_path, e.what()));
  }
  if (r.odometry_messages == 0) {
    throw IdentificationError(bag_path + " has no " + std::string(kOdometryTopic) +
                              " (nav_msgs/Odometry) messages: the truth source needs it");
  }
  if (r.thrust_messages == 0) {
    throw IdentificationError(bag_path + " has no " + std::string(kThrustTopic) +
                              " (asv_msgs/ThrusterCommand) messages: tau_m is unknown");
  }
  return recording;
}

}  // namespace asv_model_identification
