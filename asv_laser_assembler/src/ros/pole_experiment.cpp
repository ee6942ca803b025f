// pole_experiment: the paper's pole experiment (Hitz et al. 2014, Sec. 3.2, Fig. 6) on a bag.
// Every pose source assembles the same scans; the pole is extracted by intensity (and an
// optional box), a line is fitted per sweep, and RMS / inclination are summarised per source.
//   pole_experiment --bag in.bag --config assembler.yaml --min-intensity 3000
//                   --source baseline_2d=odom:/mbcf/odometry:flat --source mbcf=odom:/mbcf/odometry
//                   --source ground_truth=odom:/ground_truth/odometry [--source ic=tum:ic.tum]
//                   [--region xmin,ymin,zmin,xmax,ymax,zmax] [--min-points 10] --out-dir DIR
//                   [--prism-topic /ground_truth/prism [--prism-frame prism]]
//                   [--plot] [--baseline NAME [--max-rms-ratio 0.3333]
//                   [--max-median-inclination-deg 1.0] [--min-sweeps 40]]
// Writes DIR/pole_sweeps.csv, DIR/pole_summary.csv and with --plot DIR/pole_boxplots.png.
// With --baseline every other source is checked against it (median line RMS at most
// max-rms-ratio times the baseline's, median inclination at most the limit, enough sweeps);
// the verdict is printed and a failed check exits with status 3.
// odom:<topic>@<bag> reads the odometry from a second bag (e.g. an estimator run over in.bag).
// --prism-topic: as in the paper, the boat's position comes from the theodolite's prism track
// (geometry_msgs/PointStamped) for every source, which then contributes its attitude only.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

#include <ros/time.h>

#include "asv_laser_assembler/file_io.h"
#include "asv_laser_assembler/pole_analysis.h"
#include "cli_common.h"

using namespace asv_laser_assembler;  // NOLINT: small command

namespace {

double parseNumber(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(value)) {
    throw std::invalid_argument(option + ": '" + text + "' is not a finite number");
  }
  return value;
}

std::vector<double> parseNumbers(const std::string& text, std::size_t expected) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(parseNumber("--region", item));
  if (v.size() != expected)
    throw std::invalid_argument("expected " + std::to_string(expected) + " numbers: " + text);
  return v;
}

std::string executableDir() {
  char buffer[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  if (n <= 0) return ".";
  const std::string path(buffer, static_cast<std::size_t>(n));
  return path.substr(0, path.find_last_of('/'));
}

}  // namespace

namespace {
const char* const kUsage =
    "usage: pole_experiment --bag IN.bag --config assembler.yaml --min-intensity I\n"
    "         --source NAME=odom:TOPIC[:flat] [--source ...] --out-dir DIR [--plot]\n"
    "         [--region x0,y0,z0,x1,y1,z1] [--prism-topic TOPIC [--prism-frame FRAME]]\n"
    "         [--baseline NAME [--max-rms-ratio R] [--max-median-inclination-deg D]\n"
    "          [--min-sweeps N]] [--min-points N] [--scan-topic TOPIC] [--encoder-topic TOPIC]\n"
    "  --help  this text (asv_laser_assembler/README.md explains each option)\n";
}  // namespace

int main(int argc, char** argv) {
  try {
    const Arguments args(argc, argv, {"--plot"}, kUsage);
    ros::Time::init();
    BagAssemblyOptions base;
    base.bag_path = args.require("--bag");
    loadConfig(args.require("--config"), &base);
    base.no_return_rays_wanted = false;  // the pole is measured on the points alone
    base.scan_topic = args.get("--scan-topic", base.scan_topic);
    base.encoder_topic = args.get("--encoder-topic", base.encoder_topic);
    base.prism_topic = args.get("--prism-topic", "");
    base.prism_frame = args.get("--prism-frame", base.prism_frame);
    PoleExtraction extraction;
    extraction.min_intensity =
        static_cast<float>(parseNumber("--min-intensity", args.require("--min-intensity")));
    const double min_points = parseNumber("--min-points", args.get("--min-points", "10"));
    if (min_points < 2.0 || min_points > 1e9)
      throw std::invalid_argument("--min-points must be >= 2");
    extraction.min_points = static_cast<std::size_t>(min_points);
    if (args.has("--region")) {
      const std::vector<double> r = parseNumbers(args.require("--region"), 6);
      extraction.use_region = true;
      extraction.region_min = Eigen::Vector3d(r[0], r[1], r[2]);
      extraction.region_max = Eigen::Vector3d(r[3], r[4], r[5]);
    }
    const std::string out_dir = args.require("--out-dir");
    const std::vector<std::string> sources = args.all("--source");
    if (sources.empty()) throw std::invalid_argument("give at least one --source NAME=SPEC");

    std::vector<PoleSweepRecord> records;
    for (const std::string& spec : sources) {
      const std::size_t eq = spec.find('=');
      if (eq == std::string::npos || eq == 0)
        throw std::invalid_argument("--source wants NAME=SPEC: " + spec);
      BagAssemblyOptions options = base;
      const std::string name = spec.substr(0, eq);
      options.pose_source = PoseSource::parse(spec.substr(eq + 1));
      std::size_t index = 0;
      const AssemblerCounters counters = assembleBag(options, [&](const Sweep& sweep) {
        PoleSweepRecord record;
        record.source = name;
        record.sweep_index = index++;
        record.start_time = sweep.start_time;
        record.result = analysePole(sweep, extraction);
        records.push_back(record);
      });
      const std::string position =
          options.prism_topic.empty() ? "" : ", position from the prism " + options.prism_topic;
      std::printf("%s (%s%s): %zu sweeps; %s\n", name.c_str(),
                  options.pose_source.describe().c_str(), position.c_str(), index,
                  summarise(counters).c_str());
    }
    writeFileAtomically(out_dir + "/pole_sweeps.csv", poleSweepsCsv(records));
    const std::string summary = poleSummaryCsv(records);
    writeFileAtomically(out_dir + "/pole_summary.csv", summary);
    std::printf("%s", summary.c_str());
    int status = 0;
    if (args.has("--baseline")) {
      PoleCheckCriteria criteria;
      criteria.baseline = args.require("--baseline");
      criteria.max_rms_ratio =
          parseNumber("--max-rms-ratio", args.get("--max-rms-ratio", "0.333333"));
      criteria.max_median_inclination_deg = parseNumber(
          "--max-median-inclination-deg", args.get("--max-median-inclination-deg", "1.0"));
      const double min_sweeps = parseNumber("--min-sweeps", args.get("--min-sweeps", "40"));
      if (!(criteria.max_rms_ratio > 0.0) || !(criteria.max_median_inclination_deg > 0.0) ||
          min_sweeps < 1.0 || min_sweeps > 1e9) {
        throw std::invalid_argument(
            "--max-rms-ratio and --max-median-inclination-deg must be > 0, --min-sweeps >= 1");
      }
      criteria.min_sweeps = static_cast<std::size_t>(min_sweeps);
      const PoleCheckOutcome outcome = checkPoleSources(records, criteria);
      std::printf("%spole check: %s\n", outcome.report.c_str(),
                  outcome.passed ? "PASSED" : "FAILED");
      status = outcome.passed ? 0 : 3;
    }
    if (args.has("--plot")) {
      const std::string command = "/usr/bin/python3 '" + executableDir() +
                                  "/plot_pole_experiment.py' '" + out_dir + "/pole_sweeps.csv' '" +
                                  out_dir + "/pole_boxplots.png'";
      if (std::system(command.c_str()) != 0) throw std::runtime_error("plot failed: " + command);
    }
    return status;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pole_experiment: %s\n%s", e.what(), kUsage);
    return 1;
  }
}
