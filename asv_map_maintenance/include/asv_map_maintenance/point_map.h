// The global point map: positions with normals, P(dynamic), observation counts and first/last
// seen times, plus the k-d tree that registration and new-point tests search.
//
// The tree is kept between sweeps and rebuilt only when the points added since the last build
// exceed a fraction of the map (rebuild_fraction). Until then, added points are "pending": they
// have no normal yet and are not matched by ICP, but a voxel hash of them stops duplicates.
#pragma once

#include "asv_map_maintenance/kd_tree.h"
#include "asv_map_maintenance/params.h"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_set>
#include <vector>

namespace asv_map_maintenance {

/// What the map says of a point. Unknown: its evidence has not moved P(dynamic) out of the band
/// [static_probability_threshold, dynamic_probability_threshold) that holds the prior of a new
/// point (a point never re-observed); unknown is never reported as change.
enum class PointState { kStatic, kDynamic, kUnknown };
const char* pointStateName(PointState state);

/// Metadata saved with a map.
struct MapMetadata {
  std::string frame_id = "map";
  double datum_latitude_deg = 0.0;   // [deg] WGS84
  double datum_longitude_deg = 0.0;  // [deg] WGS84
  double datum_altitude_m = 0.0;     // [m] ellipsoidal
  std::uint32_t sessions_seen = 0;   // [-] mapping sessions that contributed
};

/// What the persistence rule (dynamic.rule: persistence) knows of a point: weighted counts of
/// the sweeps whose reading lay on it (hits, the sweep that created it included) and of those that
/// saw through it, split into the misses some later hit contradicted and the run of misses since
/// the last hit. Kept under either rule, so that a map can change rule between sessions.
struct PointEvidence {
  float hits = 1.f;      // [-] weighted sweeps that hit the point (1: the one that created it)
  float misses = 0.f;    // [-] weighted misses followed by a later hit
  float miss_run = 0.f;  // [-] weighted misses since the last hit
  // [-] weighted hits in the current mapping session, the creating sweep's not counted; negative
  // while the session has not observed the point. Not saved: a loaded map starts a session.
  float session_hits = 0.f;
};

struct AddPointsResult {
  std::size_t added = 0;
  std::size_t near_existing = 0;  // within new_point_distance of the map: not added
  std::size_t map_full = 0;       // refused because map.max_points was reached
};

class PointMap {
 public:
  PointMap(const MapParams& map_params, const MapFilterParams& filter_params);

  std::size_t size() const { return positions_.size(); }
  bool empty() const { return positions_.empty(); }
  void clear();

  /// Adds reading points (in `map`) farther than new_point_distance_m from every map point with
  /// the prior P(dynamic); at most one new point per voxel of that size. Non-finite points throw.
  AddPointsResult addPoints(const std::vector<Eigen::Vector3f>& points, double stamp_s,
                            double prior_dynamic);

  /// Reserves storage for `points` points in every field: a map of known size (loading) then
  /// holds no growth slack (up to 2x per field otherwise).
  void reserve(std::size_t points);

  /// Appends one fully described point (loading, tests). Does not touch the search structure.
  void appendRaw(const Eigen::Vector3f& position, const Eigen::Vector3f& normal, float p_dynamic,
                 std::uint32_t observations, double first_seen_s, double last_seen_s,
                 const PointEvidence& evidence = PointEvidence());

  /// A new mapping session starts: no point has been observed in it yet (PointEvidence).
  void beginSession();

  /// Rebuilds the k-d tree over all points and computes the normals that are missing.
  void rebuildIndex();
  /// Rebuilds when the pending points exceed rebuild_fraction of the indexed ones.
  bool rebuildIndexIfStale();
  bool indexStale() const;
  /// Recomputes every normal (after loading a map saved without valid normals).
  void recomputeAllNormals();

  const KdTree& index() const { return tree_; }
  std::size_t indexedCount() const { return indexed_count_; }

  const std::vector<Eigen::Vector3f>& positions() const { return positions_; }
  const std::vector<Eigen::Vector3f>& normals() const { return normals_; }
  const std::vector<float>& pDynamic() const { return p_dynamic_; }
  std::vector<float>& pDynamicMutable() { return p_dynamic_; }
  const std::vector<std::uint32_t>& observations() const { return observations_; }
  std::vector<std::uint32_t>& observationsMutable() { return observations_; }
  const std::vector<double>& firstSeen() const { return first_seen_s_; }
  const std::vector<double>& lastSeen() const { return last_seen_s_; }
  std::vector<double>& lastSeenMutable() { return last_seen_s_; }
  const std::vector<PointEvidence>& evidence() const { return evidence_; }
  std::vector<PointEvidence>& evidenceMutable() { return evidence_; }

  MapMetadata& metadata() { return metadata_; }
  const MapMetadata& metadata() const { return metadata_; }
  const MapParams& params() const { return params_; }

  /// Static: P(dynamic) < static threshold; dynamic: P(dynamic) >= dynamic threshold; else unknown.
  PointState state(std::size_t i) const;
  /// Indices of the points in each state.
  std::vector<std::size_t> staticIndices() const;
  std::vector<std::size_t> dynamicIndices() const;
  std::vector<std::size_t> unknownIndices() const;
  /// Indices of the points within radius_m of center (uses the tree for indexed points).
  std::vector<std::size_t> indicesWithin(const Eigen::Vector3f& center, double radius_m) const;

  /// Bytes held per the current allocation (all fields and the search structure).
  std::size_t memoryBytes() const;

 private:
  // Normals of the points [first, size()), only those still undefined when `only_missing`.
  void computeNormals(std::size_t first, bool only_missing);
  void computeNormal(std::size_t i, std::vector<int>* scratch_idx, std::vector<float>* scratch_d2);

  MapParams params_;
  MapFilterParams filter_params_;
  MapMetadata metadata_;
  std::vector<Eigen::Vector3f> positions_;   // [m] in metadata_.frame_id
  std::vector<Eigen::Vector3f> normals_;     // unit; NaN until computed
  std::vector<float> p_dynamic_;             // [-]
  std::vector<std::uint32_t> observations_;  // [-] sweeps that confirmed the point
  std::vector<double> first_seen_s_;         // [s]
  std::vector<double> last_seen_s_;          // [s] last confirmation
  std::vector<PointEvidence> evidence_;      // persistence rule's record
  KdTree tree_;
  std::size_t indexed_count_ = 0;  // points [0, indexed_count_) are in tree_
  std::unordered_set<std::uint64_t> pending_voxels_;
};

}  // namespace asv_map_maintenance
