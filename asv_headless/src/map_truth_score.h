// A map scored against the simulated truth, the way the DynamicMap benchmark (Zhang et al., ITSC
// 2023) scores a map: static accuracy SA (truly static points classified static), dynamic
// accuracy DA (points of changed objects classified dynamic), the unknown share beside them, per
// object, and the points that lie on no true surface at all (a doubled or smeared shore).
//
// The truth is the scene's geometry (asv_simulation::ShoreScene) of every session the map has
// seen: a map point is labelled by the surface nearest to it once the map's offset (the frame
// error it was built with, mostly the first session's GPS offset) is taken out. Objects whose
// place differs between the sessions' scenes (the moored boat) are "changed" where they no longer
// are in the latest session, and set apart where they are now (nothing yet tells the map they
// will move); objects whose porosity changes with the season (the willow) are reported apart
// from both accuracies.
#pragma once

#include <asv_map_maintenance/point_map.h>

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

namespace asv_headless {

struct TruthScoreParams {
  double surface_tolerance_m = 0.3;      // [m] a map point this close to a true surface lies on it
  double alignment_start_m = 6.0;        // [m] first labelling distance of the map-offset estimate
                                         //     (GPS offsets of a session reach 4-5 m)
  std::size_t alignment_points = 60000;  // [-] points used to estimate the offset (evenly spaced)
};

enum class TruthClass {
  kStatic,        // an object that is the same in every session
  kChanged,       // a moved object's surface where it is no longer in the latest session
  kMovedPresent,  // a moved object where it is in the latest session
  kSeasonal,      // foliage whose density changes with the season
  kNoSurface,     // no true surface of any session within the tolerance
};
const char* truthClassName(TruthClass truth);

struct ObjectScore {
  std::string object;  // material name, moved objects with the session of their place
  TruthClass truth = TruthClass::kStatic;
  std::size_t points = 0, static_points = 0, dynamic_points = 0, unknown_points = 0;
  double rms_distance_m = 0.0;  // [m] RMS distance to the surface (the structure's thickness)
};

struct MapTruthScore {
  Eigen::Vector3d map_offset_m = Eigen::Vector3d::Zero();  // [m] map frame minus scene frame
  std::size_t points = 0;
  std::size_t no_surface_points = 0;
  std::vector<ObjectScore> objects;  // sorted by name; the no-surface points as "(no surface)"

  /// Sums of the objects of one truth class.
  ObjectScore total(TruthClass truth) const;
  /// SA: truly static points classified static among those classified (static or dynamic).
  double staticAccuracy() const;
  /// DA: points of changed objects classified dynamic among those classified.
  double dynamicAccuracy() const;
  /// RMS distance of the boathouse's points to its walls and roof [m] (NaN without any).
  double boathouseRmsM() const;
};

/// Scores `positions` (map frame) with their states against the scenes of `sessions` (the scene
/// label of every session the map has seen, latest last: "october", "april"). Throws
/// std::invalid_argument for an unknown session label, sizes that disagree or no session.
MapTruthScore scoreMapAgainstScenes(const std::vector<Eigen::Vector3f>& positions,
                                    const std::vector<asv_map_maintenance::PointState>& states,
                                    const std::vector<std::string>& sessions,
                                    const TruthScoreParams& params);

/// A Markdown table: one row per object, then the totals, SA, DA and the offset.
std::string toMarkdown(const MapTruthScore& score);
/// "key: value" lines (YAML) of the figures the seeds table collects.
std::string toYaml(const MapTruthScore& score);

}  // namespace asv_headless
