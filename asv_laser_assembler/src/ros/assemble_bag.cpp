// assemble_bag: one cloud per sweep straight from a bag, with the nodelet's core.
//   assemble_bag --bag in.bag --config assembler.yaml --pose odom:/mbcf/odometry[:flat] | tf |
//   tum:file
//                [--scan-topic /laser/scan] [--encoder-topic /laser/encoder]
//                (--pcd-dir DIR | --ply-dir DIR | --out-bag out.bag)
// --out-bag writes /laser/sweep and, with the same stamps, /laser/sweep_no_return (free-space
// rays).
#include <cstdio>
#include <exception>
#include <string>

#include <ros/time.h>
#include <rosbag/bag.h>

#include "asv_laser_assembler/file_io.h"
#include "asv_laser_assembler/ros/conversions.h"
#include "cli_common.h"

using namespace asv_laser_assembler;  // NOLINT: small command

namespace {
const char* const kUsage =
    "usage: assemble_bag --bag IN.bag --config assembler.yaml --pose SOURCE\n"
    "                    (--pcd-dir DIR | --ply-dir DIR | --out-bag OUT.bag)\n"
    "                    [--scan-topic TOPIC] [--encoder-topic TOPIC]\n"
    "  --pose  odom:/mbcf/odometry (an Odometry topic; ':flat' keeps only the yaw) or tf\n"
    "  --help  this text\n";
}  // namespace

int main(int argc, char** argv) {
  try {
    const Arguments args(argc, argv, {}, kUsage);
    ros::Time::init();
    BagAssemblyOptions options;
    options.bag_path = args.require("--bag");
    loadConfig(args.require("--config"), &options);
    options.pose_source = PoseSource::parse(args.require("--pose"));
    options.scan_topic = args.get("--scan-topic", options.scan_topic);
    options.encoder_topic = args.get("--encoder-topic", options.encoder_topic);
    const int outputs = args.has("--pcd-dir") + args.has("--ply-dir") + args.has("--out-bag");
    if (outputs != 1)
      throw std::invalid_argument("give exactly one of --pcd-dir, --ply-dir, --out-bag");
    // Only the bag carries the rays without return; PCD and PLY files hold the points alone.
    options.no_return_rays_wanted = args.has("--out-bag");

    std::size_t index = 0;
    rosbag::Bag out_bag;
    std::string out_bag_tmp;
    if (args.has("--out-bag")) {
      out_bag_tmp = args.get("--out-bag", "") + ".tmp";
      out_bag.open(out_bag_tmp, rosbag::bagmode::Write);
    }
    const AssemblerCounters counters = assembleBag(options, [&](const Sweep& sweep) {
      char name[32];
      std::snprintf(name, sizeof(name), "sweep_%05zu", index++);
      if (args.has("--pcd-dir")) {
        writeSweepPcd(args.get("--pcd-dir", "") + "/" + name + ".pcd", sweep);
      } else if (args.has("--ply-dir")) {
        writeSweepPly(args.get("--ply-dir", "") + "/" + name + ".ply", sweep);
      } else {
        out_bag.write("/laser/sweep_no_return", ros::Time(sweep.start_time),
                      *noReturnToPointCloud2(sweep, options.node_options.fixed_frame));
        out_bag.write("/laser/sweep", ros::Time(sweep.start_time),
                      *toPointCloud2(sweep, options.node_options.fixed_frame));
      }
    });
    if (args.has("--out-bag")) {
      out_bag.close();
      if (std::rename(out_bag_tmp.c_str(), args.get("--out-bag", "").c_str()) != 0) {
        throw std::runtime_error("cannot rename " + out_bag_tmp);
      }
    }
    std::printf("assemble_bag: %zu sweeps from %s with poses %s\n%s\n", index,
                options.bag_path.c_str(), options.pose_source.describe().c_str(),
                summarise(counters).c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "assemble_bag: %s\n%s", e.what(), kUsage);
    return 1;
  }
}
