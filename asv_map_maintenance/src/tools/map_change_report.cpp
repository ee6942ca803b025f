// map_change_report BEFORE.pcd AFTER.pcd REPORT.yaml [CONFIG.yaml]
// Compares the static structure of two saved session maps and writes the change report
// (appeared / vanished voxel clusters with counts and centroids) atomically. ROS-free.
#include "asv_map_maintenance/change_report.h"
#include "asv_map_maintenance/map_io.h"
#include "asv_map_maintenance/params.h"

#include <asv_common/strict_config.h>

#include <cstdio>
#include <exception>
#include <string>

int main(int argc, char** argv) {
  using namespace asv_map_maintenance;
  const char* const usage = "usage: %s BEFORE.pcd AFTER.pcd REPORT.yaml [CONFIG.yaml]\n";
  if (argc == 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::printf(usage, argv[0]);
    return 0;
  }
  if (argc != 4 && argc != 5) {
    std::fprintf(stderr, usage, argv[0]);
    return 2;
  }
  try {
    MapMaintenanceParams params;
    if (argc == 5) {
      auto config = asv_common::StrictConfig::fromFile(argv[4]);
      params = readParams(&config);
      readNodeParams(&config);
      config.finish();
    }
    const auto before = loadMap(argv[1], params.map, params.map_filters);
    const auto after = loadMap(argv[2], params.map, params.map_filters, &before->metadata());
    const ChangeReport report =
        compareSessions(*before, *after, params.map.change_voxel_m,
                        static_cast<std::size_t>(params.map.change_min_points));
    writeFileAtomically(argv[3], changeReportToYaml(report));
    std::printf("%zu appeared and %zu vanished clusters written to %s\n", report.appeared.size(),
                report.vanished.size(), argv[3]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "map_change_report: %s\n", e.what());
    return 1;
  }
  return 0;
}
