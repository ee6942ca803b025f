// Per-point probability of being dynamic (Pomerleau et al., "Long-term 3D map maintenance in
// dynamic environments", ICRA 2014; the rule of ethzasl_icp_mapping's DynamicMapper).
//
// For every map point within sensor range, the reading point nearest in angle as seen from the
// sensor is found; the viewing-angle weight w_v (map normal vs line of sight), the angular weight
// w_d1 (1 on the ray, eps at max_angle), the "seen through" weight w_d2 (the reading lies beyond
// the map point by more than eps_d, ramping up over d_max = eps_a * range) and the "confirmed"
// weight w_p2 drive a Bayesian update of P(dynamic) / P(static) with the transition probabilities
// alpha (static stays static) and beta (dynamic stays dynamic), latched at max_dynamic, then
// normalised. Map points behind the reading (occluded) are not updated. That rule is kept as
// dynamic.rule: pomerleau2014; the default, persistence, uses the same weights differently (below).
//
// Unlike the reference, which sees the whole sweep from one sensor pose, each reading point uses
// its own sensor origin: the boat moves during a 2 s sweep. Points whose origins lie within
// origin_chunk_m share one search grid (about their mean origin, widened by the parallax of the
// origin spread: margin = max_angle + spread / range); within a chunk the nearest ray is the one
// of smallest angle about the mean origin below that margin, found exactly (unit directions in a
// 3D grid of cubes, squared chords from coordinate differences, box distances as true lower
// bounds; the lowest ray index wins an exact tie, so the answer never depends on visiting
// order), then its angle, ranges and weights are computed from the reading's own origin, and the
// best of all chunks is kept. Map points farther than every reading of a chunk (plus eps_d and
// d_max) are skipped: they can only be occluded. Neighbouring map points (the k-d tree's leaf
// order) are searched 16 at a time against the rays gathered once about their mean direction.
#pragma once

#include "asv_map_maintenance/params.h"
#include "asv_map_maintenance/point_map.h"
#include "asv_map_maintenance/sweep.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace asv_map_maintenance {

struct DynamicUpdateStats {
  std::size_t chunks = 0;     // origin groups of the sweep
  std::size_t matched = 0;    // map points with a reading within max_angle
  std::size_t updated = 0;    // of which updated (not occluded)
  std::size_t occluded = 0;   // matched but behind the reading: left untouched
  std::size_t confirmed = 0;  // reading within eps_d of the map point
  std::size_t latched = 0;    // at max_dynamic, held there
};

class DynamicProbabilityUpdater {
 public:
  explicit DynamicProbabilityUpdater(const DynamicParams& params);

  /// Updates P(dynamic), observation counts and last-seen times of `map` with a sweep already
  /// registered into the map frame. The sweep must be sanitised (finite, sizes consistent).
  /// For each origin chunk only the map's k-d tree nodes that its rays can reach are visited
  /// (points added since the last tree build are all visited).
  DynamicUpdateStats update(const Sweep& sweep, PointMap* map);
  /// The same rule visiting every map point within reach for every chunk: the reference the
  /// indexed update() is tested against (identical results, several times slower).
  DynamicUpdateStats updateExhaustive(const Sweep& sweep, PointMap* map);

  const DynamicParams& params() const { return p_; }
  /// Bytes of the per-map-point scratch kept between sweeps.
  std::size_t scratchBytes() const;

 private:
  DynamicUpdateStats updateImpl(const Sweep& sweep, PointMap* map, bool indexed);

  DynamicParams p_;
  std::vector<float> best_cos_;             // per map point: cos of the best angle so far
  std::vector<std::int32_t> best_reading_;  // per map point: reading index of it
  bool scratch_clean_ = false;              // best_* hold no ray anywhere (reset after each use)
  std::vector<std::int32_t> candidates_;    // map points within reach of the sweep
  std::vector<Eigen::Vector3f> ray_dirs_;   // per reading point: unit ray from its own origin
};

/// The persistence rule (dynamic.rule: persistence, the default). The reference latches a point
/// dynamic on the first ray that sees through it, so a porous surface (foliage), a thin pole or a
/// wall seen from a slightly wrong pose ends dynamic although nothing changed. Here each
/// observation adds a miss of weight w_v * w_d1 * w_d2 to the run of misses and a hit of weight
/// h = w_v * w_d1 * w_p2, which ends that share h of the run (a full hit ends it). P(dynamic) is
/// the posterior that the point has gone given that run: gone, every ray misses it; present, a run
/// of n misses has probability E[(1 - h)^n] under the point's own hit rate h ~ Beta(hits + 1,
/// misses + porosity_prior). With the defaults a solid point hit ten times is dynamic after two
/// misses in a row, one seen once after four, one hit 9 times in 60 (foliage) after 36. Nothing is
/// latched: a point hit again is static again. Static needs a hit (a quarter weight) in the session
/// that observes the point; a point no later sweep has hit stays at the prior (unknown) until its
/// misses alone make it dynamic.
void addPersistenceObservation(float hit_weight, float miss_weight, PointEvidence* evidence);
/// P(dynamic) of a point from its record (change_prior: the prior that it has gone).
double persistenceDynamicProbability(const DynamicParams& p, const MapParams& map,
                                     const PointEvidence& evidence);

/// One application of the reference rule (dynamic.rule: pomerleau2014) to a single pair, exposed
/// for tests. `read_rel` and `map_rel` are
/// the reading and map points relative to the reading's sensor origin [m], `angle_rad` their
/// angular distance, `normal` the map normal (NaN: viewing-angle weight 1). Returns the new
/// P(dynamic), or `p_dynamic` unchanged when the map point lies behind the reading.
float updatedDynamicProbability(const DynamicParams& p, float p_dynamic,
                                const Eigen::Vector3f& read_rel, const Eigen::Vector3f& map_rel,
                                float angle_rad, const Eigen::Vector3f& normal, bool* updated,
                                bool* confirmed);

}  // namespace asv_map_maintenance
