// anchor_session: runs the anchoring smoother over one session (no ROS master needed).
//
//   anchor_session --estimator est.tum --gps gps.tum --registrations reg.csv
//                  --session-id apr2026 --anchor-out map.pcd.anchor.yaml
//                  [--anchor-in map.pcd.anchor.yaml] [--map-file map.pcd]
//                  [--states-out states.csv] [--trajectory-out smoothed.tum]
//                  [--summary-out summary.md] [--config anchor_smoother.yaml]
//                  [--frame-id map] [--datum "ENU 47.32023 8.553017 406.0"]
// Formats: README.md of this package.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <string>

#include "asv_common/strict_config.h"
#include "asv_evaluation/file_io.h"
#include "asv_map_anchoring/anchor_file.h"
#include "asv_map_anchoring/anchor_smoother.h"
#include "asv_map_anchoring/session_io.h"

namespace am = asv_map_anchoring;

namespace {

const char* kUsage =
    "usage: anchor_session --estimator EST.tum --gps GPS.tum --registrations REG.csv\n"
    "         --session-id ID --anchor-out ANCHOR.yaml [--anchor-in ANCHOR.yaml]\n"
    "         [--map-file MAP.pcd] [--states-out STATES.csv] [--trajectory-out OUT.tum]\n"
    "         [--summary-out SUMMARY.md] [--config CONFIG.yaml] [--frame-id map]\n"
    "         [--datum \"ENU 47.32023 8.553017 406.0\"] [--map-started-at T]\n"
    "  EST.tum  the estimator's trajectory (TUM: t x y z qx qy qz qw), relative motion only\n"
    "  GPS.tum  raw GPS fixes at base_link in the same world frame (TUM)\n"
    "  REG.csv  accepted registrations to the map: header t,x,y,z,var_x,var_y,var_z or\n"
    "           t,x,y,z,cov_xx,cov_xy,cov_xz,cov_yy,cov_yz,cov_zz; '-' for none\n"
    "  without --anchor-in the anchor prior is the GPS-offset statistics of the config; for the\n"
    "  session that started the map give instead --map-started-at T, the stamp [s] of its first\n"
    "  sweep (the map inherits the GPS offset of that moment)\n";

std::vector<am::TimedPosition> positionsOf(const asv_evaluation::Trajectory& trajectory) {
  std::vector<am::TimedPosition> out;
  out.reserve(trajectory.samples().size());
  for (const auto& s : trajectory.samples()) out.push_back({s.t, s.position});
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> args{
      {"--config", std::string(ASV_MAP_ANCHORING_CONFIG_DIR) + "/anchor_smoother.yaml"},
      {"--frame-id", "map"},
      {"--datum", "ENU 47.32023 8.553017 406.0"},
      {"--map-file", "map.pcd"}};
  const std::vector<std::string> known{
      "--estimator", "--gps",      "--registrations", "--session-id",     "--anchor-out",
      "--anchor-in", "--map-file", "--states-out",    "--trajectory-out", "--summary-out",
      "--config",    "--frame-id", "--datum",         "--map-started-at"};
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if (key == "-h" || key == "--help") {
      std::cout << kUsage;
      return 0;
    }
    if (std::find(known.begin(), known.end(), key) == known.end() || i + 1 >= argc) {
      std::cerr << "anchor_session: unknown option or missing value: " << key << "\n" << kUsage;
      return 2;
    }
    args[key] = argv[++i];
  }
  for (const char* required :
       {"--estimator", "--gps", "--registrations", "--session-id", "--anchor-out"}) {
    if (!args.count(required)) {
      std::cerr << "anchor_session: " << required << " is required\n" << kUsage;
      return 2;
    }
  }
  try {
    if (args.count("--map-started-at") && args.count("--anchor-in"))
      throw std::invalid_argument(
          "--map-started-at and --anchor-in exclude each other (the session that started the map "
          "has no earlier anchor)");
    asv_common::StrictConfig config = asv_common::StrictConfig::fromFile(args["--config"]);
    const am::SmootherParams params = am::readSmootherParams(&config);
    config.finish();

    am::SessionInput input;
    input.estimator = positionsOf(asv_evaluation::readTum(args["--estimator"]));
    input.gps = positionsOf(asv_evaluation::readTum(args["--gps"]));
    if (args["--registrations"] != "-")
      input.registrations = am::readRegistrationsCsv(args["--registrations"]);

    am::AnchorRecord record;
    record.map_file = args["--map-file"];
    record.frame_id = args["--frame-id"];
    record.datum = args["--datum"];
    if (args.count("--anchor-in")) {
      const am::AnchorRecord previous =
          am::readAnchorFile(args["--anchor-in"], record.frame_id, record.datum);
      if (previous.map_file != record.map_file)
        throw am::AnchorFileError(args["--anchor-in"] + ": anchor belongs to map '" +
                                  previous.map_file + "', not '" + record.map_file + "'");
      for (const std::string& s : previous.sessions)
        if (s == args["--session-id"])
          throw am::AnchorFileError(args["--anchor-in"] + ": session '" + s +
                                    "' is already fused into this anchor (fusing it twice would "
                                    "make the anchor overconfident)");
      input.anchor_prior.available = true;
      input.anchor_prior.mean = previous.anchor_m;
      input.anchor_prior.covariance = previous.covariance_m2;
      record.sessions = previous.sessions;
    }
    if (args.count("--map-started-at")) {
      std::size_t used = 0;
      const std::string& text = args["--map-started-at"];
      input.map_start_time_s = std::stod(text, &used);
      if (used != text.size())
        throw std::invalid_argument("--map-started-at: not a number: " + text);
    }

    const am::SmootherResult result = am::smoothSession(input, params);
    const std::string summary = am::toSummaryMarkdown(result);
    std::cout << summary;
    if (!result.anchor_observed)
      std::cerr << "anchor_session: no registration in this session: the anchor is unchanged\n";
    if (!result.converged)
      std::cerr << "anchor_session: WARNING: solver did not report convergence\n";

    record.sessions.push_back(args["--session-id"]);
    record.anchor_m = result.anchor;
    record.covariance_m2 = result.anchor_covariance;
    am::writeAnchorFile(args["--anchor-out"], record);
    if (args.count("--states-out"))
      am::writeFileAtomically(args["--states-out"], am::toStatesCsv(result));
    if (args.count("--summary-out")) am::writeFileAtomically(args["--summary-out"], summary);
    if (args.count("--trajectory-out")) {
      asv_evaluation::Trajectory smoothed("anchor_smoothed");
      for (const am::GridState& s : result.states) {
        asv_evaluation::TrajectorySample sample;
        sample.t = s.t;
        sample.position = s.position;
        smoothed.append(sample);
      }
      asv_evaluation::writeTum(args["--trajectory-out"], smoothed);
    }
  } catch (const std::exception& e) {
    std::cerr << "anchor_session: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
