// Configuration: the shipped YAML equals the documented defaults; missing, unknown and absurd keys
// stop start-up naming them.
#include "asv_map_maintenance/params.h"

#include <asv_common/strict_config.h>

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

using namespace asv_map_maintenance;

namespace {
std::string shippedYaml() {
  std::ifstream in(std::string(ASV_PACKAGE_DIR) + "/config/map_maintenance.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
std::string errorOf(const std::string& yaml) {
  try {
    auto c = asv_common::StrictConfig::fromString(yaml, "test.yaml");
    readParams(&c);
    readNodeParams(&c);
    c.finish();
  } catch (const asv_common::ConfigError& e) {
    return e.what();
  }
  return "";
}
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}
}  // namespace

TEST(Config, ShippedYamlEqualsDefaults) {
  auto c = asv_common::StrictConfig::fromString(shippedYaml(), "map_maintenance.yaml");
  const MapMaintenanceParams p = readParams(&c);
  const NodeParams node = readNodeParams(&c);
  ASSERT_NO_THROW(c.finish());
  EXPECT_EQ(node.base_frame, "base_link");
  EXPECT_EQ(node.initial_mode, "mapping");
  const MapMaintenanceParams d;
  EXPECT_EQ(p.reading_filters.voxel_size_m, d.reading_filters.voxel_size_m);
  EXPECT_EQ(p.reading_filters.max_points, d.reading_filters.max_points);
  EXPECT_EQ(p.map_filters.normal_knn, d.map_filters.normal_knn);
  EXPECT_EQ(p.icp.max_correspondence_distance_m, d.icp.max_correspondence_distance_m);
  EXPECT_EQ(p.icp.trim_keep_ratio, d.icp.trim_keep_ratio);
  EXPECT_EQ(p.icp.coarse_sampling_ratio, d.icp.coarse_sampling_ratio);
  EXPECT_EQ(p.icp.max_iterations, d.icp.max_iterations);
  EXPECT_EQ(p.icp.max_rotation_correction_rad, d.icp.max_rotation_correction_rad);
  EXPECT_EQ(p.icp.min_hessian_eigenvalue, d.icp.min_hessian_eigenvalue);
  EXPECT_EQ(p.icp.min_overlap_ratio, d.icp.min_overlap_ratio);
  // The ICRA 2014 defaults named in the brief.
  EXPECT_EQ(p.dynamic.prior_dynamic, 0.5);
  EXPECT_EQ(p.dynamic.max_angle_rad, 0.02);
  EXPECT_EQ(p.dynamic.eps_a, 0.05);
  EXPECT_EQ(p.dynamic.eps_d, 0.02);
  EXPECT_EQ(p.dynamic.alpha, 0.99);
  EXPECT_EQ(p.dynamic.beta, 0.99);
  EXPECT_EQ(p.dynamic.max_dynamic, 0.95);
  EXPECT_EQ(p.dynamic.sensor_range_m, 80.0);
  EXPECT_EQ(p.map.new_point_distance_m, 0.1);
  EXPECT_EQ(p.map.max_points, d.map.max_points);
  EXPECT_EQ(p.map.bootstrap_points, d.map.bootstrap_points);
  EXPECT_EQ(p.map.extend_unexplored, d.map.extend_unexplored);
  EXPECT_EQ(p.frame.frame_id, "map");
  EXPECT_EQ(p.frame.datum_latitude_deg, 47.32023);
}

TEST(Config, BadKeysAreNamed) {
  const std::string yaml = shippedYaml();
  EXPECT_NE(errorOf(replaced(yaml, "  eps_d: 0.02", "  eps_dd: 0.02")).find("dynamic.eps_d"),
            std::string::npos);
  EXPECT_NE(errorOf(replaced(yaml, "  eps_d: 0.02", "  eps_dd: 0.02")).find("dynamic.eps_dd"),
            std::string::npos);
  EXPECT_NE(errorOf(replaced(yaml, "alpha: 0.99", "alpha: 1.5")).find("dynamic.alpha"),
            std::string::npos);
  EXPECT_NE(errorOf(replaced(yaml, "trim_keep_ratio: 0.85", "trim_keep_ratio: .nan"))
                .find("trim_keep_ratio"),
            std::string::npos);
  EXPECT_NE(errorOf(replaced(yaml, "min_range_m: 0.5", "min_range_m: 100.0")).find("min_range_m"),
            std::string::npos);
  EXPECT_NE(
      errorOf(replaced(yaml, "error_minimizer: point_to_plane", "error_minimizer: point_to_point"))
          .find("error_minimizer"),
      std::string::npos);
  EXPECT_NE(errorOf(replaced(yaml, "initial_mode: mapping", "initial_mode: slam"))
                .find("ros.initial_mode"),
            std::string::npos);
  EXPECT_NE(errorOf(replaced(yaml, "load_map_on_start: false", "load_map_on_start: true"))
                .find("ros.map_file"),
            std::string::npos);
  // A band of unknown that does not hold the prior would call never re-observed points static
  // (or change): refused, and so is an empty band.
  EXPECT_NE(errorOf(replaced(yaml, "static_probability_threshold: 0.4",
                             "static_probability_threshold: 0.55"))
                .find("map.static_probability_threshold"),
            std::string::npos);
  EXPECT_NE(errorOf(replaced(yaml, "dynamic_probability_threshold: 0.6",
                             "dynamic_probability_threshold: 0.5"))
                .find("prior_dynamic"),
            std::string::npos);
  EXPECT_EQ(errorOf(yaml), "");
}
