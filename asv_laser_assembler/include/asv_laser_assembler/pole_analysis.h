// The pole experiment of Hitz et al. (ISER 2014, Sec. 3.2, Fig. 6): a retro-reflective vertical
// pole is extracted from each sweep by an intensity threshold (optionally inside a box), a 3D
// line is fitted (PCA), and the RMS point-to-line distance and the line's inclination from the
// vertical measure how much the assembly distorted the cloud.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "asv_laser_assembler/geometry_fit.h"
#include "asv_laser_assembler/types.h"

namespace asv_laser_assembler {

struct PoleExtraction {
  float min_intensity = 0.0f;  ///< device units; points at or above belong to the pole
  bool use_region = false;     ///< additionally require the point inside [region_min, region_max]
  Eigen::Vector3d region_min = Eigen::Vector3d::Constant(-1e9);  ///< [m] fixed frame
  Eigen::Vector3d region_max = Eigen::Vector3d::Constant(1e9);   ///< [m] fixed frame
  std::size_t min_points = 10;  ///< fewer extracted points: the sweep is not evaluated
};

struct PoleResult {
  bool valid = false;
  std::size_t num_points = 0;
  double rms_distance = 0.0;  ///< [m]
  double inclination = 0.0;   ///< [rad] from vertical
  LineFit line;
};

Points3d extractPole(const Sweep& sweep, const PoleExtraction& extraction);
PoleResult analysePole(const Sweep& sweep, const PoleExtraction& extraction);

/// Five-number summary (plus mean) of one metric over all sweeps, as drawn in a box plot.
struct BoxStatistics {
  std::size_t count = 0;
  double min = 0.0, q1 = 0.0, median = 0.0, q3 = 0.0, max = 0.0, mean = 0.0;
};
/// Quartiles by linear interpolation between order statistics; non-finite values are ignored.
BoxStatistics boxStatistics(std::vector<double> values);

/// One evaluated sweep of one pose source.
struct PoleSweepRecord {
  std::string source;  ///< name of the pose source (e.g. "baseline_2d", "mbcf", "ground_truth")
  std::size_t sweep_index = 0;
  double start_time = 0.0;  ///< [s]
  PoleResult result;
};

/// source,sweep,start_time_s,num_points,valid,rms_m,inclination_deg (one line per record).
std::string poleSweepsCsv(const std::vector<PoleSweepRecord>& records);
/// source,metric,count,min,q1,median,q3,max,mean over the valid sweeps of each source
/// (metrics rms_m and inclination_deg), sources in first-appearance order.
std::string poleSummaryCsv(const std::vector<PoleSweepRecord>& records);

/// Pass/fail criteria of the pole experiment (the "what it must show"): every source
/// other than the baseline must shrink the baseline's median line RMS by `max_rms_ratio` and keep
/// its median inclination under `max_median_inclination_deg`, over at least `min_sweeps` sweeps.
struct PoleCheckCriteria {
  std::string baseline;                     ///< source name of the 2D baseline (e.g. "baseline_2d")
  double max_rms_ratio = 1.0 / 3.0;         ///< [-] median RMS(source) / median RMS(baseline)
  double max_median_inclination_deg = 1.0;  ///< [deg]
  std::size_t min_sweeps = 40;              ///< [-] valid sweeps each source needs
};

struct PoleSourceVerdict {
  std::string source;
  BoxStatistics rms_m, inclination_deg;  ///< over the source's valid sweeps
  double rms_ratio = 0.0;                ///< [-] median RMS / baseline median RMS
  bool passed = false;
  std::string reason;  ///< why it failed (empty when it passed)
};

struct PoleCheckOutcome {
  bool passed = false;  ///< every non-baseline source passed (and >= 1 exists)
  BoxStatistics baseline_rms_m, baseline_inclination_deg;
  std::vector<PoleSourceVerdict> verdicts;  ///< one per non-baseline source, first-appearance order
  std::string report;                       ///< human-readable, one line per source
};

/// Evaluates `criteria` on the records; a missing or too short baseline fails every source.
PoleCheckOutcome checkPoleSources(const std::vector<PoleSweepRecord>& records,
                                  const PoleCheckCriteria& criteria);

}  // namespace asv_laser_assembler
