// One estimator behind ROS messages, without a node: configuration, sensor mountings, message
// conversion and the odometry/status it produces. The nodelets wrap it with subscribers, a TF
// listener and publishers; the headless bag processor feeds it straight from a bag. Both thus run
// the same code from message to estimate.
#pragma once

#include <asv_msgs/CompassHeading.h>
#include <asv_msgs/EstimatorStatus.h>
#include <asv_msgs/ThrusterCommand.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>

#include <Eigen/Geometry>

#include <functional>
#include <memory>
#include <string>

#include "asv_estimation/estimator.h"
#include "asv_estimation/geodesy.h"
#include "asv_estimation/params.h"

namespace asv_estimation {

/// What a run may set over the YAML file, for what only the data tells: a bag without thruster
/// commands (model.thrust_commands false), a datum at the bag's first fix (another site).
struct ConfigOverrides {
  bool no_thrust_commands = false;
  bool datum_given = false;
  double datum_latitude_deg = 0.0;  // [deg] WGS84
  double datum_longitude_deg = 0.0;
  double datum_height_m = 0.0;  // [m] ellipsoidal
};

class EstimatorAdapter {
 public:
  /// Pose of a sensor frame in base_link (FLU): q_base_sensor, t_base_sensor [m]. Returns false
  /// while the mounting is unknown (its messages are then dropped and counted as unmounted).
  using MountLookup = std::function<bool(
      const std::string& base_frame, const std::string& sensor_frame,
      Eigen::Quaterniond* q_base_sensor, Eigen::Vector3d* t_base_sensor, std::string* error)>;

  /// kind: "ic" | "mb3d" | "mbcf". Reads `config_file` with asv_common::StrictConfig; throws
  /// (naming every bad key, or the unknown kind) when it is unusable.
  EstimatorAdapter(const std::string& kind, const std::string& config_file, MountLookup lookup,
                   const ConfigOverrides& overrides = ConfigOverrides());
  ~EstimatorAdapter();

  // Each returns false when the message was dropped before the filter (mounting unknown); the
  // filter itself counts what it rejects.
  bool onImu(const sensor_msgs::Imu& msg);
  bool onGps(const sensor_msgs::NavSatFix& msg);
  bool onCompass(const asv_msgs::CompassHeading& msg);
  bool onThrust(const asv_msgs::ThrusterCommand& msg);
  /// A registration to the shore map: base_link's pose in the map frame with its covariance, as
  /// asv_map_maintenance publishes it on icp_odom (the translation and its 3x3 covariance are
  /// used). False when dropped before the filter: its frames are not the world and base frames
  /// of this estimator (a map in another frame would shift the boat). See Estimator::addMapFix.
  bool onMapFix(const nav_msgs::Odometry& msg);
  /// The map anchor (see Estimator): started now from this estimator's poses, or a prior of the
  /// map's offset (map minus world coordinates, ENU [m], [m^2]), or the GPS-offset statistics.
  bool anchorMapToCurrentEstimate() { return filter_->anchorMapToCurrentEstimate(); }
  /// The map was just started from the poses of `map_builder` (another estimator of this run).
  bool anchorMapToEstimateOf(const Estimator& map_builder);
  void setMapOffsetPrior(const Eigen::Vector3d& offset_enu, const Eigen::Matrix3d& covariance_enu);
  void setMapOffsetPriorFromGpsStatistics() { filter_->setMapOffsetPriorFromGpsStatistics(); }
  /// False for filters without map-offset states (IC) or with map_fix.enabled false.
  bool usesMapFixes() const { return filter_->fusesMapFixes(); }
  /// The map's offset estimate (map minus world, ENU [m]); false (and zero) until a map is
  /// anchored.
  bool mapOffsetEnu(Eigen::Vector3d* offset_enu) const;
  /// End of a recording: releases every buffered measurement.
  void flush();

  /// The estimate as odometry when it advanced since the last call, else null.
  nav_msgs::OdometryPtr takeOdometry();
  asv_msgs::EstimatorStatusPtr status(const ros::Time& stamp) const;
  /// GPS fix in the world frame (ENU) with the filter's own converter; false if unconvertible.
  bool worldPosition(const sensor_msgs::NavSatFix& msg, Eigen::Vector3d* enu) const;

  const Estimator& filter() const { return *filter_; }
  const OutputParams& output() const { return output_; }
  void setPublishTf(bool publish) { output_.publish_tf = publish; }
  /// False for filters that ignore thruster commands (IC).
  bool usesThrusters() const { return !thruster_names_.empty(); }
  /// True when every sensor's mounting has been found.
  bool mounted() const;
  /// Messages dropped because their sensor's mounting was unknown.
  std::uint64_t unmountedDrops() const { return unmounted_drops_; }
  const std::string& lastMountError() const { return last_mount_error_; }
  /// Why every IMU sample is refused, naming the mounting to check; "" while it is not.
  std::string imuRefusal() const;
  /// GPS fixes refused for lying farther than world_frame.max_datum_distance_m from the datum
  /// (also counted invalid by the filter), and the farthest of them [m].
  std::uint64_t fixesBeyondDatumBound() const { return fixes_beyond_datum_; }
  double farthestFixFromDatumM() const { return farthest_fix_from_datum_m_; }

 private:
  struct Mount {
    std::string frame;
    bool known = false;
    Eigen::Quaterniond q_base_sensor = Eigen::Quaterniond::Identity();
    Eigen::Vector3d t_base_sensor = Eigen::Vector3d::Zero();
  };
  bool mount(Mount* m, const std::string& message_frame);

  MountLookup lookup_;
  OutputParams output_;
  std::vector<std::string> thruster_names_;
  std::unique_ptr<GeodeticConverter> geodesy_;
  double grid_convergence_ = 0.0;
  std::unique_ptr<Estimator> filter_;
  Mount imu_mount_, gps_mount_, compass_mount_;
  double last_taken_stamp_ = -1.0;
  std::uint64_t unmounted_drops_ = 0;
  std::uint64_t fixes_beyond_datum_ = 0;
  double farthest_fix_from_datum_m_ = 0.0;
  std::string last_mount_error_;
};

}  // namespace asv_estimation
