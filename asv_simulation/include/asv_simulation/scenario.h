// A scenario: everything one simulated mission needs, read from config/scenarios/*.yaml
// through asv_common::StrictConfig (unknown, missing or out-of-range keys stop loading).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "asv_simulation/environment.h"
#include "asv_simulation/laser_model.h"
#include "asv_simulation/mission.h"
#include "asv_simulation/sensor_models.h"
#include "asv_simulation/vessel_dynamics.h"
#include "asv_simulation/wave_field.h"

namespace asv_common {
class StrictConfig;
}

namespace asv_simulation {

struct Scenario {
  std::string source_name;
  std::string session;                  // survey session label, e.g. "october"
  std::string start_epoch_utc;          // ISO 8601, e.g. "2013-10-10T10:00:00Z"
  std::int64_t start_epoch_unix_s = 0;  // the same as seconds since 1970-01-01 UTC
  std::uint64_t seed = 1;
  double duration_s = 600.0;
  double integration_step_s = 0.005;

  VesselParameters vessel;
  Eigen::Vector2d initial_position_map_m = Eigen::Vector2d::Zero();
  double initial_yaw_enu_rad = 0.0;
  WaveParameters waves;
  WindParameters wind;
  CurrentParameters current;

  double autopilot_rate_hz = 10.0;
  AutopilotParameters autopilot;
  std::vector<MissionSegment> mission;

  std::vector<StaticTransform> mounts;  // base_link -> every sensor frame (for /tf_static)
  ImuParameters imu;
  CompassParameters compass;
  GpsParameters gps;
  TheodoliteParameters theodolite;
  SensorClock thruster_command_clock;
  // false: no /thrusters/command in the bag (a vessel without a thrust log); the thrusters
  // still push the boat, only the logged commands are left out.
  bool thruster_command_enabled = true;
  SensorClock ground_truth_clock;
  LaserParameters laser;      // off unless laser.enabled
  EncoderParameters encoder;  // published only with the laser

  std::vector<std::string> thrusterNames() const;
};

/// Throws asv_common::ConfigError naming every offending key.
Scenario loadScenarioFile(const std::string& path);
Scenario loadScenarioText(const std::string& yaml_text, const std::string& source_name);
/// Reads every key of `config` and calls finish().
Scenario parseScenario(asv_common::StrictConfig* config);

/// Seconds since the Unix epoch of "YYYY-MM-DDTHH:MM:SSZ"; false when malformed.
bool parseUtcTimestamp(const std::string& text, std::int64_t* unix_seconds);

}  // namespace asv_simulation
