#include "asv_simulation/scenario.h"

#include <asv_common/strict_config.h>

#include <cctype>
#include <cmath>
#include <cstdio>

#include "asv_simulation/frames.h"

namespace asv_simulation {
namespace {

using asv_common::StrictConfig;
constexpr double kInf = StrictConfig::kInf;

Eigen::Vector3d vector3(StrictConfig* c, const std::string& key, double lo = -kInf,
                        double hi = kInf) {
  const std::vector<double> v = c->getDoubleVector(key, 3, lo, hi);
  return v.size() == 3 ? Eigen::Vector3d(v[0], v[1], v[2]) : Eigen::Vector3d::Zero();
}

Vector6d vector6(StrictConfig* c, const std::string& key, double lo, double hi) {
  const std::vector<double> v = c->getDoubleVector(key, 6, lo, hi);
  Vector6d out = Vector6d::Zero();
  for (std::size_t i = 0; i < v.size(); ++i) out(static_cast<int>(i)) = v[i];
  return out;
}

// Sampling instants are whole integration steps, so a rate must divide the step rate exactly;
// otherwise the sensor would be sampled with a beat between the two grids.
SensorClock readClock(StrictConfig* c, const std::string& prefix, double dt_s, bool with_clock) {
  SensorClock clock;
  const std::string rate_key = prefix + ".rate";
  clock.rate_hz = c->getDouble(rate_key, 0.01, 1000.0);
  if (with_clock) {
    clock.clock_offset_s = c->getDouble(prefix + ".clock_offset", -10.0, 10.0);
    clock.stamp_jitter_std_s = c->getDouble(prefix + ".stamp_jitter_std", 0.0, 0.1);
  }
  if (dt_s > 0.0 && clock.rate_hz > 0.0) {
    const double steps_per_sample = 1.0 / (clock.rate_hz * dt_s);
    if (steps_per_sample < 1.0 - 1e-9 ||
        std::abs(steps_per_sample - std::round(steps_per_sample)) > 1e-6) {
      c->addError(rate_key, "the sample period must be a whole number of integration steps");
    }
    if (6.0 * clock.stamp_jitter_std_s >= 1.0 / clock.rate_hz) {
      c->addError(prefix + ".stamp_jitter_std",
                  "6 sigma of jitter must stay below the sample period");
    }
  }
  return clock;
}

StaticTransform readMount(StrictConfig* c, const std::string& frame) {
  StaticTransform t;
  t.parent_frame = "base_link";
  t.child_frame = frame;
  t.translation_m = vector3(c, "frames." + frame + ".translation", -50.0, 50.0);
  const Eigen::Vector3d rpy =
      vector3(c, "frames." + frame + ".rotation_rpy", -frames::kPi, frames::kPi);
  t.rotation = frames::quaternionFromEulerZyx(rpy.x(), rpy.y(), rpy.z());
  return t;
}

const StaticTransform& mountOf(const std::vector<StaticTransform>& mounts,
                               const std::string& frame) {
  for (const StaticTransform& t : mounts) {
    if (t.child_frame == frame) return t;
  }
  return mounts.front();
}

void readVessel(StrictConfig* c, Scenario* s) {
  VesselParameters& v = s->vessel;
  v.model = c->getString("vessel.model", {"nonlinear", "linear_fossen"}) == "linear_fossen"
                ? VesselModel::kLinearFossen
                : VesselModel::kNonlinear;
  v.linear_fossen.inertia_kgm2 = vector3(c, "vessel.linear_fossen.inertia", 1e-3, 1e6);
  v.linear_fossen.damping = vector6(c, "vessel.linear_fossen.damping", 0.0, 1e6);
  v.linear_fossen.restoring = vector3(c, "vessel.linear_fossen.restoring", 0.0, 1e6);
  // The ranges admit hulls from a dinghy to a small ship (ship_swell.yaml: 30 m, 800 t); the
  // hull checks below catch the absurd combinations.
  v.mass_kg = c->getDouble("vessel.mass", 1.0, 1e7);
  v.hull_length_m = c->getDouble("vessel.hull_length", 0.1, 200.0);
  v.hull_beam_m = c->getDouble("vessel.hull_beam", 0.1, 50.0);
  v.hull_height_m = c->getDouble("vessel.hull_height", 0.05, 30.0);
  v.cog_from_keel_center_m = vector3(c, "vessel.cog_from_keel_center", -100.0, 100.0);
  v.inertia_kgm2 = vector3(c, "vessel.inertia", 1e-3, 1e11);
  v.added_mass = vector6(c, "vessel.added_mass", 0.0, 1e11);
  v.linear_damping = vector6(c, "vessel.linear_damping", 0.0, 1e11);
  v.quadratic_damping = vector6(c, "vessel.quadratic_damping", 0.0, 1e11);
  v.columns_along = c->getInt("vessel.hydrostatic_columns_along", 1, 100);
  v.columns_across = c->getInt("vessel.hydrostatic_columns_across", 1, 100);
  v.wave_slope_force = c->getBool("vessel.wave_slope_force");
  v.water_density_kgpm3 = c->getDouble("vessel.water_density", 900.0, 1100.0);
  v.gravity_mps2 = c->getDouble("vessel.gravity", 9.7, 9.9);
  v.air_density_kgpm3 = c->getDouble("vessel.air_density", 0.5, 2.0);
  v.frontal_area_m2 = c->getDouble("vessel.frontal_area", 0.0, 1e4);
  v.lateral_area_m2 = c->getDouble("vessel.lateral_area", 0.0, 1e4);
  v.drag_coefficient_longitudinal = c->getDouble("vessel.drag_coefficient_longitudinal", 0.0, 3.0);
  v.drag_coefficient_lateral = c->getDouble("vessel.drag_coefficient_lateral", 0.0, 3.0);
  v.wind_center_of_effort_base_m = vector3(c, "vessel.wind_center_of_effort", -100.0, 100.0);
  const std::vector<double> start = c->getDoubleVector("vessel.initial_position", 2, -1e5, 1e5);
  if (start.size() == 2) s->initial_position_map_m = Eigen::Vector2d(start[0], start[1]);
  s->initial_yaw_enu_rad = c->getDouble("vessel.initial_yaw", -frames::kPi, frames::kPi);

  const Eigen::Vector3d& cog = v.cog_from_keel_center_m;
  if (std::abs(cog.x()) > 0.5 * v.hull_length_m || std::abs(cog.y()) > 0.5 * v.hull_beam_m ||
      cog.z() <= 0.0 || cog.z() >= v.hull_height_m) {
    c->addError("vessel.cog_from_keel_center", "the centre of gravity must lie inside the hull");
  }
  if (v.water_density_kgpm3 > 0.0 && v.hull_length_m > 0.0 && v.hull_beam_m > 0.0 &&
      v.equilibriumDraft() >= 0.8 * v.hull_height_m) {
    c->addError("vessel.mass", "the hull would float with less than 20% freeboard");
  }

  for (const std::string& name : c->childKeys("thrusters")) {
    const std::string p = "thrusters." + name;
    ThrusterParameters t;
    t.name = name;
    t.position_base_m = vector3(c, p + ".position", -100.0, 100.0);
    t.direction_base = vector3(c, p + ".direction", -1.0, 1.0);
    t.time_constant_s = c->getDouble(p + ".time_constant", 0.0, 30.0);
    t.min_thrust_n = c->getDouble(p + ".min_thrust", -1e7, 0.0);
    t.max_thrust_n = c->getDouble(p + ".max_thrust", 0.0, 1e7);
    if (std::abs(t.direction_base.norm() - 1.0) > 1e-6)
      c->addError(p + ".direction", "must be a unit vector");
    v.thrusters.push_back(t);
  }
  if (v.thrusters.size() != 2)
    c->addError("thrusters", "exactly two thrusters (port, starboard) are modelled");
}

void readEnvironment(StrictConfig* c, Scenario* s) {
  WaveParameters& w = s->waves;
  w.enabled = c->getBool("waves.enabled");
  // Up to 5 m: swell for a ship (ship_swell.yaml); the paper's boat sees at most ~0.5 m.
  w.significant_height_m = c->getDouble("waves.significant_height", 0.0, 5.0);
  w.peak_period_s = c->getDouble("waves.peak_period", 0.5, 20.0);
  w.peak_enhancement = c->getDouble("waves.peak_enhancement", 1.0, 7.0);
  w.direction_to_rad = c->getDouble("waves.direction_to", -frames::kPi, frames::kPi);
  w.spreading_exponent = c->getDouble("waves.spreading_exponent", 0.0, 50.0);
  w.frequency_count = c->getInt("waves.frequency_components", 1, 200);
  w.direction_count = c->getInt("waves.direction_components", 1, 36);
  w.min_frequency_factor = c->getDouble("waves.min_frequency_factor", 0.1, 1.0);
  w.max_frequency_factor = c->getDouble("waves.max_frequency_factor", 1.0, 10.0);
  w.gravity_mps2 = s->vessel.gravity_mps2;

  WindParameters& a = s->wind;
  a.enabled = c->getBool("wind.enabled");
  a.mean_speed_mps = c->getDouble("wind.mean_speed", 0.0, 30.0);
  a.direction_to_rad = c->getDouble("wind.direction_to", -frames::kPi, frames::kPi);
  a.gust_speed_std_mps = c->getDouble("wind.gust_speed_std", 0.0, 15.0);
  a.gust_time_constant_s = c->getDouble("wind.gust_time_constant", 0.1, 3600.0);
  a.direction_std_rad = c->getDouble("wind.direction_std", 0.0, frames::kPi);
  a.direction_time_constant_s = c->getDouble("wind.direction_time_constant", 0.1, 3600.0);

  s->current.enabled = c->getBool("current.enabled");
  const std::vector<double> cur = c->getDoubleVector("current.velocity", 2, -3.0, 3.0);
  if (cur.size() == 2) s->current.velocity_map_mps = Eigen::Vector2d(cur[0], cur[1]);
}

void readMission(StrictConfig* c, Scenario* s) {
  s->autopilot_rate_hz = readClock(c, "autopilot", s->integration_step_s, false).rate_hz;
  AutopilotParameters& a = s->autopilot;
  a.lookahead_m = c->getDouble("autopilot.lookahead", 0.5, 200.0);
  a.acceptance_radius_m = c->getDouble("autopilot.acceptance_radius", 0.1, 100.0);
  // Gains scale with the hull's inertia: ship_swell.yaml's 800 t needs ~2e4 times the boat's.
  a.heading_kp_nm_per_rad = c->getDouble("autopilot.heading_kp", 0.0, 1e9);
  a.heading_ki_nm_per_rad_s = c->getDouble("autopilot.heading_ki", 0.0, 1e9);
  a.heading_kd_nm_per_radps = c->getDouble("autopilot.heading_kd", 0.0, 1e9);
  a.speed_kp_n_per_mps = c->getDouble("autopilot.speed_kp", 0.0, 1e9);
  a.speed_ki_n_per_m = c->getDouble("autopilot.speed_ki", 0.0, 1e9);
  a.integrator_limit = c->getDouble("autopilot.integrator_limit", 0.0, 1e3);

  for (const std::string& name : c->childKeys("mission")) {
    const std::string p = "mission." + name;
    MissionSegment m;
    m.name = name;
    const std::string type = c->getString(p + ".type", {"track", "drift"});
    if (type == "track") {
      m.type = MissionSegment::Type::kTrack;
      m.speed_mps = c->getDouble(p + ".speed", 0.05, 10.0);
      const std::vector<double> xy = c->getDoubleVector(p + ".waypoints", 0, -1e5, 1e5);
      if (xy.size() % 2 != 0) c->addError(p + ".waypoints", "expected [x0, y0, x1, y1, ...] pairs");
      for (std::size_t i = 0; i + 1 < xy.size(); i += 2)
        m.waypoints_map_m.emplace_back(xy[i], xy[i + 1]);
    } else {
      m.type = MissionSegment::Type::kDrift;
      m.duration_s = c->getDouble(p + ".duration", 0.0, 1e6);
    }
    s->mission.push_back(m);
  }
}

void readSensors(StrictConfig* c, Scenario* s) {
  const double dt = s->integration_step_s;
  for (const char* frame : {"imu_link", "gps_antenna", "compass_link", "prism", "laser_mount"}) {
    s->mounts.push_back(readMount(c, frame));
  }
  ImuParameters& imu = s->imu;
  imu.clock = readClock(c, "imu", dt, true);
  imu.mount = mountOf(s->mounts, "imu_link");
  imu.gyro_noise_density = c->getDouble("imu.gyro_noise_density", 0.0, 0.1);
  imu.gyro_bias_random_walk = c->getDouble("imu.gyro_bias_random_walk", 0.0, 0.01);
  imu.gyro_turn_on_bias_std = c->getDouble("imu.gyro_turn_on_bias_std", 0.0, 0.1);
  imu.accel_noise_density = c->getDouble("imu.accel_noise_density", 0.0, 1.0);
  imu.accel_bias_random_walk = c->getDouble("imu.accel_bias_random_walk", 0.0, 0.1);
  imu.accel_turn_on_bias_std = c->getDouble("imu.accel_turn_on_bias_std", 0.0, 1.0);

  CompassParameters& compass = s->compass;
  compass.clock = readClock(c, "compass", dt, true);
  compass.noise_std_rad = c->getDouble("compass.noise_std", 0.0, 0.5);
  compass.bias_rad = c->getDouble("compass.bias", -0.5, 0.5);
  compass.true_north = c->getBool("compass.true_north");

  GpsParameters& gps = s->gps;
  gps.clock = readClock(c, "gps", dt, true);
  gps.mount = mountOf(s->mounts, "gps_antenna");
  gps.datum_latitude_deg = c->getDouble("datum.latitude", -89.0, 89.0);
  gps.datum_longitude_deg = c->getDouble("datum.longitude", -180.0, 180.0);
  gps.datum_height_m = c->getDouble("datum.height", -500.0, 9000.0);
  gps.white_horizontal_std_m = c->getDouble("gps.white_horizontal_std", 0.0, 50.0);
  gps.white_vertical_std_m = c->getDouble("gps.white_vertical_std", 0.0, 50.0);
  gps.offset_horizontal_std_m = c->getDouble("gps.offset_horizontal_std", 0.0, 50.0);
  gps.offset_vertical_std_m = c->getDouble("gps.offset_vertical_std", 0.0, 50.0);
  gps.offset_time_constant_s = c->getDouble("gps.offset_time_constant", 1.0, 1e5);
  gps.step_mean_interval_s = c->getDouble("gps.step_mean_interval", 0.0, 1e6);
  gps.step_horizontal_std_m = c->getDouble("gps.step_horizontal_std", 0.0, 50.0);
  gps.step_vertical_std_m = c->getDouble("gps.step_vertical_std", 0.0, 50.0);
  gps.multipath_probability = c->getDouble("gps.multipath_probability", 0.0, 0.5);
  gps.multipath_min_m = c->getDouble("gps.multipath_min", 0.0, 100.0);
  gps.multipath_max_m = c->getDouble("gps.multipath_max", 0.0, 100.0);
  gps.dropout_mean_interval_s = c->getDouble("gps.dropout_mean_interval", 0.0, 1e6);
  gps.dropout_mean_duration_s = c->getDouble("gps.dropout_mean_duration", 0.0, 600.0);
  gps.reported_horizontal_std_m = c->getDouble("gps.reported_horizontal_std", 0.01, 100.0);
  gps.reported_vertical_std_m = c->getDouble("gps.reported_vertical_std", 0.01, 100.0);
  if (gps.multipath_max_m < gps.multipath_min_m)
    c->addError("gps.multipath_max", "must be >= gps.multipath_min");

  TheodoliteParameters& theodolite = s->theodolite;
  theodolite.clock = readClock(c, "theodolite", dt, true);
  theodolite.mount = mountOf(s->mounts, "prism");
  theodolite.noise_std_m = c->getDouble("theodolite.noise_std", 0.0, 0.1);

  s->thruster_command_enabled = c->getBool("thruster_command.enabled");
  s->thruster_command_clock = readClock(c, "thruster_command", dt, true);
  s->ground_truth_clock = readClock(c, "ground_truth", dt, false);

  LaserParameters& laser = s->laser;
  laser.enabled = c->getBool("laser.enabled");
  laser.clock = readClock(c, "laser", dt, true);
  laser.beam_count = c->getInt("laser.beam_count", 2, 10000);
  laser.field_of_view_rad = c->getDouble("laser.field_of_view", 0.1, 2.0 * frames::kPi);
  laser.revolution_steps = c->getDouble("laser.revolution_steps", 2.0, 100000.0);
  laser.range_min_m = c->getDouble("laser.range_min", 0.0, 10.0);
  laser.range_max_m = c->getDouble("laser.range_max", 0.5, 200.0);
  laser.intensity_noise_fraction = c->getDouble("laser.intensity_noise_fraction", 0.0, 1.0);
  laser.optical.parent_frame = "laser_mount";
  laser.optical.child_frame = "laser_zero";
  laser.optical.translation_m = vector3(c, "laser.optical_offset", -1.0, 1.0);
  const Eigen::Vector3d optical_rpy = vector3(c, "laser.optical_rotation_rpy", -0.2, 0.2);
  laser.optical.rotation =
      frames::quaternionFromEulerZyx(optical_rpy.x(), optical_rpy.y(), optical_rpy.z());
  laser.motor.center_rad = c->getDouble("laser.nod_center", -1.0, 1.0);
  laser.motor.amplitude_rad = c->getDouble("laser.nod_amplitude", 0.0, 1.5);
  laser.motor.period_s = c->getDouble("laser.nod_period", 0.1, 60.0);
  laser.mount = mountOf(s->mounts, "laser_mount");
  if (laser.range_max_m <= laser.range_min_m)
    c->addError("laser.range_max", "must exceed laser.range_min");
  // The beams of one scan must fit into its period (the mirror turns 360 deg per scan).
  if (laser.revolution_steps > 0.0 && laser.field_of_view_rad > 0.0 &&
      laser.beam_count >
          laser.revolution_steps * laser.field_of_view_rad / (2.0 * frames::kPi) + 1.0) {
    c->addError("laser.beam_count", "more beams than mirror steps in the field of view");
  }
  EncoderParameters& encoder = s->encoder;
  encoder.clock = readClock(c, "encoder", dt, true);
  encoder.resolution_rad = c->getDouble("encoder.resolution", 0.0, 0.1);
  encoder.noise_std_rad = c->getDouble("encoder.noise_std", 0.0, 0.1);
}

}  // namespace

std::vector<std::string> Scenario::thrusterNames() const {
  std::vector<std::string> names;
  for (const ThrusterParameters& t : vessel.thrusters) names.push_back(t.name);
  return names;
}

bool parseUtcTimestamp(const std::string& text, std::int64_t* unix_seconds) {
  int year = 0, month = 0, day = 0, hour = 0, minute = 0, second = 0;
  char tail = 0;
  if (text.size() != 20 || text[4] != '-' || text[7] != '-' || text[10] != 'T' || text[19] != 'Z' ||
      std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d%c", &year, &month, &day, &hour, &minute,
                  &second, &tail) != 7 ||
      tail != 'Z') {
    return false;
  }
  static const int kDaysInMonth[] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (year < 1970 || year > 2100 || month < 1 || month > 12 || day < 1 ||
      day > kDaysInMonth[month - 1] || hour > 23 || minute > 59 || second > 59) {
    return false;
  }
  // Days from civil (H. Hinnant's algorithm), proleptic Gregorian calendar.
  const int y = year - (month <= 2 ? 1 : 0);
  const int era = y / 400;
  const int yoe = y - era * 400;
  const int doy = (153 * (month + (month > 2 ? -3 : 9)) + 2) / 5 + day - 1;
  const int doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  const std::int64_t days = static_cast<std::int64_t>(era) * 146097 + doe - 719468;
  *unix_seconds = days * 86400 + hour * 3600 + minute * 60 + second;
  return true;
}

Scenario parseScenario(StrictConfig* c) {
  Scenario s;
  s.source_name = c->sourceName();
  s.session = c->getString("scenario.session");
  if (s.session.empty()) c->addError("scenario.session", "must not be empty");
  for (char ch : s.session) {
    if (!(std::islower(static_cast<unsigned char>(ch)) ||
          std::isdigit(static_cast<unsigned char>(ch)) || ch == '_')) {
      c->addError("scenario.session", "use lower-case letters, digits and '_' only");
      break;
    }
  }
  s.start_epoch_utc = c->getString("scenario.start_epoch_utc");
  if (!parseUtcTimestamp(s.start_epoch_utc, &s.start_epoch_unix_s)) {
    c->addError("scenario.start_epoch_utc", "expected YYYY-MM-DDTHH:MM:SSZ between 1970 and 2100");
  }
  s.seed = static_cast<std::uint64_t>(c->getInt("scenario.seed", 0));
  s.duration_s = c->getDouble("scenario.duration", 0.01, 86400.0);
  s.integration_step_s = c->getDouble("scenario.integration_step", 1e-4, 0.02);
  readVessel(c, &s);
  readEnvironment(c, &s);
  readMission(c, &s);
  readSensors(c, &s);
  if (s.laser.enabled && s.session != "october" && s.session != "april") {
    c->addError("scenario.session",
                "the laser's shore scene exists for the sessions october and april");
  }
  c->finish();
  return s;
}

Scenario loadScenarioFile(const std::string& path) {
  StrictConfig config = StrictConfig::fromFile(path);
  return parseScenario(&config);
}

Scenario loadScenarioText(const std::string& yaml_text, const std::string& source_name) {
  StrictConfig config = StrictConfig::fromString(yaml_text, source_name);
  return parseScenario(&config);
}

}  // namespace asv_simulation
