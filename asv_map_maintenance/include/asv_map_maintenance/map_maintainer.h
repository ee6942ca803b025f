// One sweep at a time: sanitise -> register against the map (prior from the assembled sweep,
// i.e. from TF) -> in mapping mode, update P(dynamic) and add new points -> corrected pose.
// The ROS wrapper, the benchmark and offline tools all drive this class.
#pragma once

#include "asv_map_maintenance/dynamic_probability.h"
#include "asv_map_maintenance/icp_registration.h"
#include "asv_map_maintenance/params.h"
#include "asv_map_maintenance/point_map.h"
#include "asv_map_maintenance/sweep.h"

#include <Eigen/Geometry>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace asv_map_maintenance {

enum class Mode { kMapping, kLocalization };
const char* modeName(Mode mode);
/// "mapping" or "localization"; false for anything else.
bool parseMode(const std::string& name, Mode* mode);

struct SweepOutcome {
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  bool processed = false;        // false: the sweep was refused (see error)
  std::string error;             // why it was refused
  bool map_initialised = false;  // the first sweep of an empty map became the map
  SweepRejections rejected_points;
  RegistrationResult registration;
  DynamicUpdateStats dynamic;
  AddPointsResult added;
  bool index_rebuilt = false;
  bool extended_unregistered = false;  // rejected for low overlap, merged at the prior pose
  /// Accepted and free along at most map.insert_max_unconstrained_directions: its points entered
  /// the map (mapping mode); accepted but not inserted: it corrected the pose only.
  bool inserted = false;
  std::size_t no_return_rays = 0;  // rays without return used by the dynamic update
  bool relocalized = false;  // accepted by the search over shifted priors (RelocalizationParams)
  /// Pose of base_link in map: registration correction applied to the prior (prior if rejected).
  Eigen::Isometry3d corrected_pose = Eigen::Isometry3d::Identity();
};

/// What optimiseSession() did: the pose graph over the session's sweeps and the rebuilt map.
struct SessionOptimisation {
  bool optimised = false;  // false: disabled, no sweep held, or the graph failed (see error)
  std::string error;       // why the map was left as built online
  std::size_t sweeps = 0;  // nodes of the graph
  std::size_t map_registrations = 0, map_registrations_kept = 0;      // to the earlier map
  std::size_t sweep_registrations = 0, sweep_registrations_kept = 0;  // sweep to sweep
  double median_change_m = 0.0;  // [m] |graph - online| correction at the sweeps' base positions
  double max_change_m = 0.0;     // [m]
  std::vector<double> stamps_s;  // per sweep
  std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>> corrected_poses;
};

struct MaintainerCounters {
  std::size_t sweeps = 0;
  std::size_t refused_sweeps = 0;  // bad stamps, empty or malformed sweeps
  std::size_t registrations_accepted = 0;
  std::size_t registrations_rejected = 0;
  std::size_t relocalizations = 0;            // searches that found the place
  std::size_t relocalizations_ambiguous = 0;  // searches refused: several places fit alike
  std::size_t relocalizations_failed = 0;     // searches in which no shifted prior registered
};

class MapMaintainer {
 public:
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW  // holds an Isometry3d (C++14 has no aligned new)
      explicit MapMaintainer(const MapMaintenanceParams& params);

  /// `prior_pose` is base_link in map at sweep.stamp_s (the pose the sweep was assembled with).
  SweepOutcome processSweep(Sweep sweep, const Eigen::Isometry3d& prior_pose);

  Mode mode() const { return mode_; }
  void setMode(Mode mode) { mode_ = mode; }
  /// Empties the map and forgets the correction and the last stamp.
  void reset();
  /// Overrides the correction applied to the next priors (an operator's relocalisation):
  /// `pose` is base_link in map at the time of `prior_pose`.
  void correctPose(const Eigen::Isometry3d& pose, const Eigen::Isometry3d& prior_pose);
  /// When the pose source fuses the registrations itself (an estimator with a map-offset state,
  /// fed the accepted registrations as map fixes), the prior's correction into the map is that
  /// estimator's offset estimate (map minus world, [m]), not this maintainer's last registration,
  /// which the estimator has already absorbed: applied again it would count twice. The
  /// correction becomes prior_pose moved by `offset_m`. process_bag (map.feedback) and the live
  /// node (prior_offset_topic) both call this before each sweep.
  void correctPoseByOffset(const Eigen::Vector3d& offset_m, const Eigen::Isometry3d& prior_pose);
  const Eigen::Isometry3d& correction() const { return correction_; }

  /// Atomic save; the map file and the in-memory map stay consistent (throws MapIoError).
  void saveMap(const std::string& path) const;
  /// Replaces the map only if the file is valid and of this frame/datum (throws MapIoError and
  /// leaves the current map untouched otherwise). A PCD not written by saveMap (x y z from PCL or
  /// a survey) is imported (importPointCloud) as in this frame and datum, every point unknown. The
  /// loaded map counts one more session, and until a sweep registers against it the prior may be
  /// metres off: see RelocalizationParams.
  void loadMap(const std::string& path);
  /// No sweep of this session has registered against a map from an earlier one yet.
  bool relocalizing() const { return !localized_; }

  /// The pose graph (params.pose_graph) over the sweeps mapped since the session started (or the
  /// last call): optimised corrections, then the map rebuilt from the map as it was before them
  /// with every held sweep re-inserted at its optimised pose (dynamic update, new points). On
  /// failure the online map stays, and the reason is returned. Called by process_bag at the end
  /// of a bag, by the node before saving, and by processSweep when pose_graph.max_sweeps are held.
  SessionOptimisation optimiseSession();
  std::size_t heldSweeps() const { return held_.size(); }

  const PointMap& map() const { return *map_; }
  PointMap& mapMutable() { return *map_; }
  const MapMaintenanceParams& params() const { return params_; }
  const MaintainerCounters& counters() const { return counters_; }

 private:
  MapMaintenanceParams params_;
  std::unique_ptr<PointMap> map_;
  IcpRegistration icp_;
  DynamicProbabilityUpdater dynamic_;
  Mode mode_ = Mode::kMapping;
  Eigen::Isometry3d correction_ = Eigen::Isometry3d::Identity();
  /// What is known of correction_: covariance [m^2, rad^2] (t, w) about correction_about_m_ at
  /// correction_stamp_s_ (see registrationPrior).
  Matrix6 correction_covariance_ = Matrix6::Zero();
  Eigen::Vector3d correction_about_m_ = Eigen::Vector3d::Zero();
  double correction_stamp_s_ = -1e300;
  double last_stamp_s_ = -1e300;
  bool session_counted_ = false;
  bool localized_ = true;  // false from loadMap until a registration passes
  double last_relocalization_s_ = -1e300;
  double last_accepted_s_ = -1e300;  // sweep stamp of the last accepted registration
  /// Registers `points` from a grid of horizontal shifts of `guess`; true with the one
  /// unambiguous best solution, else false with the reason.
  /// `from_prior` is the registration from `guess` itself, one of the candidates.
  bool relocalize(const std::vector<Eigen::Vector3f>& points, const Eigen::Isometry3d& guess,
                  const Eigen::Isometry3d& prior_pose, const RegistrationResult& from_prior,
                  RegistrationResult* found, std::string* why);
  MaintainerCounters counters_;

  // Sweeps held for the pose graph, as assembled (sanitised, before any correction).
  struct HeldSweep {
    EIGEN_MAKE_ALIGNED_OPERATOR_NEW
    Sweep sweep;
    Eigen::Isometry3d prior_pose = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d online_correction = Eigen::Isometry3d::Identity();
    bool online_accepted = false;
    // How it entered the map online, the way it enters again at the optimised pose: a sweep kept
    // out (rejected, or accepted with free directions) stays out, one merged unregistered at the
    // prior (unexplored shore) adds points without a dynamic update.
    enum class Entry { kNone, kInserted, kExtended } online_entry = Entry::kNone;
  };
  std::vector<HeldSweep, Eigen::aligned_allocator<HeldSweep>> held_;
  /// The map before the held sweeps (null: they started an empty map).
  std::unique_ptr<PointMap> window_start_map_;
  SweepOutcome processSweepOnline(Sweep sweep, const Eigen::Isometry3d& prior_pose);
  /// The prior of a registration at `stamp_s` about `about_m` (base_link's prior position): the
  /// correction so far, its covariance grown by the pose source's walk since it was known, at
  /// most the pose source's absolute error (all of it while relocalising).
  RegistrationPrior registrationPrior(double stamp_s, const Eigen::Vector3d& about_m,
                                      bool relocalizing) const;
  /// The correction is known this well from `stamp_s` on (a registration, or the map built at
  /// the priors).
  void setCorrectionKnown(const Matrix6& covariance, const Eigen::Vector3d& about_m,
                          double stamp_s);
  bool holdingSweeps() const { return mode_ == Mode::kMapping && params_.pose_graph.enabled; }
  /// Keeps a copy of a sweep the online step has sanitised and accepted for processing.
  void holdSweep(const Sweep& sweep, const Eigen::Isometry3d& prior_pose);
  void finishHeld(const SweepOutcome& out, const Eigen::Isometry3d& prior_pose);
  std::vector<GraphRegistration> graphRegistrations(const std::vector<GraphNode>& nodes,
                                                    SessionOptimisation* report) const;
  void rebuildFromHeld(const PoseGraphSolution& solution, const std::vector<GraphNode>& nodes);
  /// Inserts a sweep already in the map frame: dynamic update (when the map is large enough),
  /// then its new points.
  void insertSweep(Sweep* sweep, SweepOutcome* out);
};

}  // namespace asv_map_maintenance
