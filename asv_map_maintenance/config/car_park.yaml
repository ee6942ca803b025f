# ICP chain for the libpointmatcher car park scans (car_cloud401 onto car_cloud400 from the
# identity, 14.5 deg / 0.20 m apart); only the keys that differ from map_maintenance.yaml have other
# values. Used by test_icp_real and bench_asv_map_maintenance.
# errorMinimizer, transformationCheckers) mapped onto this package's own implementation.

# [-] threads of registration, normals, the k-d tree build and the P(dynamic) update (0 = every
# core the process may run on, its CPU affinity: taskset); the results are the same for
# any count; default 0
threads: 0

reading_filters:                # libpointmatcher readingDataPointsFilters
  min_range_m: 0.5              # [m] drop points closer to their sensor origin (hull, spray); default 0.5
  max_range_m: 80.0             # [m] drop points farther from their sensor origin; default 80
  voxel_size_m: 0.1             # [m] car park scans: finer input
  max_points: 30000             # [-] RandomSampling cap after the voxel filter (max density); default 30000
  random_seed: 1                # [-] seed of the subsampler, registrations are reproducible; default 1

map_filters:                    # libpointmatcher referenceDataPointsFilters (surface normals)
  normal_knn: 30                # [-] the scans are dense along scan lines: wider PCA support
  normal_max_radius_m: 1.0      # [m] farther neighbours are not used; default 1.0
  kdtree_leaf_size: 12          # [-] points per k-d tree leaf; default 12

icp:
  matcher:                      # KDTreeMatcher, knn 1
    max_correspondence_distance_m: 5.0   # [m] from identity, 14.5 deg apart
    fine_correspondence_distance_m: 5.0  # [m] the single distance that recovers 14.5 deg (no fine stage)
    coarse_sampling_ratio: 0.25   # [-] coarse stage on every 4th point until the steps are 10x the
                                #     convergence thresholds, then all points (1 = off); default 0.25
  outlier_filter:               # TrimmedDistOutlierFilter
    trim_keep_ratio: 0.9        # [-]
  error_minimizer: point_to_plane  # PointToPlaneErrorMinimizer (the only one implemented)
  checkers:                     # Counter, Differential and Bound transformation checkers
    max_iterations: 100         # [-]
    min_translation_increment_m: 0.0001  # [m]
    min_rotation_increment_rad: 0.00001  # [rad]
    min_increment_sigma_fraction: 0.1    # [-] or, in the fine stage, when every step is below this fraction of
                                         #     the sweep's error along it (residual RMS / sqrt(eigenvalue)): a
                                         #     trimmed pair set flipping between two solutions ends; default 0.1
    max_translation_correction_m: 2.0    # [m]
    max_rotation_correction_rad: 0.5     # [rad]
  acceptance:                   # this package's rejection of bad registrations
    overlap_distance_m: 0.3     # [m] a reading point overlaps the map within this; default 0.3
    min_overlap_ratio: 0.3      # [-] minimum overlapping fraction of the reading; default 0.3
    min_hessian_eigenvalue: 0.002  # [-] a direction of the normalised point-to-plane Hessian (mean
                                   #     squared normal component of a unit displacement; rotations
                                   #     scaled by the RMS lever arm) below this is unconstrained: the
                                   #     prior is kept along it (0.2 % of the pairs facing it); default 0.002
    normal_support_m: 0.35         # [m] the floor rises with the noise: surface noise sigma (the residual
                                   #     RMS) tilts a PCA normal fitted over neighbours spread over this
                                   #     (20 neighbours at the map's 0.1 m spacing: ~0.35 m) by sigma/this,
                                   #     giving in-plane eigenvalues of (sigma/this)^2 with no geometry
                                   #     behind them (0.05 m of sweep distortion: 0.02); default 0.35
    max_unconstrained_directions: 5  # [-] directions below the floor keep the prior (no update, the prior's
                                     #     covariance); more of them is a rejection, as is none constrained (6);
                                     #     the bank alone leaves 2-3, one plane 3; default 5
    prior_gate_z: 3.09          # [-] a solution farther from the prior than the chi-square bound at this normal
                                #     quantile (3.09: p = 0.999) over its constrained directions is refused as
                                #     inconsistent (an alias, a false lock); default 3.09
    min_correspondences: 50     # [-] fewer kept pairs is a rejection; default 50

dynamic:                        # Pomerleau et al. ICRA 2014 (ethzasl DynamicMapper)
  # persistence (default): a run of misses against the point's own record of hits and misses,
  # so porous or thin surfaces are not change and a point hit again is static again;
  # pomerleau2014: the reference rule (alpha, beta, latched at max_dynamic); default persistence
  rule: persistence
  prior_dynamic: 0.5            # [-] P(dynamic) of a new map point; default 0.5
  max_angle_rad: 0.02           # [rad] angular search radius about the sensor origin; default 0.02
  eps_a: 0.05                   # [-] angular tolerance, distance tolerance d_max = eps_a * range; default 0.05
  eps_d: 0.02                   # [m] a reading within this confirms a map point; default 0.02
  alpha: 0.99                   # [-] P(static stays static); default 0.99
  beta: 0.99                    # [-] P(dynamic stays dynamic); default 0.99
  max_dynamic: 0.95             # [-] P(dynamic) latched once it reaches this; default 0.95
  change_prior: 0.01            # [-] persistence: prior probability that a point has gone when a run of misses starts; default 0.01
  porosity_prior: 0.1           # [-] persistence: the point's hit rate is Beta(1 + hits, this + misses); 1 = uniform (a point hit once may be foliage), small = solid until its own misses show it is porous (a point hit 3 times is then dynamic after 2 misses in a row, one hit once after 4); default 0.1
  sensor_range_m: 80.0          # [m] map points farther from the sensor are not updated; default 80
  origin_chunk_m: 0.2           # [m] sweep points with origins within this share one angular grid; default 0.2
  use_no_return_rays: true      # beams without return see map points through; default true
  no_return_range_m: 20.0       # [m] how far along such a beam that holds; default 20

map:
  new_point_distance_m: 0.1     # [m] reading points farther than this from the map are added; default 0.1
  max_points: 5000000           # [-] map size bound, further points are refused (counted); default 5000000
  bootstrap_points: 2000        # [-] while the map is smaller, sweeps are merged at the prior pose; default 2000
  extend_unexplored: true       # [-] a sweep rejected only for too little overlap (it sees unmapped shore) is merged at the prior pose, so the map follows the boat; default true
  insert_max_unconstrained_directions: 1  # [-] an accepted sweep leaving more directions free corrects the pose only (its points are known along them only as well as the prior): no P(dynamic) update, no new points; default 1 (on the seeds table: half the no-surface share of inserting every accepted sweep, SA 94.7 against 91.4 % median, but 32 against 11 % of the static points unknown)
  rebuild_fraction: 0.1         # [-] rebuild the k-d tree when added points exceed this fraction; default 0.1
  # Three states: static below the first, dynamic at or above the second, unknown between (the
  # band must hold dynamic.prior_dynamic: a point not re-observed is unknown, never change). From
  # the prior 0.5, one confirmation or one see-through whose weight w_v * w_d1 exceeds 1/3 decides.
  static_probability_threshold: 0.4   # [-] static: P(dynamic) below this; default 0.4
  dynamic_probability_threshold: 0.6  # [-] dynamic: P(dynamic) at or above this; default 0.6
  change_voxel_m: 0.5           # [m] voxel of the session change report; default 0.5
  change_min_points: 10         # [-] smaller appeared/vanished clusters are not reported; default 10

relocalization:                 # the first registrations of a session against an earlier session's map
  enabled: true                 # search shifted priors while no registration of the session passed; default true
  search_radius_m: 6.0          # [m] horizontal shifts of the prior tried, up to this far (GPS offsets of two sessions); default 6
  grid_step_m: 1.5              # [m] between tried shifts, below icp.matcher.max_correspondence_distance_m; default 1.5
  min_overlap_margin: 0.1       # [-] the best solution's overlap ratio must beat every distinct accepted one's by this, a rejected one's by a quarter of it (else ambiguous); default 0.1
  distinct_solution_m: 0.5      # [m] solutions further apart than this are distinct; default 0.5
  max_unconstrained_directions: 1  # [-] while relocalising (the prior as loose as pose_source's absolute error) a place counts only if its registration leaves at most this many directions free (a partly constrained fit could be any place along them); default 1
  retry_period_s: 10.0          # [s] sweep time between two searches while unlocalised; default 10
  lost_after_s: 60.0            # [s] no registration for this long: the correction is stale, search again (0 = only at a session's start); default 60

pose_source:                    # error model of the poses the sweeps were assembled with (TF map -> base_link): the prior of every registration, the pose graph's factors
  translation_sigma_m: 2.0      # [m] absolute error against the map (GPS, and another session's GPS offsets); default 2
  rotation_sigma_rad: 0.5       # [rad] the pair is 14.5 deg apart from the identity: no attitude prior; default 0.05
  walk_translation_m_per_sqrt_s: 0.1 # [m/sqrt(s)] how fast that error drifts: the prior since the last registration grows by this, up to the absolute sigma (the shipped estimators: 0.2-0.3 m over 5 s, 0.4-0.6 m over 20 s, 0.75-0.85 m over 60 s per axis); default 0.1
  walk_rotation_rad_per_sqrt_s: 0.002 # [rad/sqrt(s)]; default 0.002

pose_graph:                     # the session's sweep poses optimised together, the map rebuilt at them
  enabled: false                # at the end of a session (process_bag; the node's save_map) and every max_sweeps; default false (not yet shown to improve the seeds table)
  registration_floor_m: 0.05          # [m] added to a registration's std (ICP's own says mm, a sweep is distorted by cm); default 0.05
  registration_floor_rad: 0.002       # [rad]; default 0.002
  sweep_neighbours: 2                 # [-] each sweep is registered to this many sweeps before it (0 = to the earlier map only); default 2
  outlier_chi2: 22.46                 # [-] a registration whose Mahalanobis^2 residual exceeds this is dropped (6 dof, p = 0.999); default 22.46
  max_sweeps: 300                     # [-] sweeps held for the graph; reached, the window is optimised and another starts; default 300

frame:                          # stored with a saved map; a map of another frame/datum is refused
  frame_id: map                 # default map
  datum_latitude_deg: 47.32023  # [deg] WGS84; default 47.32023 (docs/conventions.md)
  datum_longitude_deg: 8.553017 # [deg] WGS84; default 8.553017
  datum_altitude_m: 406.0       # [m] ellipsoidal height; default 406.0

ros:                            # the node / nodelet only
  base_frame: base_link         # prior = TF map -> base_frame at the sweep stamp; default base_link
  tf_timeout_s: 0.1             # [s] wait for that transform; default 0.1
  map_file: ""                  # default path of save_map / load_map with an empty request; default ""
  load_map_on_start: false      # load map_file at start-up (an invalid file stops start-up); default false
  initial_mode: mapping         # mapping | localization; default mapping
  publish_map_every_n_sweeps: 1 # [-] point_map / static_map / dynamic_points every n sweeps (when subscribed); default 1
  no_return_wait_s: 0.2         # [s] a sweep waits this long for its laser/sweep_no_return cloud (dynamic.use_no_return_rays; no wait while nothing publishes it); default 0.2
