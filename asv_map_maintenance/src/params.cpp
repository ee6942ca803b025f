#include "asv_map_maintenance/params.h"

#include <asv_common/strict_config.h>

namespace asv_map_maintenance {

MapMaintenanceParams readParams(asv_common::StrictConfig* c, const std::string& prefix) {
  MapMaintenanceParams p;
  const auto k = [&prefix](const std::string& key) { return prefix + key; };
  constexpr double kInf = asv_common::StrictConfig::kInf;

  p.threads = c->getInt(k("threads"), 0, 1024);
  p.map_filters.threads = p.icp.threads = p.dynamic.threads = p.threads;

  auto& rf = p.reading_filters;
  rf.min_range_m = c->getDouble(k("reading_filters.min_range_m"), 0.0, 1000.0);
  rf.max_range_m = c->getDouble(k("reading_filters.max_range_m"), 0.01, 10000.0);
  rf.voxel_size_m = c->getDouble(k("reading_filters.voxel_size_m"), 0.0, 10.0);
  rf.max_points = c->getInt(k("reading_filters.max_points"), 10, 10000000);
  rf.random_seed = static_cast<std::uint32_t>(c->getInt(k("reading_filters.random_seed"), 0));
  if (rf.min_range_m >= rf.max_range_m) {
    c->addError(k("reading_filters.min_range_m"), "must be smaller than max_range_m");
  }

  auto& mf = p.map_filters;
  mf.normal_knn = c->getInt(k("map_filters.normal_knn"), 3, 100);
  mf.normal_max_radius_m = c->getDouble(k("map_filters.normal_max_radius_m"), 0.01, 100.0);
  mf.kdtree_leaf_size = c->getInt(k("map_filters.kdtree_leaf_size"), 1, 256);

  auto& icp = p.icp;
  icp.max_correspondence_distance_m =
      c->getDouble(k("icp.matcher.max_correspondence_distance_m"), 0.001, 100.0);
  icp.fine_correspondence_distance_m =
      c->getDouble(k("icp.matcher.fine_correspondence_distance_m"), 0.001, 100.0);
  if (icp.fine_correspondence_distance_m > icp.max_correspondence_distance_m) {
    c->addError(k("icp.matcher.fine_correspondence_distance_m"),
                "must not exceed max_correspondence_distance_m");
  }
  icp.trim_keep_ratio = c->getDouble(k("icp.outlier_filter.trim_keep_ratio"), 0.05, 1.0);
  icp.coarse_sampling_ratio = c->getDouble(k("icp.matcher.coarse_sampling_ratio"), 0.01, 1.0);
  icp.max_iterations = c->getInt(k("icp.checkers.max_iterations"), 1, 1000);
  icp.min_translation_increment_m =
      c->getDouble(k("icp.checkers.min_translation_increment_m"), 0.0, 1.0);
  icp.min_rotation_increment_rad =
      c->getDouble(k("icp.checkers.min_rotation_increment_rad"), 0.0, 1.0);
  icp.min_increment_sigma_fraction =
      c->getDouble(k("icp.checkers.min_increment_sigma_fraction"), 0.0, 10.0);
  icp.max_translation_correction_m =
      c->getDouble(k("icp.checkers.max_translation_correction_m"), 0.0, kInf);
  icp.max_rotation_correction_rad =
      c->getDouble(k("icp.checkers.max_rotation_correction_rad"), 0.0, 3.15);
  icp.overlap_distance_m = c->getDouble(k("icp.acceptance.overlap_distance_m"), 0.001, 100.0);
  icp.min_overlap_ratio = c->getDouble(k("icp.acceptance.min_overlap_ratio"), 0.0, 1.0);
  icp.min_hessian_eigenvalue = c->getDouble(k("icp.acceptance.min_hessian_eigenvalue"), 0.0, 1.0);
  icp.normal_support_m = c->getDouble(k("icp.acceptance.normal_support_m"), 0.01, 100.0);
  icp.max_unconstrained_directions =
      c->getInt(k("icp.acceptance.max_unconstrained_directions"), 0, 5);
  icp.prior_gate_z = c->getDouble(k("icp.acceptance.prior_gate_z"), 0.0, 100.0);
  icp.min_correspondences = c->getInt(k("icp.acceptance.min_correspondences"), 6, 10000000);
  icp.estimate_rotation =
      c->getString(k("icp.error_minimizer"), {"point_to_plane", "point_to_plane_translation"}) !=
      "point_to_plane_translation";

  auto& d = p.dynamic;
  const std::string rule = c->getString(k("dynamic.rule"), {"persistence", "pomerleau2014"});
  d.rule = rule == "pomerleau2014" ? DynamicRule::kPomerleau2014 : DynamicRule::kPersistence;
  d.prior_dynamic = c->getDouble(k("dynamic.prior_dynamic"), 0.001, 0.999);
  d.max_angle_rad = c->getDouble(k("dynamic.max_angle_rad"), 1e-5, 0.5);
  d.eps_a = c->getDouble(k("dynamic.eps_a"), 0.0, 1.0);
  d.eps_d = c->getDouble(k("dynamic.eps_d"), 0.0, 10.0);
  d.alpha = c->getDouble(k("dynamic.alpha"), 0.5, 1.0);
  d.beta = c->getDouble(k("dynamic.beta"), 0.5, 1.0);
  d.max_dynamic = c->getDouble(k("dynamic.max_dynamic"), 0.5, 1.0);
  d.change_prior = c->getDouble(k("dynamic.change_prior"), 1e-9, 0.5);
  d.porosity_prior = c->getDouble(k("dynamic.porosity_prior"), 1e-3, 10.0);
  d.sensor_range_m = c->getDouble(k("dynamic.sensor_range_m"), 0.1, 10000.0);
  d.origin_chunk_m = c->getDouble(k("dynamic.origin_chunk_m"), 0.001, 100.0);
  d.use_no_return_rays = c->getBool(k("dynamic.use_no_return_rays"));
  d.no_return_range_m = c->getDouble(k("dynamic.no_return_range_m"), 0.1, 10000.0);

  auto& m = p.map;
  m.new_point_distance_m = c->getDouble(k("map.new_point_distance_m"), 0.001, 100.0);
  m.max_points = c->getInt(k("map.max_points"), 1000, 200000000);
  m.bootstrap_points = c->getInt(k("map.bootstrap_points"), 0, 100000000);
  m.extend_unexplored = c->getBool(k("map.extend_unexplored"));
  m.insert_max_unconstrained_directions =
      c->getInt(k("map.insert_max_unconstrained_directions"), 0, 5);
  m.rebuild_fraction = c->getDouble(k("map.rebuild_fraction"), 0.0, 10.0);
  m.static_probability_threshold = c->getDouble(k("map.static_probability_threshold"), 0.0, 1.0);
  m.dynamic_probability_threshold = c->getDouble(k("map.dynamic_probability_threshold"), 0.0, 1.0);
  m.change_voxel_m = c->getDouble(k("map.change_voxel_m"), 0.01, 100.0);
  m.change_min_points = c->getInt(k("map.change_min_points"), 1, 100000000);
  if (m.dynamic_probability_threshold < m.static_probability_threshold) {
    c->addError(k("map.dynamic_probability_threshold"),
                "must not be below static_probability_threshold");
  }
  // A point nobody has re-observed must be unknown, never static or change.
  if (!(m.static_probability_threshold <= d.prior_dynamic &&
        d.prior_dynamic < m.dynamic_probability_threshold)) {
    c->addError(k("map.static_probability_threshold"),
                "the band [static_probability_threshold, dynamic_probability_threshold) must "
                "hold dynamic.prior_dynamic (a point not re-observed is unknown)");
  }

  auto& r = p.relocalization;
  r.enabled = c->getBool(k("relocalization.enabled"));
  r.search_radius_m = c->getDouble(k("relocalization.search_radius_m"), 0.0, 100.0);
  r.grid_step_m = c->getDouble(k("relocalization.grid_step_m"), 0.1, 100.0);
  r.min_overlap_margin = c->getDouble(k("relocalization.min_overlap_margin"), 0.0, 1.0);
  r.distinct_solution_m = c->getDouble(k("relocalization.distinct_solution_m"), 0.01, 100.0);
  r.max_unconstrained_directions =
      c->getInt(k("relocalization.max_unconstrained_directions"), 0, 5);
  r.retry_period_s = c->getDouble(k("relocalization.retry_period_s"), 0.0, 1e6);
  r.lost_after_s = c->getDouble(k("relocalization.lost_after_s"), 0.0, 1e7);
  if (r.search_radius_m / r.grid_step_m > 20.0)
    c->addError(k("relocalization.grid_step_m"),
                "more than 20 steps per side of the search (over 1600 registrations per search)");

  auto& g = p.pose_graph;
  g.enabled = c->getBool(k("pose_graph.enabled"));
  auto& s = g.source;
  s.translation_sigma_m = c->getDouble(k("pose_source.translation_sigma_m"), 1e-3, 1e4);
  s.rotation_sigma_rad = c->getDouble(k("pose_source.rotation_sigma_rad"), 1e-5, 10.0);
  s.walk_translation_m_per_sqrt_s =
      c->getDouble(k("pose_source.walk_translation_m_per_sqrt_s"), 1e-5, 100.0);
  s.walk_rotation_rad_per_sqrt_s =
      c->getDouble(k("pose_source.walk_rotation_rad_per_sqrt_s"), 1e-7, 10.0);
  g.registration_floor_m = c->getDouble(k("pose_graph.registration_floor_m"), 1e-4, 100.0);
  g.registration_floor_rad = c->getDouble(k("pose_graph.registration_floor_rad"), 1e-6, 1.0);
  g.sweep_neighbours = c->getInt(k("pose_graph.sweep_neighbours"), 0, 20);
  g.outlier_chi2 = c->getDouble(k("pose_graph.outlier_chi2"), 1.0, 1e6);
  p.pose_graph_max_sweeps = c->getInt(k("pose_graph.max_sweeps"), 2, 100000);

  auto& f = p.frame;
  f.frame_id = c->getString(k("frame.frame_id"));
  f.datum_latitude_deg = c->getDouble(k("frame.datum_latitude_deg"), -90.0, 90.0);
  f.datum_longitude_deg = c->getDouble(k("frame.datum_longitude_deg"), -180.0, 180.0);
  f.datum_altitude_m = c->getDouble(k("frame.datum_altitude_m"), -1000.0, 10000.0);
  if (f.frame_id.empty()) c->addError(k("frame.frame_id"), "must not be empty");
  return p;
}

NodeParams readNodeParams(asv_common::StrictConfig* c, const std::string& prefix) {
  NodeParams rp;
  const auto k = [&prefix](const std::string& key) { return prefix + key; };
  rp.base_frame = c->getString(k("ros.base_frame"));
  rp.tf_timeout_s = c->getDouble(k("ros.tf_timeout_s"), 0.0, 10.0);
  rp.map_file = c->getString(k("ros.map_file"));
  rp.load_map_on_start = c->getBool(k("ros.load_map_on_start"));
  rp.initial_mode = c->getString(k("ros.initial_mode"), {"mapping", "localization"});
  rp.publish_map_every_n_sweeps = c->getInt(k("ros.publish_map_every_n_sweeps"), 1, 100000);
  rp.no_return_wait_s = c->getDouble(k("ros.no_return_wait_s"), 0.0, 5.0);
  if (rp.base_frame.empty()) c->addError(k("ros.base_frame"), "must not be empty");
  if (rp.load_map_on_start && rp.map_file.empty()) {
    c->addError(k("ros.map_file"), "must be set when load_map_on_start is true");
  }
  return rp;
}

}  // namespace asv_map_maintenance
