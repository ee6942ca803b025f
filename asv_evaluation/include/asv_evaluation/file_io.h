// Result files other tools read: TUM trajectories (t x y z qx qy qz qw) and per-sample metric CSVs.
// Every file is written to a temporary name and renamed, so a crash never leaves half a file.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "asv_evaluation/metrics.h"
#include "asv_evaluation/trajectory.h"

namespace asv_evaluation {

/// Writes `content` to `path` atomically (temp file in the same folder, flush, rename).
/// Throws std::runtime_error naming the path on failure.
void writeFileAtomically(const std::string& path, const std::string& content);

/// TUM format text: one line per sample, "t x y z qx qy qz qw", full double precision.
std::string toTum(const Trajectory& trajectory);
void writeTum(const std::string& path, const Trajectory& trajectory);

/// CSV with header "t,x,y,z,qx,qy,qz,qw,vx,vy,vz" [s, m, -, m/s]; velocity columns empty for
/// samples without velocity. Spreadsheet- and pandas-friendly companion of the TUM file.
std::string toTrajectoryCsv(const Trajectory& trajectory);
/// The same, streamed into `path` atomically (a 2 h trajectory is tens of MB of text).
void writeTrajectoryCsv(const std::string& path, const Trajectory& trajectory);

/// Parses TUM text; lines starting with '#' are comments. Throws std::runtime_error naming the
/// source and line on a malformed line. Samples get has_attitude = true, has_velocity = false.
Trajectory parseTum(const std::string& text, const std::string& source_name);
Trajectory readTum(const std::string& path);

/// CSV with header "metric,series,t,value" for many named series.
struct NamedSeries {
  std::string metric;  // e.g. "e_pos"
  std::string series;  // e.g. "mbcf", "gps"
  const MetricSeries* values;
};
std::string toMetricsCsv(const std::vector<NamedSeries>& series);
/// The same rows streamed (a 2 h bag's metrics are hundreds of MB of text).
void writeMetricsCsv(std::ostream& os, const std::vector<NamedSeries>& series);

}  // namespace asv_evaluation
