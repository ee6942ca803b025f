#include "asv_simulation/mission.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "asv_simulation/frames.h"

namespace asv_simulation {

MissionController::MissionController(std::vector<MissionSegment> segments,
                                     const AutopilotParameters& autopilot,
                                     const std::vector<ThrusterParameters>& thrusters)
    : segments_(std::move(segments)), autopilot_(autopilot), thrusters_(thrusters) {
  if (thrusters_.size() != 2 ||
      std::abs(thrusters_[0].position_base_m.y() - thrusters_[1].position_base_m.y()) < 1e-3) {
    throw std::invalid_argument("MissionController: needs two thrusters at different y");
  }
  for (const MissionSegment& s : segments_) {
    if (s.type == MissionSegment::Type::kTrack && s.waypoints_map_m.empty()) {
      throw std::invalid_argument("MissionController: track segment '" + s.name +
                                  "' has no waypoints");
    }
  }
}

std::string MissionController::activeSegment() const {
  return finished() ? std::string("finished") : segments_[segment_index_].name;
}

void MissionController::beginSegment(double time_s, const VesselState& state) {
  segment_started_ = true;
  segment_start_time_s_ = time_s;
  waypoint_index_ = 0;
  leg_start_map_m_ = state.position_map_m.head<2>();
  heading_integral_ = 0.0;
  speed_integral_ = 0.0;
}

std::vector<double> MissionController::update(double time_s, double dt_s,
                                              const VesselState& state) {
  std::vector<double> command(thrusters_.size(), 0.0);
  while (!finished()) {
    if (!segment_started_) beginSegment(time_s, state);
    const MissionSegment& segment = segments_[segment_index_];
    bool done = false;
    if (segment.type == MissionSegment::Type::kDrift) {
      done = time_s - segment_start_time_s_ >= segment.duration_s;
    } else {
      const Eigen::Vector2d position = state.position_map_m.head<2>();
      const Eigen::Vector2d target = segment.waypoints_map_m[waypoint_index_];
      const Eigen::Vector2d leg = target - leg_start_map_m_;
      const double along =
          leg.norm() > 1e-9 ? (position - leg_start_map_m_).dot(leg.normalized()) : 0.0;
      if ((target - position).norm() < autopilot_.acceptance_radius_m || along > leg.norm()) {
        leg_start_map_m_ = target;
        if (++waypoint_index_ >= segment.waypoints_map_m.size()) done = true;
      }
    }
    if (!done) break;
    ++segment_index_;
    segment_started_ = false;
  }
  if (finished() || segments_[segment_index_].type == MissionSegment::Type::kDrift) return command;

  const MissionSegment& segment = segments_[segment_index_];
  const Eigen::Vector2d position = state.position_map_m.head<2>();
  const Eigen::Vector2d target = segment.waypoints_map_m[waypoint_index_];
  Eigen::Vector2d leg = target - leg_start_map_m_;
  if (leg.norm() < 1e-6) leg = target - position;
  const double path_angle = std::atan2(leg.y(), leg.x());
  const Eigen::Vector2d leg_direction = leg.normalized();
  const Eigen::Vector2d offset = position - leg_start_map_m_;
  // Cross-track error, positive left of the leg (ENU, counter-clockwise positive).
  const double cross_track = leg_direction.x() * offset.y() - leg_direction.y() * offset.x();
  const double desired_yaw = path_angle + std::atan2(-cross_track, autopilot_.lookahead_m);

  const double yaw = frames::eulerZyxFromQuaternion(state.orientation_map_base).z();
  const double heading_error = frames::wrapToPi(desired_yaw - yaw);
  const double speed_error = segment.speed_mps - state.linear_velocity_base_mps.x();
  const double limit = autopilot_.integrator_limit;
  heading_integral_ = std::max(-limit, std::min(limit, heading_integral_ + heading_error * dt_s));
  speed_integral_ = std::max(-limit, std::min(limit, speed_integral_ + speed_error * dt_s));
  const double yaw_moment =
      autopilot_.heading_kp_nm_per_rad * heading_error +
      autopilot_.heading_ki_nm_per_rad_s * heading_integral_ -
      autopilot_.heading_kd_nm_per_radps * state.angular_velocity_base_radps.z();
  // Large heading errors are turned on the spot before speeding up.
  const double speed_scale =
      std::max(0.0, std::cos(std::min(std::abs(heading_error), frames::kPi / 2.0)));
  const double surge_force = speed_scale * (autopilot_.speed_kp_n_per_mps * speed_error +
                                            autopilot_.speed_ki_n_per_m * speed_integral_);

  // Allocation for thrust along +x at lateral positions y0, y1: sum = X, -(y0 T0 + y1 T1) = N.
  const double y0 = thrusters_[0].position_base_m.y(), y1 = thrusters_[1].position_base_m.y();
  const double t0 = (-yaw_moment - y1 * surge_force) / (y0 - y1);
  command[0] = t0;
  command[1] = surge_force - t0;
  // The autopilot sends only what the motor controllers accept, so the logged commands are the
  // thrusters' inputs (the lag still separates them from the produced thrust).
  for (std::size_t i = 0; i < command.size(); ++i) {
    command[i] =
        std::min(thrusters_[i].max_thrust_n, std::max(thrusters_[i].min_thrust_n, command[i]));
  }
  return command;
}

}  // namespace asv_simulation
