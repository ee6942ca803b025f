// The /diagnostics entry of one estimator, built from its EstimatorAdapter (outside the nodelet so
// that tests and the headless runner see exactly what an operator sees).
#pragma once

#include <diagnostic_updater/DiagnosticStatusWrapper.h>

#include <array>
#include <cstdint>

#include "asv_estimation/ros/estimator_adapter.h"

namespace asv_estimation {

class EstimatorDiagnostics {
 public:
  /// Summary: ERROR while the IMU is refused (the start-up gravity check failed), when the
  /// filter diverged (and was reset) since the previous call, naming why,
  /// or while a mounting is missing; WARN while not initialized, or when measurements
  /// were rejected as invalid or out of order, or the filter restarted on a new timeline, since
  /// the previous call (the message names them); OK otherwise. Then every counter as key/value:
  /// "<sensor> accepted | rejected invalid | rejected out of order | rejected gate | last NIS",
  /// "messages dropped without mounting", "resets", "divergences", "gps fixes beyond the datum
  /// bound".
  void fill(const EstimatorAdapter& adapter, diagnostic_updater::DiagnosticStatusWrapper* stat);

 private:
  struct Seen {
    std::uint64_t rejected_invalid = 0;
    std::uint64_t rejected_out_of_order = 0;
  };
  std::array<Seen, kSensorCount> seen_{};
  std::uint64_t seen_resets_ = 0;
  std::uint64_t seen_divergences_ = 0;
  std::uint64_t seen_beyond_datum_ = 0;
};

}  // namespace asv_estimation
