// Sensor samples as plain structs with double times, and the sink that receives them.
//
// A sample carries the true time of the measurement and the stamp its sensor's own clock put
// on it (true time + clock offset + jitter) [s since the start of the run]. The bag writer
// adapts samples to ROS messages; a new sensor adds a struct and a sink method here and a
// SensorModel, never a change to the physics.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace asv_simulation {

struct SampleTime {
  double true_time_s = 0.0;  // when the quantity was measured [s]
  double stamp_s = 0.0;      // the sensor clock's reading at that moment [s]
};

/// Mounting of a sensor frame in base_link (what /tf_static carries).
struct StaticTransform {
  std::string parent_frame, child_frame;
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // child axes in parent
};

struct ImuSample {
  SampleTime time;
  Eigen::Vector3d angular_velocity_radps = Eigen::Vector3d::Zero();  // imu_link axes
  Eigen::Vector3d specific_force_mps2 = Eigen::Vector3d::Zero();     // imu_link, +g up at rest
  double gyro_variance_radps2 = 0.0;  // per-sample white-noise variance [(rad/s)^2]
  double accel_variance_mps2 = 0.0;   // [(m/s^2)^2]
};

struct CompassSample {
  SampleTime time;
  double heading_rad = 0.0;  // clockwise from north, [-pi, pi)
  double variance_rad2 = 0.0;
  bool true_north = true;  // false: referenced to magnetic north
};

struct GpsSample {
  SampleTime time;
  double latitude_deg = 0.0, longitude_deg = 0.0, altitude_m = 0.0;    // WGS84, ellipsoidal
  Eigen::Vector3d position_variance_enu_m2 = Eigen::Vector3d::Zero();  // as the receiver reports
  // Evaluation only (not in the message): where the antenna truly was, and the error [m].
  Eigen::Vector3d true_antenna_map_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d error_map_m = Eigen::Vector3d::Zero();
};

struct ThrusterCommandSample {
  SampleTime time;
  std::vector<std::string> names;
  std::vector<double> thrust_n;
};

struct PrismSample {
  SampleTime time;
  Eigen::Vector3d position_map_m = Eigen::Vector3d::Zero();  // theodolite reading, map
};

struct GroundTruthSample {
  SampleTime time;
  Eigen::Vector3d position_map_m = Eigen::Vector3d::Zero();  // base_link (CoG) in map
  Eigen::Quaterniond orientation_map_base = Eigen::Quaterniond::Identity();
  Eigen::Vector3d linear_velocity_base_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity_base_radps = Eigen::Vector3d::Zero();
};

/// One revolution of the scanner (sensor_msgs/LaserScan semantics; no return = +inf).
struct LaserScanSample {
  SampleTime time;  // of the first beam
  double angle_min_rad = 0.0, angle_increment_rad = 0.0;
  double time_increment_s = 0.0, scan_time_s = 0.0;
  double range_min_m = 0.0, range_max_m = 0.0;
  std::vector<float> ranges_m, intensities;
};

struct EncoderSample {
  SampleTime time;
  double angle_rad = 0.0;  // nodding angle, positive tilts the scan plane up
};

class SampleSink {
 public:
  virtual ~SampleSink() = default;
  virtual void onStaticTransforms(double /*true_time_s*/, const std::vector<StaticTransform>&) {}
  virtual void onImu(const ImuSample&) {}
  virtual void onCompass(const CompassSample&) {}
  virtual void onGps(const GpsSample&) {}
  virtual void onThrusterCommand(const ThrusterCommandSample&) {}
  virtual void onPrism(const PrismSample&) {}
  virtual void onGroundTruth(const GroundTruthSample&) {}
  virtual void onLaserScan(const LaserScanSample&) {}
  virtual void onEncoder(const EncoderSample&) {}
};

/// Keeps every sample in memory (tests, statistics).
class RecordingSink : public SampleSink {
 public:
  void onStaticTransforms(double, const std::vector<StaticTransform>& t) override {
    transforms = t;
  }
  void onImu(const ImuSample& s) override { imu.push_back(s); }
  void onCompass(const CompassSample& s) override { compass.push_back(s); }
  void onGps(const GpsSample& s) override { gps.push_back(s); }
  void onThrusterCommand(const ThrusterCommandSample& s) override {
    thruster_commands.push_back(s);
  }
  void onPrism(const PrismSample& s) override { prism.push_back(s); }
  void onGroundTruth(const GroundTruthSample& s) override { ground_truth.push_back(s); }
  void onLaserScan(const LaserScanSample& s) override { laser_scans.push_back(s); }
  void onEncoder(const EncoderSample& s) override { encoder.push_back(s); }

  std::vector<StaticTransform> transforms;
  std::vector<ImuSample> imu;
  std::vector<CompassSample> compass;
  std::vector<GpsSample> gps;
  std::vector<ThrusterCommandSample> thruster_commands;
  std::vector<PrismSample> prism;
  std::vector<GroundTruthSample> ground_truth;
  std::vector<LaserScanSample> laser_scans;
  std::vector<EncoderSample> encoder;
};

}  // namespace asv_simulation
