#include "asv_estimation/ros/estimator_diagnostics.h"

#include <diagnostic_msgs/DiagnosticStatus.h>

#include <string>

namespace asv_estimation {

void EstimatorDiagnostics::fill(const EstimatorAdapter& adapter,
                                diagnostic_updater::DiagnosticStatusWrapper* stat) {
  const Estimator& filter = adapter.filter();
  // What went wrong since the last report: an operator needs it in the summary, the totals alone
  // hide whether a rejection is old or still happening.
  std::string news;
  auto note = [&news](const std::string& what) { news += (news.empty() ? "" : ", ") + what; };
  for (std::size_t i = 0; i < kSensorCount; ++i) {
    const Sensor sensor = static_cast<Sensor>(i);
    if (sensor == Sensor::kThrusters && !adapter.usesThrusters()) continue;
    if (sensor == Sensor::kMapFix && !adapter.usesMapFixes()) continue;
    const SensorCounters& c = filter.counters(sensor);
    Seen& seen = seen_[i];
    if (c.rejected_invalid > seen.rejected_invalid) {
      note(std::string(sensorName(sensor)) + " " +
           std::to_string(c.rejected_invalid - seen.rejected_invalid) + " invalid");
    }
    if (c.rejected_out_of_order > seen.rejected_out_of_order) {
      note(std::string(sensorName(sensor)) + " " +
           std::to_string(c.rejected_out_of_order - seen.rejected_out_of_order) + " out of order");
    }
    seen.rejected_invalid = c.rejected_invalid;
    seen.rejected_out_of_order = c.rejected_out_of_order;
  }
  if (filter.resets() > seen_resets_) {
    note(std::to_string(filter.resets() - seen_resets_) + " restart(s) on a new timeline");
  }
  seen_resets_ = filter.resets();
  if (adapter.fixesBeyondDatumBound() > seen_beyond_datum_) {
    note("gps " + std::to_string(adapter.fixesBeyondDatumBound() - seen_beyond_datum_) +
         " beyond world_frame.max_datum_distance_m (" +
         std::to_string(static_cast<long long>(adapter.farthestFixFromDatumM())) +
         " m from the datum: set the datum where the boat works)");
  }
  seen_beyond_datum_ = adapter.fixesBeyondDatumBound();
  // A divergence since the last report is an ERROR: the estimates before it were wrong, and the
  // filter is initializing again.
  std::string diverged;
  if (filter.divergences() > seen_divergences_) {
    diverged = std::to_string(filter.divergences() - seen_divergences_) + " divergence(s)";
    if (!filter.divergenceLog().empty())
      diverged += " (last logged: " + filter.divergenceLog().back().reason + ")";
  }
  seen_divergences_ = filter.divergences();
  const std::string suffix = news.empty() ? "" : "; since last report: " + news;

  if (!adapter.imuRefusal().empty()) {
    stat->summary(diagnostic_msgs::DiagnosticStatus::ERROR,
                  "IMU refused: " + adapter.imuRefusal() + suffix);
  } else if (!diverged.empty()) {
    stat->summary(diagnostic_msgs::DiagnosticStatus::ERROR,
                  "diverged and reset: " + diverged + suffix);
  } else if (!adapter.mounted()) {
    stat->summary(diagnostic_msgs::DiagnosticStatus::ERROR,
                  "sensor mounting missing in TF" + suffix);
  } else if (!filter.initialized()) {
    stat->summary(diagnostic_msgs::DiagnosticStatus::WARN, "waiting for GPS and compass" + suffix);
  } else if (!news.empty()) {
    stat->summary(diagnostic_msgs::DiagnosticStatus::WARN, "tracking" + suffix);
  } else {
    stat->summary(diagnostic_msgs::DiagnosticStatus::OK, "tracking");
  }
  for (std::size_t i = 0; i < kSensorCount; ++i) {
    const Sensor sensor = static_cast<Sensor>(i);
    if (sensor == Sensor::kThrusters && !adapter.usesThrusters()) continue;
    if (sensor == Sensor::kMapFix && !adapter.usesMapFixes()) continue;
    const SensorCounters& c = filter.counters(sensor);
    const std::string n = sensorName(sensor);
    stat->add(n + " accepted", c.accepted);
    stat->add(n + " rejected invalid", c.rejected_invalid);
    stat->add(n + " rejected out of order", c.rejected_out_of_order);
    stat->add(n + " rejected gate", c.rejected_gate);
    stat->add(n + " last NIS", c.last_nis);
  }
  stat->add("messages dropped without mounting", adapter.unmountedDrops());
  stat->add("resets", filter.resets());
  stat->add("divergences", filter.divergences());
  stat->add("gps fixes beyond the datum bound", adapter.fixesBeyondDatumBound());
}

}  // namespace asv_estimation
