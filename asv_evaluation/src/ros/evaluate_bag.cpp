// evaluate: the paper's evaluation of any bag(s) holding estimator odometry, raw GPS and ground
// truth.
//
//   evaluate --output DIR BAG [BAG ...] [--filters ic,mb3d,mbcf] [--truth odometry|prism]
//            [--prism-lever-arm X Y Z] [--prism-attitude-from NAME] [--datum LAT LON ALT]
//            [--discontinuity-period S] [--gps-lever-arm X Y Z]
//
// Streams are read by topic (/ground_truth/odometry, /ground_truth/prism, /gps/fix,
// /<filter>/odometry), aligned by interpolation and written as DIR/trajectories/*.tum,
// DIR/metrics.csv and DIR/evaluation.md. Figures: plot_evaluation.py DIR. The GPS baseline is
// judged at base_link: the antenna's mounting comes from the bag's /tf_static (a direct
// base_link -> antenna transform) unless --gps-lever-arm gives it.
#include <asv_common/bag_errors.h>
#include <geometry_msgs/PointStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/NavSatFix.h>
#include <sys/stat.h>
#include <tf2_msgs/TFMessage.h>
#include <GeographicLib/LocalCartesian.hpp>

#include <cstdlib>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "asv_evaluation/file_io.h"
#include "asv_evaluation/report.h"
#include "asv_evaluation/ros/conversions.h"

namespace ae = asv_evaluation;

namespace {

struct Arguments {
  std::vector<std::string> bags;
  std::string output;
  std::vector<std::string> filters{"ic", "mb3d", "mbcf"};
  std::string truth = "odometry";
  Eigen::Vector3d prism_lever_arm{0.0, 0.0, 1.16};  // [m] in base_link (paper Section 3.1)
  std::string prism_attitude_from;                  // filter whose attitude corrects the lever arm
  double datum_lat = 47.32023, datum_lon = 8.553017, datum_alt = 406.0;  // docs/conventions.md
  double discontinuity_period = 0.0;
  bool gps_lever_arm_given = false;
  Eigen::Vector3d gps_lever_arm = Eigen::Vector3d::Zero();  // [m] antenna in base_link
};

// The usage on stdout with status 0 for --help, on stderr with status 2 after an error.
[[noreturn]] void usage(const std::string& error) {
  std::ostream& out = error.empty() ? std::cout : std::cerr;
  if (!error.empty()) out << "evaluate: " << error << "\n";
  out << "usage: evaluate --output DIR BAG [BAG ...] [--filters ic,mb3d,mbcf]\n"
         "         [--truth odometry|prism] [--prism-lever-arm X Y Z]\n"
         "         [--prism-attitude-from FILTER] [--datum LAT LON ALT]\n"
         "         [--discontinuity-period S] [--gps-lever-arm X Y Z] [--help]\n";
  std::exit(error.empty() ? 0 : 2);
}

double number(const std::string& text, const std::string& option) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v))
    usage("option " + option + ": '" + text + "' is not a number");
  return v;
}

Arguments parse(int argc, char** argv) {
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto next = [&](int count) {
      if (i + count >= argc) usage(arg + " needs " + std::to_string(count) + " value(s)");
    };
    if (arg == "--help" || arg == "-h") {
      usage("");
    } else if (arg == "--output") {
      next(1);
      a.output = argv[++i];
    } else if (arg == "--filters") {
      next(1);
      a.filters.clear();
      std::stringstream list(argv[++i]);
      for (std::string f; std::getline(list, f, ',');)
        if (!f.empty()) a.filters.push_back(f);
    } else if (arg == "--truth") {
      next(1);
      a.truth = argv[++i];
      if (a.truth != "odometry" && a.truth != "prism") usage("--truth is odometry or prism");
    } else if (arg == "--prism-lever-arm") {
      next(3);
      for (int k = 0; k < 3; ++k) a.prism_lever_arm[k] = number(argv[++i], arg);
    } else if (arg == "--gps-lever-arm") {
      next(3);
      for (int k = 0; k < 3; ++k) a.gps_lever_arm[k] = number(argv[++i], arg);
      a.gps_lever_arm_given = true;
    } else if (arg == "--prism-attitude-from") {
      next(1);
      a.prism_attitude_from = argv[++i];
    } else if (arg == "--datum") {
      next(3);
      a.datum_lat = number(argv[++i], arg);
      a.datum_lon = number(argv[++i], arg);
      a.datum_alt = number(argv[++i], arg);
    } else if (arg == "--discontinuity-period") {
      next(1);
      a.discontinuity_period = number(argv[++i], arg);
    } else if (arg.rfind("--", 0) == 0) {
      usage("unknown option " + arg);
    } else {
      a.bags.push_back(arg);
    }
  }
  if (a.output.empty()) usage("--output is required");
  if (a.bags.empty()) usage("no bag given");
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  const Arguments args = parse(argc, argv);
  const GeographicLib::LocalCartesian datum(args.datum_lat, args.datum_lon, args.datum_alt);

  ae::Trajectory truth_odometry("ground_truth"), prism("prism"), gps("gps");
  std::map<std::string, ae::Trajectory> estimates;
  for (const std::string& f : args.filters) estimates.emplace(f, ae::Trajectory(f));
  std::size_t gps_without_fix = 0;
  std::string gps_frame;
  std::map<std::string, Eigen::Vector3d> base_link_children;  // /tf_static: child -> t_base_child

  for (const std::string& path : args.bags) {
    rosbag::Bag bag;
    try {
      bag.open(path, rosbag::bagmode::Read);
    } catch (const rosbag::BagException& e) {
      std::cerr << "evaluate: " << asv_common::bagReadError("cannot read bag", path, e.what())
                << "\n";
      return 1;
    }
    std::vector<std::string> topics{"/ground_truth/odometry", "/ground_truth/prism", "/gps/fix",
                                    "/tf_static"};
    for (const std::string& f : args.filters) topics.push_back("/" + f + "/odometry");
    rosbag::View view(bag, rosbag::TopicQuery(topics));
    for (const rosbag::MessageInstance& m : view) {
      const std::string& topic = m.getTopic();
      if (topic == "/ground_truth/odometry") {
        if (auto o = m.instantiate<nav_msgs::Odometry>())
          truth_odometry.append(ae::trajectorySampleFromOdometry(*o));
      } else if (topic == "/ground_truth/prism") {
        if (auto p = m.instantiate<geometry_msgs::PointStamped>()) {
          ae::TrajectorySample s;
          s.t = p->header.stamp.toSec();
          s.position = Eigen::Vector3d(p->point.x, p->point.y, p->point.z);
          prism.append(s);
        }
      } else if (topic == "/gps/fix") {
        if (auto fix = m.instantiate<sensor_msgs::NavSatFix>()) {
          if (fix->status.status < sensor_msgs::NavSatStatus::STATUS_FIX) {
            ++gps_without_fix;
            continue;
          }
          ae::TrajectorySample s;
          s.t = fix->header.stamp.toSec();
          datum.Forward(fix->latitude, fix->longitude, fix->altitude, s.position.x(),
                        s.position.y(), s.position.z());
          gps.append(s);
          if (gps_frame.empty()) gps_frame = fix->header.frame_id;
        }
      } else if (topic == "/tf_static") {
        if (auto tf = m.instantiate<tf2_msgs::TFMessage>())
          for (const geometry_msgs::TransformStamped& t : tf->transforms)
            if (t.header.frame_id == "base_link")
              base_link_children[t.child_frame_id] = Eigen::Vector3d(
                  t.transform.translation.x, t.transform.translation.y, t.transform.translation.z);
      } else {
        const std::string name = topic.substr(1, topic.find('/', 1) - 1);
        if (auto o = m.instantiate<nav_msgs::Odometry>())
          estimates.at(name).append(ae::trajectorySampleFromOdometry(*o));
      }
    }
  }

  ae::Trajectory truth("ground_truth");
  if (args.truth == "odometry") {
    truth = truth_odometry;
  } else {
    const ae::Trajectory* attitude = nullptr;
    if (!args.prism_attitude_from.empty()) {
      const auto it = estimates.find(args.prism_attitude_from);
      if (it == estimates.end()) usage("--prism-attitude-from names no evaluated filter");
      attitude = &it->second;
    }
    truth = ae::mountedPointToBaseLink(prism, args.prism_lever_arm, attitude, attitude != nullptr,
                                       ae::AlignmentOptions());
  }
  if (truth.empty()) {
    std::cerr << "evaluate: no ground truth: the bag(s) have no "
              << (args.truth == "odometry" ? "/ground_truth/odometry" : "/ground_truth/prism")
              << " messages\n";
    return 1;
  }
  std::map<std::string, ae::Trajectory> present;
  for (const auto& e : estimates) {
    if (e.second.empty()) {
      std::cerr << "evaluate: note: no messages on /" << e.first << "/odometry; " << e.first
                << " is not evaluated\n";
    } else {
      present.insert(e);
    }
  }

  // The GPS baseline at base_link, where the truth and the estimates are (at the antenna it would
  // carry the lever arm as error); the attitude is the truth's when it has one.
  if (!gps.empty()) {
    Eigen::Vector3d lever = args.gps_lever_arm;
    const auto mounted = base_link_children.find(gps_frame);
    if (!args.gps_lever_arm_given && mounted != base_link_children.end()) lever = mounted->second;
    if (!args.gps_lever_arm_given && mounted == base_link_children.end())
      std::cerr << "evaluate: note: no base_link -> '" << gps_frame
                << "' in /tf_static and no --gps-lever-arm: GPS is judged at the antenna\n";
    const bool truth_has_attitude = truth.samples().front().has_attitude;
    gps = ae::mountedPointToBaseLink(gps, lever, truth_has_attitude ? &truth : nullptr,
                                     truth_has_attitude, ae::AlignmentOptions());
  }

  ae::EvaluationOptions options;
  options.discontinuity_period = args.discontinuity_period;
  const ae::EvaluationReport report = ae::evaluate(truth, gps, present, options);

  ::mkdir(args.output.c_str(), 0755);
  const std::string traj_dir = args.output + "/trajectories";
  ::mkdir(traj_dir.c_str(), 0755);
  try {
    ae::writeTum(traj_dir + "/ground_truth.tum", truth);
    if (!gps.empty()) ae::writeTum(traj_dir + "/gps.tum", gps);
    for (const auto& e : present) ae::writeTum(traj_dir + "/" + e.first + ".tum", e.second);
    report.writeCsv(args.output + "/metrics.csv");
    std::ostringstream md;
    md << "# Evaluation\n\nBags: ";
    for (const std::string& b : args.bags) md << "`" << b << "` ";
    md << "\n\nGround truth: " << args.truth << " (" << truth.samples().size()
       << " samples); GPS fixes: " << gps.samples().size() << " (" << gps_without_fix
       << " without fix left out).\n\n"
       << report.toMarkdown();
    ae::writeFileAtomically(args.output + "/evaluation.md", md.str());
  } catch (const std::exception& e) {
    std::cerr << "evaluate: " << e.what() << "\n";
    return 1;
  }
  std::cout << report.toMarkdown();
  return 0;
}
