#include "asv_model_identification/model_yaml.h"

#include <asv_common/atomic_file.h>
#include <asv_common/strict_config.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace asv_model_identification {
namespace {

std::string number(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.8g", value);
  std::string s(buffer);
  // Keep every value a YAML float so that a round number is not read as an integer key type.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

template <typename Range>
std::string list(const Range& values) {
  std::string s = "[";
  bool first = true;
  for (double v : values) {
    if (!first) s += ", ";
    s += number(v);
    first = false;
  }
  return s + "]";
}

}  // namespace

std::string modelSectionYaml(const asv_estimation::BoatModelParams& m,
                             const std::string& header_comment) {
  std::ostringstream y;
  std::istringstream comment(header_comment);
  for (std::string line; std::getline(comment, line);) y << "# " << line << "\n";
  const std::vector<double> inertia{m.inertia_kgm2.x(), m.inertia_kgm2.y(), m.inertia_kgm2.z()};
  const std::vector<double> damping(m.damping.data(), m.damping.data() + 6);
  std::vector<std::string> names;
  std::vector<double> positions, directions;
  for (const asv_estimation::ThrusterGeometry& t : m.thrusters) {
    names.push_back(t.name);
    // The file is in base_link (FLU), the core in FRD: (x, y, z)_flu = (x, -y, -z)_frd.
    positions.insert(positions.end(),
                     {t.position_frd.x(), -t.position_frd.y(), -t.position_frd.z()});
    directions.insert(directions.end(),
                      {t.direction_frd.x(), -t.direction_frd.y(), -t.direction_frd.z()});
  }
  std::string name_list = "[";
  for (std::size_t i = 0; i < names.size(); ++i) name_list += (i ? ", " : "") + names[i];
  name_list += "]";
  y << "model:\n"
    << "  mass_kg: " << number(m.mass_kg) << "  # [kg] m (given, not identified)\n"
    << "  inertia_kgm2: " << list(inertia) << "  # [kg m^2] I_phi, I_theta, I_psi\n"
    << "  damping: " << list(damping)
    << "  # D_x, D_y, D_z [kg/s], D_phi, D_theta, D_psi [kg m^2/s]\n"
    << "  restoring_z: " << number(m.restoring_z)
    << "  # [kg/s^2] G_z on (down - equilibrium_down_m)\n"
    << "  restoring_roll: " << number(m.restoring_roll) << "  # [kg m^2/s^2] G_phi\n"
    << "  restoring_pitch: " << number(m.restoring_pitch) << "  # [kg m^2/s^2] G_theta\n"
    << "  equilibrium_down_m: " << number(m.equilibrium_down_m)
    << "  # [m] down coordinate of the resting CoG in the world frame\n"
    << "  integration_dt_s: " << number(m.integration_dt_s) << "  # [s] fixed Euler step\n"
    << "  force_noise_density: " << number(m.force_noise_density)
    << "  # [N/sqrt(Hz)] unmodelled force tau_e\n"
    << "  torque_noise_density: " << number(m.torque_noise_density)
    << "  # [N m/sqrt(Hz)] unmodelled torque tau_e\n"
    << "  max_thrust_n: " << number(m.max_thrust_n) << "  # [N] larger commands are absurd\n"
    << "  command_timeout_s: " << number(m.command_timeout_s)
    << "  # [s] thrust falls to zero without a fresh command\n"
    << "  thrust_commands: " << (m.thrust_commands ? "true" : "false")
    << "  # false = the thrust an unknown force (no thruster commands)\n"
    << "  unknown_thrust:\n"
    << "    accel_random_walk_mps2_per_sqrt_s: "
    << number(m.unknown_thrust_accel_random_walk_mps2_per_sqrt_s) << "  # [m/s^2/sqrt(s)]\n"
    << "    initial_accel_std_mps2: " << number(m.unknown_thrust_initial_accel_std_mps2)
    << "  # [m/s^2]\n"
    << "    yaw_accel_noise_radps2_per_sqrt_hz: "
    << number(m.unknown_thrust_yaw_accel_noise_radps2_per_sqrt_hz) << "  # [rad/s^2/sqrt(Hz)]\n"
    << "  thrusters:\n"
    << "    names: " << name_list << "  # names used in asv_msgs/ThrusterCommand\n"
    << "    positions_flu_m: " << list(positions)
    << "  # [m] x y z per thruster in base_link (FLU)\n"
    << "    directions_flu: " << list(directions) << "  # unit push direction per thruster (FLU)\n";
  return y.str();
}

std::string replaceModelSection(const std::string& base_yaml, const std::string& model_section) {
  std::vector<std::string> lines;
  std::istringstream in(base_yaml);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::size_t begin = lines.size();
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].compare(0, 6, "model:") == 0) {
      begin = i;
      break;
    }
  }
  if (begin == lines.size())
    throw std::runtime_error("the base configuration has no top-level 'model:' section");
  std::size_t end = begin + 1;
  // The block ends at the next line that starts in column 0 (a key or a comment of the next one).
  while (end < lines.size() && (lines[end].empty() || lines[end][0] == ' ')) ++end;
  std::string out;
  for (std::size_t i = 0; i < begin; ++i) out += lines[i] + "\n";
  out += model_section;
  for (std::size_t i = end; i < lines.size(); ++i) out += lines[i] + "\n";
  return out;
}

std::string extractModelSection(const std::string& base_yaml) {
  const std::string marker = "@@MODEL@@\n";
  const std::string replaced = replaceModelSection(base_yaml, marker);
  const std::size_t at = replaced.find(marker);
  // The block is what replaceModelSection dropped: same prefix, same suffix.
  const std::size_t suffix = replaced.size() - at - marker.size();
  return base_yaml.substr(at, base_yaml.size() - at - suffix);
}

asv_estimation::BoatModelParams parseModelSection(const std::string& yaml_text) {
  asv_common::StrictConfig config =
      asv_common::StrictConfig::fromString(yaml_text, "model section");
  const asv_estimation::BoatModelParams model = asv_estimation::loadBoatModelParams(config);
  config.finish();
  return model;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeFileAtomically(const std::string& path, const std::string& contents) {
  asv_common::writeFileAtomically(path, contents);  // throws AtomicWriteError (a runtime_error)
}

}  // namespace asv_model_identification
