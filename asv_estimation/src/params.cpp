#include "asv_estimation/params.h"

#include "asv_estimation/frames.h"

#include <asv_common/strict_config.h>

#include <cmath>

namespace asv_estimation {

namespace {
constexpr double kInf = asv_common::StrictConfig::kInf;

Eigen::Vector3d toVector3(const std::vector<double>& v) {
  return v.size() == 3 ? Eigen::Vector3d(v[0], v[1], v[2]) : Eigen::Vector3d::Zero();
}
}  // namespace

std::vector<ThrusterGeometry> defaultThrusters() {
  ThrusterGeometry port, starboard;
  port.name = "port";
  port.position_frd = frames::frdFromFlu(Eigen::Vector3d(-1.1, 0.5, 0.0));
  starboard.name = "starboard";
  starboard.position_frd = frames::frdFromFlu(Eigen::Vector3d(-1.1, -0.5, 0.0));
  return {port, starboard};
}

FrontendParams loadFrontendParams(asv_common::StrictConfig& c) {
  FrontendParams p;
  p.reorder_buffer_s = c.getDouble("frontend.reorder_buffer_s", 0.0, 1.0);
  p.max_time_jump_s = c.getDouble("frontend.max_time_jump_s", 0.01, 60.0);
  p.max_speed_mps = c.getDouble("frontend.max_speed_mps", 0.1, 1000.0);
  p.max_position_std_m = c.getDouble("frontend.max_position_std_m", 0.01, 1.0e6);
  p.max_consecutive_gated = c.getInt("frontend.max_consecutive_gated", 1, 1000000);
  p.max_specific_force_mps2 = c.getDouble("imu.max_specific_force_mps2", 1.0, 1000.0);
  p.gravity_check_s = c.getDouble("imu.gravity_check_s", 0.0, 60.0);
  p.max_gravity_tilt_rad = c.getDouble("imu.max_gravity_tilt_rad", 0.01, M_PI);
  p.max_angular_rate_radps = c.getDouble("imu.max_angular_rate_radps", 0.1, 100.0);
  p.gps_gate_chi2 = c.getDouble("gps.gate_chi2", 1e-3, kInf);
  p.gps_min_variance_m2 = c.getDouble("gps.min_variance_m2", 0.0, 1e4);
  p.gps_lever_arm_frd =
      frames::frdFromFlu(toVector3(c.getDoubleVector("gps.lever_arm_flu_m", 3, -20.0, 20.0)));
  p.compass_gate_chi2 = c.getDouble("compass.gate_chi2", 1e-3, kInf);
  p.compass_default_std_rad = c.getDouble("compass.default_std_rad", 1e-5, M_PI);
  return p;
}

BoatModelParams loadBoatModelParams(asv_common::StrictConfig& c) {
  BoatModelParams m;
  m.mass_kg = c.getDouble("model.mass_kg", 1.0, 1e5);
  m.inertia_kgm2 = toVector3(c.getDoubleVector("model.inertia_kgm2", 3, 1e-3, 1e6));
  const std::vector<double> damping = c.getDoubleVector("model.damping", 6, 0.0, 1e6);
  if (damping.size() == 6)
    m.damping = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(damping.data());
  m.restoring_z = c.getDouble("model.restoring_z", 0.0, 1e6);
  m.restoring_roll = c.getDouble("model.restoring_roll", 0.0, 1e6);
  m.restoring_pitch = c.getDouble("model.restoring_pitch", 0.0, 1e6);
  m.equilibrium_down_m = c.getDouble("model.equilibrium_down_m", -100.0, 100.0);
  m.integration_dt_s = c.getDouble("model.integration_dt_s", 1e-4, 0.1);
  m.force_noise_density = c.getDouble("model.force_noise_density", 1e-6, 1e5);
  m.torque_noise_density = c.getDouble("model.torque_noise_density", 1e-6, 1e5);
  m.max_thrust_n = c.getDouble("model.max_thrust_n", 1.0, 1e5);
  m.command_timeout_s = c.getDouble("model.command_timeout_s", 0.01, 60.0);
  m.thrust_commands = c.getBool("model.thrust_commands");
  m.unknown_thrust_accel_random_walk_mps2_per_sqrt_s =
      c.getDouble("model.unknown_thrust.accel_random_walk_mps2_per_sqrt_s", 0.0, 100.0);
  m.unknown_thrust_initial_accel_std_mps2 =
      c.getDouble("model.unknown_thrust.initial_accel_std_mps2", 1e-3, 100.0);
  m.unknown_thrust_yaw_accel_noise_radps2_per_sqrt_hz =
      c.getDouble("model.unknown_thrust.yaw_accel_noise_radps2_per_sqrt_hz", 0.0, 100.0);
  m.thrusters.clear();  // the configuration replaces the default geometry
  const std::vector<std::string> names = c.getStringVector("model.thrusters.names");
  const std::vector<double> positions =
      c.getDoubleVector("model.thrusters.positions_flu_m", 0, -20.0, 20.0);
  const std::vector<double> directions =
      c.getDoubleVector("model.thrusters.directions_flu", 0, -1.0, 1.0);
  if (positions.size() != 3 * names.size()) {
    c.addError("model.thrusters.positions_flu_m", "needs 3 values (x y z) per thruster name");
  } else if (directions.size() != 3 * names.size()) {
    c.addError("model.thrusters.directions_flu", "needs 3 values (x y z) per thruster name");
  } else {
    for (std::size_t i = 0; i < names.size(); ++i) {
      ThrusterGeometry t;
      t.name = names[i];
      t.position_frd = frames::frdFromFlu(
          Eigen::Vector3d(positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]));
      const Eigen::Vector3d d(directions[3 * i], directions[3 * i + 1], directions[3 * i + 2]);
      if (d.norm() < 0.5) {
        c.addError("model.thrusters.directions_flu", "direction of '" + names[i] + "' is ~zero");
        continue;
      }
      t.direction_frd = frames::frdFromFlu(d.normalized());
      m.thrusters.push_back(t);
    }
  }
  return m;
}

IcParams loadIcParams(asv_common::StrictConfig& c) {
  IcParams p;
  p.frontend = loadFrontendParams(c);
  p.gravity_mps2 = c.getDouble("gravity_mps2", 9.7, 9.9);
  p.gyro_noise_density = c.getDouble("imu.gyro_noise_density", 1e-7, 1.0);
  p.accel_noise_density = c.getDouble("imu.accel_noise_density", 1e-7, 10.0);
  p.gyro_bias_random_walk = c.getDouble("imu.gyro_bias_random_walk", 1e-9, 1.0);
  p.accel_bias_random_walk = c.getDouble("imu.accel_bias_random_walk", 1e-9, 10.0);
  p.initial_position_std_m = c.getDouble("initial.position_std_m", 1e-3, 1e4);
  p.initial_velocity_std_mps = c.getDouble("initial.velocity_std_mps", 1e-3, 100.0);
  p.initial_roll_pitch_std_rad = c.getDouble("initial.roll_pitch_std_rad", 1e-4, M_PI);
  p.initial_yaw_std_rad = c.getDouble("initial.yaw_std_rad", 1e-4, M_PI);
  p.initial_gyro_bias_std_radps = c.getDouble("initial.gyro_bias_std_radps", 1e-6, 1.0);
  p.initial_accel_bias_std_mps2 = c.getDouble("initial.accel_bias_std_mps2", 1e-6, 10.0);
  return p;
}

Mb3dParams loadMb3dParams(asv_common::StrictConfig& c) {
  Mb3dParams p;
  p.frontend = loadFrontendParams(c);
  p.model = loadBoatModelParams(c);
  p.gyro_measurement_std_radps = c.getDouble("imu.gyro_measurement_std_radps", 1e-6, 1.0);
  p.gyro_bias_random_walk = c.getDouble("imu.gyro_bias_random_walk", 1e-9, 1.0);
  p.initial_position_std_m = c.getDouble("initial.position_std_m", 1e-3, 1e4);
  p.initial_velocity_std_mps = c.getDouble("initial.velocity_std_mps", 1e-3, 100.0);
  p.initial_angular_rate_std_radps = c.getDouble("initial.angular_rate_std_radps", 1e-4, 10.0);
  p.initial_roll_pitch_std_rad = c.getDouble("initial.roll_pitch_std_rad", 1e-4, M_PI);
  p.initial_yaw_std_rad = c.getDouble("initial.yaw_std_rad", 1e-4, M_PI);
  p.initial_gyro_bias_std_radps = c.getDouble("initial.gyro_bias_std_radps", 1e-6, 1.0);
  p.environment_force = loadEnvironmentForceParams(c);
  p.damping_error = loadDampingErrorParams(c);
  p.gps_offset = loadGpsOffsetParams(c);
  p.map_fix = loadMapFixParams(c);
  return p;
}

EnvironmentForceParams loadEnvironmentForceParams(asv_common::StrictConfig& c) {
  EnvironmentForceParams p;
  p.enabled = c.getBool("environment_force.enabled");
  p.random_walk_n_per_sqrt_s = c.getDouble("environment_force.random_walk_n_per_sqrt_s", 0.0, 1e3);
  p.initial_std_n = c.getDouble("environment_force.initial_std_n", 1e-3, 1e4);
  return p;
}

DampingErrorParams loadDampingErrorParams(asv_common::StrictConfig& c) {
  DampingErrorParams p;
  p.enabled = c.getBool("damping_error.enabled");
  const std::vector<double> initial =
      c.getDoubleVector("damping_error.initial_std_kgps", 2, 1e-3, 1e5);
  if (initial.size() == 2) p.initial_std_kgps = Eigen::Vector2d(initial[0], initial[1]);
  const std::vector<double> walk =
      c.getDoubleVector("damping_error.random_walk_kgps_per_sqrt_s", 2, 0.0, 1e4);
  if (walk.size() == 2) p.random_walk_kgps_per_sqrt_s = Eigen::Vector2d(walk[0], walk[1]);
  p.min_damping_fraction = c.getDouble("damping_error.min_damping_fraction", 0.0, 1.0);
  return p;
}

GpsOffsetParams loadGpsOffsetParams(asv_common::StrictConfig& c) {
  GpsOffsetParams p;
  p.enabled = c.getBool("gps_offset.enabled");
  p.horizontal_std_m = c.getDouble("gps_offset.horizontal_std_m", 1e-3, 1e3);
  p.vertical_std_m = c.getDouble("gps_offset.vertical_std_m", 1e-3, 1e3);
  p.time_constant_s = c.getDouble("gps_offset.time_constant_s", 1.0, 1e6);
  return p;
}

MapFixParams loadMapFixParams(asv_common::StrictConfig& c) {
  MapFixParams p;
  p.enabled = c.getBool("map_fix.enabled");
  p.max_delay_s = c.getDouble("map_fix.max_delay_s", 0.0, 60.0);
  p.gate_chi2 = c.getDouble("map_fix.gate_chi2", 0.1, 1e6);
  p.min_variance_m2 = c.getDouble("map_fix.min_variance_m2", 1e-8, 100.0);
  p.delay_motion_std_mps = c.getDouble("map_fix.delay_motion_std_mps", 0.0, 10.0);
  p.map_offset_random_walk_m_per_sqrt_s =
      c.getDouble("map_fix.map_offset_random_walk_m_per_sqrt_s", 0.0, 10.0);
  return p;
}

MbcfParams loadMbcfParams(asv_common::StrictConfig& c) {
  MbcfParams p;
  p.frontend = loadFrontendParams(c);
  p.model = loadBoatModelParams(c);
  p.gravity_mps2 = c.getDouble("gravity_mps2", 9.7, 9.9);
  p.k_p = c.getDouble("cf.k_p", 0.0, 100.0);
  p.k_i = c.getDouble("cf.k_i", 0.0, 100.0);
  p.k_accel = c.getDouble("cf.k_accel", 0.0, 100.0);
  p.k_compass = c.getDouble("cf.k_compass", 0.0, 100.0);
  p.compensate_model_acceleration = c.getBool("cf.compensate_model_acceleration");
  p.max_accel_deviation_mps2 = c.getDouble("cf.max_accel_deviation_mps2", 0.0, 100.0);
  p.max_correction_interval_s = c.getDouble("cf.max_correction_interval_s", 1e-3, 10.0);
  p.accel_bias_time_constant_s = c.getDouble("cf.accel_bias_time_constant_s", 0.0, 1e5);
  p.max_accel_bias_mps2 = c.getDouble("cf.max_accel_bias_mps2", 0.0, 5.0);
  p.reported_attitude_std_rad = c.getDouble("cf.reported_attitude_std_rad", 1e-5, M_PI);
  p.reported_angular_rate_std_radps = c.getDouble("cf.reported_angular_rate_std_radps", 1e-6, 10.0);
  p.initial_position_std_m = c.getDouble("initial.position_std_m", 1e-3, 1e4);
  p.initial_velocity_std_mps = c.getDouble("initial.velocity_std_mps", 1e-3, 100.0);
  p.environment_force = loadEnvironmentForceParams(c);
  p.damping_error = loadDampingErrorParams(c);
  p.gps_offset = loadGpsOffsetParams(c);
  p.map_fix = loadMapFixParams(c);
  return p;
}

OutputParams loadOutputParams(asv_common::StrictConfig& c) {
  OutputParams p;
  p.world_frame_type = c.getString("world_frame.type", {"local_enu", "lv95", "utm"});
  p.datum_latitude_deg = c.getDouble("world_frame.datum_latitude_deg", -90.0, 90.0);
  p.datum_longitude_deg = c.getDouble("world_frame.datum_longitude_deg", -180.0, 360.0);
  p.datum_height_m = c.getDouble("world_frame.datum_height_m", -1000.0, 10000.0);
  p.max_datum_distance_m = c.getDouble("world_frame.max_datum_distance_m", 1.0, 2.0e7);
  p.magnetic_declination_rad = c.getDouble("world_frame.magnetic_declination_rad", -M_PI, M_PI);
  p.world_frame_id = c.getString("output.world_frame_id");
  p.base_frame_id = c.getString("output.base_frame_id");
  p.publish_tf = c.getBool("output.publish_tf");
  p.tf_parent_frame = c.getString("output.tf_parent_frame");
  p.status_period_s = c.getDouble("output.status_period_s", 0.01, 60.0);
  if (p.world_frame_id.empty()) c.addError("output.world_frame_id", "must not be empty");
  if (p.base_frame_id.empty()) c.addError("output.base_frame_id", "must not be empty");
  return p;
}

}  // namespace asv_estimation
