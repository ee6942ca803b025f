// process_bag: the stack's main job without rviz and without a ROS master.
//
// Reads one recorded or simulated bag in message order, runs the three estimators (IC, MB3D,
// MBCF), assembles the nodding laser with the poses of one of them, keeps the map (ICP + dynamic
// probability, continuing a map of an earlier session when given one) and writes a results
// folder: output.bag (odometry of each filter, TF, sweeps, corrected poses), trajectories (TUM and
// CSV, map frame), map.pcd, and the evaluation when ground truth is present. Every algorithm is the
// code the nodelets run; only the plumbing differs. Same input, same output bytes.
#include <ros/package.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bag_processor.h"

namespace {

// The usage on stdout with status 0 for --help, on stderr with status 2 after an error.
[[noreturn]] void usage(const std::string& error) {
  std::ostream& out = error.empty() ? std::cout : std::cerr;
  if (!error.empty()) out << "process_bag: " << error << "\n";
  out << "usage: process_bag --input BAG --output DIR [--config YAML] [--previous-map PCD] "
         "[--strict]\n"
         "  --config        headless configuration (default: launch_files/config/headless.yaml)\n"
         "  --previous-map  map.pcd of an earlier session to continue (months-apart sessions);\n"
         "                  with map.feedback its sidecar <PCD>.anchor.yaml anchors the map\n"
         "  --quiet         no progress line\n"
         "  --strict        exit with status 3 when a filter diverged (the results are written)\n"
         "  --help          this text\n";
  std::exit(error.empty() ? 0 : 2);
}

}  // namespace

int main(int argc, char** argv) {
  asv_headless::ProcessOptions options;
  std::string config_path;
  bool strict = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") {
      usage("");
    } else if (arg == "--input") {
      options.input_bag = value();
    } else if (arg == "--output") {
      options.output_dir = value();
    } else if (arg == "--config") {
      config_path = value();
    } else if (arg == "--previous-map") {
      options.previous_map = value();
    } else if (arg == "--strict") {
      strict = true;
    } else if (arg == "--quiet") {
      options.show_progress = false;
    } else {
      usage("unknown argument " + arg);
    }
  }
  if (options.input_bag.empty()) usage("--input is required");
  if (options.output_dir.empty()) usage("--output is required");
  try {
    if (config_path.empty()) {
      const std::string share = ros::package::getPath("launch_files");
      if (share.empty()) throw std::runtime_error("package launch_files not found: pass --config");
      config_path = share + "/config/headless.yaml";
    }
    asv_headless::loadProcessConfig(config_path, &options);
    asv_headless::BagProcessor processor(options);
    const asv_headless::ProcessSummary summary = processor.run();
    std::cout << summary.markdown;
    if (strict && !summary.diverged_filters.empty()) {
      std::cerr << "process_bag: --strict: diverged:";
      for (const std::string& name : summary.diverged_filters) std::cerr << " " << name;
      std::cerr << " (see summary.md)\n";
      return 3;
    }
  } catch (const std::exception& e) {
    std::cerr << "process_bag: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
