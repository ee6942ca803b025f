// What process_bag reads from a bag, as configuration (headless.yaml `inputs`): the topic of each
// sensor, the heading source, the datum and the sensor mountings for bags without /tf_static.
// Everything that decides from the bag's content what can run lives here, so that a bag of
// another vessel (other topic names, no compass, no thruster log, no /tf_static, another site)
// is processed with a configuration instead of being refused.
#pragma once

#include <asv_common/strict_config.h>
#include <asv_estimation/heading_alignment.h>
#include <asv_estimation/ros/static_mounts.h>
#include <asv_msgs/CompassHeading.h>
#include <rosbag/bag.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <tf2_msgs/TFMessage.h>

#include <Eigen/Geometry>

#include <functional>
#include <set>
#include <string>
#include <vector>

namespace asv_headless {

struct InputOptions {
  std::string imu = "/imu/data";
  std::string gps = "/gps/fix";
  std::string compass = "/compass/heading";      // "" = none
  std::string thrusters = "/thrusters/command";  // "" = none
  std::string laser_scan = "/laser/scan";
  std::string laser_encoder = "/laser/encoder";
  std::string truth_odometry = "/ground_truth/odometry";
  std::string truth_prism = "/ground_truth/prism";
  std::string tf_static = "/tf_static";
  std::string heading = "auto";  // auto | compass | imu_orientation
  // Yaw reference of the IMU's orientation: true_north | magnetic | gps_course
  std::string imu_heading_reference = "true_north";
  double imu_heading_period_s = 0.1;  // [s] at most one heading per this from the IMU
  std::string datum = "config";       // config | first_fix
  // "parent child x y z yaw pitch roll" [m, rad], static_transform_publisher's order
  std::vector<std::string> static_transforms;
};

/// Reads the `inputs` section of the headless YAML.
void readInputOptions(asv_common::StrictConfig* config, InputOptions* inputs);

/// "parent child x y z yaw pitch roll" as a transform; throws naming the text when malformed.
geometry_msgs::TransformStamped parseStaticTransform(const std::string& text);

/// The mountings: the bag's static transforms and the configured ones (written to the output bag
/// as its /tf_static). A child frame given by both is refused: which one holds would be a guess.
struct Mounts {
  asv_estimation::StaticMounts lookup;
  tf2_msgs::TFMessage configured;  // from inputs.static_transforms
  bool from_bag = false;
};
void readMounts(rosbag::Bag* bag, const InputOptions& inputs, const std::set<std::string>& topics,
                Mounts* mounts);

/// The first fix of `topic` with a solution and finite coordinates; false if there is none.
bool firstFix(rosbag::Bag* bag, const std::string& topic, double* latitude_deg,
              double* longitude_deg, double* height_m);

/// Where the headings come from, decided from the configuration and the bag's topics.
struct HeadingSource {
  bool from_imu = false;               // false: the compass topic
  bool imu_true_north = true;          // for from_imu: magnetic headings get the declination
  double imu_reference_yaw_rad = 0.0;  // ENU yaw of the IMU orientation's reference frame
  Eigen::Quaterniond q_base_imu = Eigen::Quaterniond::Identity();  // the IMU's mounting
  asv_estimation::HeadingAlignment alignment;  // when aligned with the GPS course
  std::string note;  // for the summary; "" when the compass is used as configured
};

/// Converts a fix to ENU [m] with the estimators' datum; false when it is unusable.
using FixToEnu = std::function<bool(const sensor_msgs::NavSatFix&, Eigen::Vector3d*)>;

/// The compass topic when configured so (inputs.heading compass, or auto and the bag has it),
/// else the IMU's orientation, its reference as inputs.imu_heading_reference says. Throws naming
/// what is missing: the compass topic, an orientation in the IMU messages, the IMU's mounting,
/// or enough driving to align with the GPS course.
HeadingSource decideHeadingSource(rosbag::Bag* bag, const InputOptions& inputs,
                                  const std::set<std::string>& topics,
                                  const asv_estimation::StaticMounts& mounts,
                                  const std::string& base_frame, const FixToEnu& to_enu);

/// Drops the leading slash tf2 refuses ("/gps" of some drivers).
std::string bareFrame(const std::string& frame);

/// A heading measurement of base_link from an IMU message's orientation (none: false), stamped
/// like it, in `base_frame`, the IMU mounted as source.q_base_imu. Variance 0: the estimator's
/// configured compass noise (the orientation's own covariance is of its reference, not ENU's).
bool headingFromImu(const sensor_msgs::Imu& imu, const HeadingSource& source,
                    const std::string& base_frame, asv_msgs::CompassHeading* heading);

}  // namespace asv_headless
