// Mission execution: line-of-sight guidance along waypoint tracks, PI(D) heading and PI speed
// control, thrust allocation to the two thrusters, and drifting segments with thrusters off.
// The autopilot reads the true state: the simulator is about the sensors, not the autopilot.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "asv_simulation/vessel_dynamics.h"

namespace asv_simulation {

struct MissionSegment {
  enum class Type { kTrack, kDrift };
  std::string name;
  Type type = Type::kDrift;
  std::vector<Eigen::Vector2d> waypoints_map_m;  // track: points to pass in order (map, ENU)
  double speed_mps = 0.0;                        // track: speed through the water [m/s]
  double duration_s = 0.0;                       // drift: thrusters off for this long [s]
};

struct AutopilotParameters {
  double lookahead_m = 8.0;          // LOS lookahead distance [m]
  double acceptance_radius_m = 4.0;  // waypoint reached within [m]
  double heading_kp_nm_per_rad = 40.0;
  double heading_ki_nm_per_rad_s = 2.0;
  double heading_kd_nm_per_radps = 60.0;  // on the yaw rate
  double speed_kp_n_per_mps = 80.0;
  double speed_ki_n_per_m = 15.0;
  double integrator_limit = 5.0;  // |integral| cap of heading [rad s] and speed [m] errors
};

class MissionController {
 public:
  /// Needs exactly two thrusters at different lateral positions (a differential drive).
  MissionController(std::vector<MissionSegment> segments, const AutopilotParameters& autopilot,
                    const std::vector<ThrusterParameters>& thrusters);

  /// One control period of `dt_s` from the true state; returns the thrust command [N] per
  /// thruster.
  std::vector<double> update(double time_s, double dt_s, const VesselState& state);
  bool finished() const { return segment_index_ >= segments_.size(); }
  /// Name of the active segment ("finished" after the last).
  std::string activeSegment() const;

 private:
  void beginSegment(double time_s, const VesselState& state);

  std::vector<MissionSegment> segments_;
  AutopilotParameters autopilot_;
  std::vector<ThrusterParameters> thrusters_;
  std::size_t segment_index_ = 0, waypoint_index_ = 0;
  bool segment_started_ = false;
  double segment_start_time_s_ = 0.0;
  Eigen::Vector2d leg_start_map_m_ = Eigen::Vector2d::Zero();
  double heading_integral_ = 0.0, speed_integral_ = 0.0;
};

}  // namespace asv_simulation
