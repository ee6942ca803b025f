// simulate_mission --scenario <yaml> --output <bag> [--seed N] [--duration s] [--session label]
//                  [--start-epoch YYYY-MM-DDTHH:MM:SSZ]
// Writes a mission bag without a ROS master and prints a one-line summary.
#include <asv_common/strict_config.h>
#include <ros/time.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "asv_simulation/scenario.h"
#include "bag_writer.h"

namespace {

// The usage on stdout with status 0 for --help, on stderr with status 2 after a problem.
int usage(const std::string& problem) {
  std::ostream& out = problem.empty() ? std::cout : std::cerr;
  if (!problem.empty()) out << "simulate_mission: " << problem << "\n";
  out << "usage: simulate_mission --scenario <yaml> --output <bag> [--seed N] "
         "[--duration seconds] [--session label] [--start-epoch YYYY-MM-DDTHH:MM:SSZ]\n";
  return problem.empty() ? 0 : 2;
}

bool parseNumber(const std::string& text, double* value) {
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0' && std::isfinite(*value);
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path, output_path, session, start_epoch;
  double seed = -1.0, duration_s = -1.0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") return usage("");
    if (i + 1 >= argc) return usage("missing value after " + arg);
    const std::string value = argv[++i];
    if (arg == "--scenario") {
      scenario_path = value;
    } else if (arg == "--output") {
      output_path = value;
    } else if (arg == "--session") {
      session = value;
      for (char ch : session) {
        if (!(std::islower(static_cast<unsigned char>(ch)) ||
              std::isdigit(static_cast<unsigned char>(ch)) || ch == '_')) {
          return usage("--session takes lower-case letters, digits and '_', got '" + value + "'");
        }
      }
    } else if (arg == "--start-epoch") {
      start_epoch = value;
      std::int64_t unused = 0;
      if (!asv_simulation::parseUtcTimestamp(value, &unused)) {
        return usage("--start-epoch needs YYYY-MM-DDTHH:MM:SSZ, got '" + value + "'");
      }
    } else if (arg == "--seed") {
      if (!parseNumber(value, &seed) || seed < 0.0 || seed > 2147483647.0 ||
          seed != std::floor(seed)) {
        return usage("--seed needs a non-negative integer, got '" + value + "'");
      }
    } else if (arg == "--duration") {
      if (!parseNumber(value, &duration_s) || duration_s <= 0.0 || duration_s > 86400.0) {
        return usage("--duration needs seconds in (0, 86400], got '" + value + "'");
      }
    } else {
      return usage("unknown option " + arg);
    }
  }
  if (scenario_path.empty() || output_path.empty())
    return usage("--scenario and --output are required");
  ros::Time::init();
  try {
    asv_simulation::Scenario scenario = asv_simulation::loadScenarioFile(scenario_path);
    if (seed >= 0.0) scenario.seed = static_cast<std::uint64_t>(seed);
    if (!session.empty()) scenario.session = session;
    if (!start_epoch.empty()) {
      scenario.start_epoch_utc = start_epoch;
      asv_simulation::parseUtcTimestamp(start_epoch, &scenario.start_epoch_unix_s);
    }
    if (duration_s < 0.0) duration_s = scenario.duration_s;
    const asv_simulation::MissionSummary s =
        asv_simulation::writeMissionBag(scenario, duration_s, output_path);
    std::printf(
        "simulate_mission: %s: %.1f s, %ld messages, true distance %.1f m, mean GPS error %.2f m "
        "(session %s, seed %llu)\n",
        output_path.c_str(), s.duration_s, s.messages, s.true_distance_m, s.mean_gps_error_m,
        scenario.session.c_str(), static_cast<unsigned long long>(scenario.seed));
  } catch (const std::exception& e) {
    std::cerr << "simulate_mission: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
