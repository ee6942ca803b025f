// The paper's evaluation (Section 3.3 and Fig. 5) of any set of filters against ground truth, with
// the raw GPS as baseline: per-sample metrics, their quartiles, the improvement over GPS and
// pairwise Mann-Whitney U tests.
#pragma once

#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "asv_evaluation/metrics.h"
#include "asv_evaluation/statistics.h"
#include "asv_evaluation/trajectory.h"

namespace asv_evaluation {

struct EvaluationOptions {
  AlignmentOptions alignment;
  double truth_velocity_half_window = 0.5;  // [s] central difference of truth positions when the
                                            // truth carries no velocity (theodolite)
  double gps_velocity_half_window = 0.2;    // [s] the GPS-differentiated velocity baseline (5 Hz)
  double discontinuity_period = 0.0;  // [s] common resampling grid for Eq. 7-9; 0 = own samples
  double significance = 0.001;        // Mann-Whitney threshold (the paper's)
};

struct PairwiseTest {
  std::string metric, a, b;
  MannWhitneyResult result;
};

struct EvaluationReport {
  // metric name ("e_pos", "e_vel", "d_pos", "d_vel", "d_att", "e_roll", "e_pitch", "e_yaw") ->
  // series name ("gps", "ic", ...) -> per-sample values
  std::map<std::string, std::map<std::string, MetricSeries>> metrics;
  std::map<std::string, std::map<std::string, Summary>> summaries;
  std::vector<PairwiseTest> tests;
  EvaluationOptions options;

  /// (median_gps - median_filter) / median_gps, as the paper reports it; NaN without a baseline.
  double improvementOverGps(const std::string& metric, const std::string& filter) const;
  /// Markdown tables: quartiles per metric and series, improvement over GPS, pairwise p-values.
  std::string toMarkdown() const;
  /// Every per-sample value: "metric,series,t,value".
  std::string toCsv() const;
  /// The same, streamed: what process_bag writes (a long bag's CSV need not sit in memory).
  void writeCsv(std::ostream& os) const;
  /// ... into `path` atomically (metrics.csv).
  void writeCsv(const std::string& path) const;
};

/// `truth` is the centre of gravity in the map frame (prism already corrected, see
/// mountedPointToBaseLink); `gps` the fixes in the same frame, moved from the antenna to base_link
/// with mountedPointToBaseLink (may be empty); `estimates` the
/// filters by name. Attitude errors are computed where the truth has attitude (simulated truth).
EvaluationReport evaluate(const Trajectory& truth, const Trajectory& gps,
                          const std::map<std::string, Trajectory>& estimates,
                          const EvaluationOptions& options);
/// The estimates by name, not copied (a 2 h trajectory is ~60 MB).
using TrajectoryRefs = std::map<std::string, const Trajectory*>;
EvaluationReport evaluate(const Trajectory& truth, const Trajectory& gps,
                          const TrajectoryRefs& estimates, const EvaluationOptions& options);

/// Without ground truth (another vehicle's bag): how each estimate agrees with the GPS fixes and
/// how smooth it is next to them. `distance` is Eq. 5 in the horizontal plane with the fixes (at
/// base_link) as the reference, so it holds the GPS noise too (the fixes' height is often metres
/// off, and a vessel's is held by the water); `d_pos`, `d_vel` are Eq. 7-8 on a grid of the
/// fixes' median interval, the GPS velocity differentiated over +- that interval (the paper's
/// baseline). "gps" is among the series of d_pos and d_vel.
struct GpsAgreement {
  double period_s = 0.0;  // [s] median interval of the fixes
  std::map<std::string, Summary> distance, d_pos, d_vel;
  std::string toMarkdown() const;
};
GpsAgreement agreementWithGps(const Trajectory& gps,
                              const std::map<std::string, Trajectory>& estimates);
GpsAgreement agreementWithGps(const Trajectory& gps, const TrajectoryRefs& estimates);

}  // namespace asv_evaluation
