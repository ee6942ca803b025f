// score_map: a simulated session's map.pcd scored against the scene truth (map_truth_score.h),
// optionally with its accepted registrations checked against the true trajectory.
#include <asv_common/strict_config.h>
#include <asv_evaluation/file_io.h>
#include <asv_evaluation/trajectory.h>
#include <asv_map_maintenance/map_io.h>
#include <asv_map_maintenance/params.h>
#include <ros/package.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "map_truth_score.h"

namespace {

namespace mm = asv_map_maintenance;
namespace ae = asv_evaluation;

const char* kUsage =
    "usage: score_map --map PCD --sessions LABELS [--map-config YAML] [--tolerance M]\n"
    "                 [--registrations CSV --truth TUM [--max-error M]] [--yaml OUT]\n"
    "  --map            map.pcd written by process_bag or the map node\n"
    "  --sessions       scene label of every session the map has seen, oldest first, e.g.\n"
    "                   october,april,october (asv_simulation's ShoreScene variants)\n"
    "  --map-config     map maintenance YAML whose thresholds classify the points (default:\n"
    "                   asv_map_maintenance/config/map_maintenance.yaml)\n"
    "  --tolerance      [m] a point this close to a true surface lies on it (default 0.3)\n"
    "  --registrations  registrations.csv of the latest session; with --truth (its\n"
    "                   ground_truth.tum) each accepted registration's position error is\n"
    "                   measured after the map's offset; over --max-error (default 1 m) counts\n"
    "  --yaml           also write the figures as YAML (atomically) to OUT\n";

[[noreturn]] void usage(const std::string& error, int code = 2) {
  if (!error.empty()) std::cerr << "score_map: " << error << "\n";
  (code == 0 ? std::cout : std::cerr) << kUsage;
  std::exit(code);
}

std::vector<std::string> splitCommas(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

struct RegistrationErrors {
  std::size_t checked = 0, over_bound = 0, outside_truth = 0;
  double median_m = 0.0, max_m = 0.0;
};

// Error [m] of each accepted registration's position, map offset taken out, against the truth.
RegistrationErrors checkRegistrations(const std::string& csv_path, const std::string& truth_path,
                                      const Eigen::Vector3d& map_offset_m, double bound_m) {
  const ae::Trajectory truth = ae::readTum(truth_path);
  std::ifstream in(csv_path);
  if (!in) throw std::runtime_error(csv_path + ": cannot open");
  std::string line;
  std::getline(in, line);  // header
  RegistrationErrors r;
  std::vector<double> errors;
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(fields, cell, ',')) v.push_back(std::stod(cell));
    if (v.size() < 4) throw std::runtime_error(csv_path + ": short line '" + line + "'");
    ae::TrajectorySample at;
    if (!truth.interpolate(v[0], 1.0, &at)) {
      ++r.outside_truth;
      continue;
    }
    const double e = (Eigen::Vector3d(v[1], v[2], v[3]) - map_offset_m - at.position).norm();
    errors.push_back(e);
    r.over_bound += e > bound_m ? 1 : 0;
  }
  r.checked = errors.size();
  if (!errors.empty()) {
    std::sort(errors.begin(), errors.end());
    r.median_m = errors[errors.size() / 2];
    r.max_m = errors.back();
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::string map_path, sessions, map_config, registrations, truth, yaml_out;
  asv_headless::TruthScoreParams params;
  double max_error_m = 1.0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") usage("", 0);
    if (arg == "--map") {
      map_path = value();
    } else if (arg == "--sessions") {
      sessions = value();
    } else if (arg == "--map-config") {
      map_config = value();
    } else if (arg == "--tolerance") {
      params.surface_tolerance_m = std::atof(value().c_str());
    } else if (arg == "--registrations") {
      registrations = value();
    } else if (arg == "--truth") {
      truth = value();
    } else if (arg == "--max-error") {
      max_error_m = std::atof(value().c_str());
    } else if (arg == "--yaml") {
      yaml_out = value();
    } else {
      usage("unknown argument " + arg);
    }
  }
  if (map_path.empty() || sessions.empty()) usage("--map and --sessions are required");
  if (registrations.empty() != truth.empty()) usage("--registrations and --truth go together");
  if (!(params.surface_tolerance_m > 0.0) || !(max_error_m > 0.0))
    usage("--tolerance and --max-error must be positive");
  try {
    if (map_config.empty()) {
      const std::string share = ros::package::getPath("asv_map_maintenance");
      if (share.empty())
        throw std::runtime_error("asv_map_maintenance not found: pass --map-config");
      map_config = share + "/config/map_maintenance.yaml";
    }
    asv_common::StrictConfig c = asv_common::StrictConfig::fromFile(map_config);
    const mm::MapMaintenanceParams map_params = mm::readParams(&c);
    mm::readNodeParams(&c);
    c.finish();
    const std::unique_ptr<mm::PointMap> map =
        mm::loadMap(map_path, map_params.map, map_params.map_filters);
    std::vector<mm::PointState> states(map->size());
    for (std::size_t i = 0; i < map->size(); ++i) states[i] = map->state(i);
    const asv_headless::MapTruthScore score = asv_headless::scoreMapAgainstScenes(
        map->positions(), states, splitCommas(sessions), params);
    std::ostringstream md, yaml;
    md << asv_headless::toMarkdown(score);
    yaml << asv_headless::toYaml(score);
    if (!registrations.empty()) {
      const RegistrationErrors r =
          checkRegistrations(registrations, truth, score.map_offset_m, max_error_m);
      md << "\nRegistrations: " << r.checked << " checked against the truth, " << r.over_bound
         << " more than " << max_error_m << " m off (median " << std::setprecision(3) << r.median_m
         << " m, max " << r.max_m << " m)";
      if (r.outside_truth) md << ", " << r.outside_truth << " outside the true trajectory";
      md << ".\n";
      yaml << "registrations_checked: " << r.checked
           << "\nregistrations_over_bound: " << r.over_bound
           << "\nregistration_error_median_m: " << r.median_m
           << "\nregistration_error_max_m: " << r.max_m << "\n";
    }
    std::cout << md.str();
    if (!yaml_out.empty()) ae::writeFileAtomically(yaml_out, yaml.str());
  } catch (const std::exception& e) {
    std::cerr << "score_map: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
