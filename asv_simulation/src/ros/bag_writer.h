// Adapts simulator samples to ROS messages and writes them into a rosbag (no master needed).
#pragma once

#include <cstdint>
#include <string>

#include "asv_simulation/samples.h"
#include "asv_simulation/scenario.h"

namespace rosbag {
class Bag;
}

namespace asv_simulation {

/// Counts what went into the bag, for the one-line summary.
struct MissionSummary {
  double duration_s = 0.0;
  long messages = 0;
  double true_distance_m = 0.0;
  double mean_gps_error_m = 0.0;
};

/// Topic names and frames of docs/conventions.md; stamps are start epoch + sensor clock.
class BagSink : public SampleSink {
 public:
  BagSink(rosbag::Bag* bag, std::int64_t start_epoch_unix_s);
  void onStaticTransforms(double true_time_s,
                          const std::vector<StaticTransform>& transforms) override;
  void onImu(const ImuSample& s) override;
  void onCompass(const CompassSample& s) override;
  void onGps(const GpsSample& s) override;
  void onThrusterCommand(const ThrusterCommandSample& s) override;
  void onPrism(const PrismSample& s) override;
  void onGroundTruth(const GroundTruthSample& s) override;
  void onLaserScan(const LaserScanSample& s) override;
  void onEncoder(const EncoderSample& s) override;
  long messages() const { return messages_; }

 private:
  template <typename Message>
  void write(const std::string& topic, const SampleTime& time, const Message& message);

  rosbag::Bag* bag_;
  std::int64_t epoch_s_;
  long messages_ = 0;
};

/// Simulates `duration_s` of `scenario` into `output_path`, atomically (temporary file in the
/// same directory, renamed when complete). Throws std::runtime_error on failure, leaving no
/// partial file behind.
MissionSummary writeMissionBag(const Scenario& scenario, double duration_s,
                               const std::string& output_path);

}  // namespace asv_simulation
