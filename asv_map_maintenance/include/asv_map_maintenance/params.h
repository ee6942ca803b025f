// Every parameter of the map maintenance core, with its unit. The YAML layout (config/*.yaml)
// follows libpointmatcher's ICP chain: reading filters -> matcher -> outlier filter -> error
// minimizer -> transformation checkers, then this package's acceptance checks, dynamic-probability
// rule (Pomerleau et al. ICRA 2014) and map bookkeeping.
#pragma once

#include "asv_map_maintenance/session_pose_graph.h"

#include <cstdint>
#include <string>

namespace asv_common {
class StrictConfig;
}

namespace asv_map_maintenance {

/// Filters applied to a sweep before registration (libpointmatcher "readingDataPointsFilters").
struct ReadingFilterParams {
  double min_range_m = 0.5;   // [m] points closer to their sensor origin are dropped (hull, spray)
  double max_range_m = 80.0;  // [m] points farther from their sensor origin are dropped
  double voxel_size_m = 0.2;  // [m] voxel-grid centroid filter; 0 disables
  int max_points = 30000;     // [-] random subsampling cap after the voxel filter (max density)
  std::uint32_t random_seed = 1;  // [-] seed of the subsampler (registrations are reproducible)
};

/// Map-side descriptors (libpointmatcher "referenceDataPointsFilters": surface normals).
struct MapFilterParams {
  int normal_knn = 20;               // [-] neighbours of a map point used for its PCA normal
  double normal_max_radius_m = 1.0;  // [m] neighbours farther than this are not used
  int kdtree_leaf_size = 12;         // [-] points per k-d tree leaf
  int threads = 0;                   // [-] normals and k-d tree build (the top-level `threads`)
};

/// Matching, outlier rejection, minimisation and checkers of the ICP chain.
struct IcpParams {
  /// Error minimizer "point_to_plane" (6 DOF; the shipped YAMLs) or "point_to_plane_translation"
  /// (3 DOF: the prior's attitude is always kept). With 6 DOF the rotation is weighed against
  /// the prior's (PoseSourceParams) like the translation.
  bool estimate_rotation = true;
  double max_correspondence_distance_m = 2.0;   // [m] matcher: pairs farther apart are ignored
  double fine_correspondence_distance_m = 1.0;  // [m] after converging at the distance above, ICP
                                                //     goes on with pairs closer than this
  double trim_keep_ratio = 0.85;                // [-] TrimmedDist outlier filter: fraction kept
  double coarse_sampling_ratio = 0.25;          // [-] coarse stage on this fraction of the reading
                                                //     (1 = off), then the full reading
  int max_iterations = 40;                      // [-] Counter checker
  double min_translation_increment_m = 0.001;   // [m] Differential checker: converged below this
  double min_rotation_increment_rad = 0.0001;   // [rad] Differential checker: converged below this
  double min_increment_sigma_fraction = 0.1;    // [-] or, in the last stage, when every step is
                                                //     below this fraction of the sweep's error
                                                //     along it (residual RMS / sqrt(eigenvalue))
  // [m] Bound checker: |correction| w.r.t. the prior (map_maintenance.yaml: 2.0 for the boat)
  double max_translation_correction_m = 1.0;
  double max_rotation_correction_rad = 0.35;  // [rad] Bound checker
  double overlap_distance_m = 0.3;            // [m] a reading point overlaps the map within this
  double min_overlap_ratio = 0.3;             // [-] accepted only with at least this overlap
  double min_hessian_eigenvalue = 0.002;      // [-] eigenvalue of the normalised point-to-plane
                                              //     Hessian below which a direction counts as
                                              //     unconstrained (prior kept along it)
  double normal_support_m = 0.35;             // [m] spread of the neighbours of a map normal:
                                              //     the eigenvalue floor is (residual RMS / this)^2
  int max_unconstrained_directions = 5;       // [-] more unconstrained directions is a rejection
                                              //     (a single wall leaves 3; 6 = none constrained
                                              //     is always one)
  double prior_gate_z = 3.09;                 // [-] one-sided normal quantile of the chi-square
                                              //     bound on the solution's distance from the
                                              //     prior (3.09: p = 0.999)
  int min_correspondences = 50;               // [-] fewer kept pairs is a rejection
  int threads = 0;                            // [-] correspondence search (the top-level `threads`)
};

/// How the evidence of a sweep moves P(dynamic) (dynamic.rule).
enum class DynamicRule {
  kPomerleau2014,  // the reference: one Bayesian update per observation, latched at max_dynamic
  kPersistence,    // a run of misses tested against the point's own record of hits and misses
};

/// Dynamic probability: the weights of Pomerleau et al. ICRA 2014 (ethzasl_icp_mapping
/// DynamicMapper), applied by `rule`.
struct DynamicParams {
  DynamicRule rule = DynamicRule::kPersistence;
  double prior_dynamic = 0.5;       // [-] P(dynamic) given to a new map point
  double max_angle_rad = 0.02;      // [rad] angular search radius about the sensor origin
  double eps_a = 0.05;              // [-] angular tolerance: distance tolerance d_max = eps_a*range
  double eps_d = 0.02;              // [m] distance below which a reading confirms a map point
  double alpha = 0.99;              // [-] transition probability static -> static
  double beta = 0.99;               // [-] transition probability dynamic -> dynamic
  double max_dynamic = 0.95;        // [-] P(dynamic) latched at this value once reached
  double change_prior = 0.01;       // [-] persistence rule: prior probability that a map point
                                    //     has gone when a run of misses starts
  double porosity_prior = 0.1;      // [-] persistence rule: Beta(1, this) prior of a point's hit
                                    //     rate (1: uniform; small: solid until its misses show
                                    //     it is porous)
  double sensor_range_m = 80.0;     // [m] map points farther from the sensor are not updated
  double origin_chunk_m = 0.2;      // [m] sweep points whose sensor origins lie within this of
                                    //     each other share one angular search grid
  bool use_no_return_rays = true;   // beams without return (Sweep::no_return_*) count as readings
                                    //     beyond every map point along them (seen through)
  double no_return_range_m = 20.0;  // [m] how far along a ray without return that holds
  int threads = 0;                  // [-] the update's search (the top-level `threads`)
};

/// Map bookkeeping.
struct MapParams {
  double new_point_distance_m = 0.1;     // [m] reading points farther from the map are added
  bool extend_unexplored = true;         // a sweep rejected only for low overlap (unmapped
                                         //     shore) is merged at the prior pose
  std::int64_t bootstrap_points = 2000;  // [-] while the map is smaller, sweeps are merged at
                                         //     the prior pose (too little to register against)
  std::int64_t max_points = 5000000;     // [-] points beyond this are refused (counted)
  int insert_max_unconstrained_directions = 1;  // [-] an accepted sweep leaving more directions
                                                //     free corrects the pose only: its points,
                                                //     known along them only as well as the
                                                //     prior, neither update P(dynamic) nor enter
  double rebuild_fraction = 0.1;                // [-] rebuild the search structure when the points
                                  //     added since the last build exceed this fraction
  double static_probability_threshold = 0.4;   // [-] static: P(dynamic) below this
  double dynamic_probability_threshold = 0.6;  // [-] dynamic: P(dynamic) at or above this;
                                               //     between the two (the prior): unknown
  double change_voxel_m = 0.5;                 // [m] voxel of the session change report
  int change_min_points = 10;                  // [-] smaller appeared/vanished clusters are ignored
};

/// Frame and geodetic datum stored with a saved map (a map from another datum is refused).
struct MapFrameParams {
  std::string frame_id = "map";
  double datum_latitude_deg = 47.32023;   // [deg] WGS84
  double datum_longitude_deg = 8.553017;  // [deg] WGS84
  double datum_altitude_m = 406.0;        // [m] ellipsoidal height
};

/// Keys of the node (section "ros" of the YAML; plain types, so the core can check them too).
struct NodeParams {
  std::string base_frame = "base_link";
  double tf_timeout_s = 0.1;             // [s] wait for map -> base_link at the sweep stamp
  std::string map_file;                  // default file of save_map / load_map (empty: none)
  bool load_map_on_start = false;        // load map_file at start-up (refuse to start if invalid)
  std::string initial_mode = "mapping";  // mapping | localization
  int publish_map_every_n_sweeps = 1;    // [-] map topics are published every n processed sweeps
  double no_return_wait_s = 0.2;  // [s] a sweep waits this long for its laser/sweep_no_return
                                  //     cloud (two topics: either may arrive first)
};

/// Reads the "ros" section (under `prefix`); errors are collected in `config`.
NodeParams readNodeParams(asv_common::StrictConfig* config, const std::string& prefix = "");

/// Relocalisation against a map from an earlier session: its GPS offsets were others, so the
/// first prior of a session can be metres off, beyond ICP's correspondence distance and bound.
struct RelocalizationParams {
  bool enabled = true;
  double search_radius_m = 6.0;  // [m] horizontal shifts of the prior tried, up to this far
  double grid_step_m = 1.5;      // [m] between tried shifts (below ICP's correspondence distance)
  // [-] the best solution's overlap ratio must exceed that of every other distinct accepted
  //     solution by this much (a quarter of it for rejected ones), else the place is ambiguous
  //     (a row of posts) and nothing is accepted
  double min_overlap_margin = 0.1;
  double distinct_solution_m = 0.5;  // [m] solutions further apart than this are distinct
  // [-] while relocalising (the prior as loose as the pose source's absolute error) a place is
  //     accepted only if its registration leaves at most this many directions free: a partly
  //     constrained fit could be any of the places along them
  int max_unconstrained_directions = 1;
  double retry_period_s = 10.0;  // [s] sweep time between two searches while unlocalised
  // [s] without an accepted registration for this long the correction is stale (the GPS offset
  //     moved on): searching again; 0 = only until the first registration of a session
  double lost_after_s = 60.0;
};

struct MapMaintenanceParams {
  /// [-] threads of the parallel stages (0: all cores), copied into map_filters, icp and dynamic
  ///     by readParams; every result is the same for any count
  int threads = 0;
  ReadingFilterParams reading_filters;
  MapFilterParams map_filters;
  IcpParams icp;
  DynamicParams dynamic;
  MapParams map;
  RelocalizationParams relocalization;
  /// The session's sweep poses optimised together and the map rebuilt from them (pose_graph).
  PoseGraphParams pose_graph;
  /// [-] sweeps kept for the pose graph; when reached, the window is optimised and a new one
  ///     starts (bounds the memory of long sessions)
  int pose_graph_max_sweeps = 300;
  MapFrameParams frame;
};

/// Reads every key of the core (under `prefix`, e.g. "" or "core.") and checks ranges and
/// cross-key consistency; errors are collected in `config` (call config.finish() afterwards).
MapMaintenanceParams readParams(asv_common::StrictConfig* config, const std::string& prefix = "");

}  // namespace asv_map_maintenance
