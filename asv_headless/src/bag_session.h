// One headless session: a bag through the estimators, the laser assembler and the map, in the
// bag's order, into a results folder (process_bag, see bag_processor.h). Each stage is a method;
// the state they share (filters, assembler, map, output bag, tallies) is the object's.
#pragma once

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/NavSatFix.h>

#include <chrono>
#include <cstdint>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "asv_estimation/ros/estimator_adapter.h"
#include "asv_evaluation/trajectory.h"
#include "asv_laser_assembler/assembler_config.h"
#include "asv_laser_assembler/laser_assembler.h"
#include "asv_map_maintenance/map_maintainer.h"
#include "async_bag_io.h"
#include "bag_inputs.h"
#include "bag_processor.h"

namespace asv_headless {

class BagSession {
 public:
  explicit BagSession(const ProcessOptions& options);
  /// Throws std::runtime_error naming the missing topic/frame or the unreadable file.
  ProcessSummary run();

 private:
  struct Filter {
    std::string name;
    std::unique_ptr<asv_estimation::EstimatorAdapter> adapter;
    asv_evaluation::Trajectory trajectory;
    std::size_t odometry_count = 0;
    bool fed_by_map = false;      // receives the accepted registrations as map fixes
    bool without_map = false;     // the copy that never does ("<name>_own"): not in the bag
    std::ostringstream offsets;   // online GPS and map offsets, 1 Hz (fed filters)
    double last_offset_t = -1.0;  // [s]
    std::uint64_t fixes_at_last_offset = 0;
  };

  // ---- Set-up, in this order.
  void openInput();
  void planInputs();  // refuses what the bag cannot be processed without; notes what it lacks
  void buildFilters();
  void buildLaser();
  void buildMap();
  void anchorContinuedMap();
  void openOutputs();

  // ---- The pass over the bag, then the results.
  /// What decode() made of an input message: the kinds of ReadMessage.
  enum Input : int {
    kOther = 0,  // a topic not read, or a message of another type: counted only
    kImu,
    kGps,
    kCompass,
    kThrusters,
    kEncoder,
    kScan,
    kTruthOdometry,
    kTruthPrism,
    kTfStatic
  };
  ProcessSummary passAndWriteResults();
  void passOverBag();
  ReadMessage decode(const rosbag::MessageInstance& m) const;  // on the reader thread
  void dispatch(const ReadMessage& m);
  void onImu(const sensor_msgs::Imu& msg);
  void onGps(const sensor_msgs::NavSatFix& msg);
  void drain(Filter& f);
  void writePoseSourceTf(const nav_msgs::Odometry& odom, const Eigen::Vector3d& position);
  void recordOffsets(Filter* f, double t);
  void releaseScans(bool all);
  void processSweeps();
  void processSweep(asv_laser_assembler::Sweep& sweep);
  void fuseRegistration(const asv_map_maintenance::SweepOutcome& out, const ros::Time& stamp);
  void reportProgress(double bag_time);

  // ---- Results.
  void checkFilters() const;
  void writeTrajectories();
  asv_evaluation::Trajectory truthTrajectory();
  void moveGpsToBaseLink(const asv_evaluation::Trajectory& truth);
  std::string estimatorsMarkdown(ProcessSummary* summary) const;
  std::string truthMarkdown(const asv_evaluation::Trajectory& truth,
                            const ProcessSummary& summary) const;
  std::string gpsAgreementMarkdown(const asv_evaluation::Trajectory& truth,
                                   const ProcessSummary& summary) const;
  std::string laserMarkdown() const;
  std::string writeMapAndDescribe() const;
  std::string mapFixesMarkdown() const;
  void closeOutputBag();
  void abandonOutputBag();
  [[noreturn]] void failOutputBag(const std::string& reason);
  /// `msg` is queued for the writer thread, shared: it must not change any more.
  template <class Message>
  void writeOutput(const std::string& topic, const ros::Time& stamp,
                   const boost::shared_ptr<Message>& msg);
  /// `relative` in the output folder, listed in the manifest.
  std::string outputFile(const std::string& relative) const;
  void writeManifest(bool complete, const std::string& error) const;

  const ProcessOptions& o_;
  const InputOptions& in_;
  const std::chrono::steady_clock::time_point wall_start_;

  rosbag::Bag input_;
  std::set<std::string> topics_;
  std::vector<std::string> notes_;  // what the bag lacked and what was done instead
  asv_estimation::ConfigOverrides overrides_;
  Mounts mounts_;
  std::vector<Filter> filters_;
  Filter* pose_source_ = nullptr;
  std::string base_frame_;
  HeadingSource heading_source_;

  std::unique_ptr<asv_laser_assembler::LaserAssembler> assembler_;
  asv_laser_assembler::NodeOptions laser_frames_;
  std::unique_ptr<asv_map_maintenance::MapMaintainer> maintainer_;
  std::string anchor_note_ = "new map: anchored to the pose source's estimate when it started";

  std::string bag_path_, bag_tmp_;
  std::unique_ptr<AsyncBagWriter> output_;  // null: no output bag (or abandoned after a failure)
  mutable std::set<std::string> written_;   // files of this run, relative to the output folder

  asv_evaluation::Trajectory truth_odometry_{"ground_truth"}, prism_{"prism"}, gps_{"gps"};
  std::string gps_frame_;  // frame_id of the first fix: the antenna, mounted per /tf_static
  std::deque<sensor_msgs::LaserScan::ConstPtr> pending_scans_;
  double newest_pose_time_ = -std::numeric_limits<double>::infinity();
  std::size_t sweeps_ = 0, sweep_points_ = 0, registrations_accepted_ = 0,
              registrations_rejected_ = 0, sweeps_refused_ = 0, sweeps_extending_ = 0;
  std::map<std::string, std::size_t> rejection_reasons_;
  std::vector<double> icp_correction_m_;
  // Accepted registrations (position and its covariance in the map frame) for
  // asv_map_anchoring's anchor_session, and the stamp of the sweep that started a new map.
  std::ostringstream registrations_csv_;
  double map_started_at_s_ = std::numeric_limits<double>::quiet_NaN();

  double bag_start_ = 0.0, bag_duration_ = 1e-9;  // [s]
  std::size_t messages_ = 0;
  double last_status_time_ = -1.0;                                        // [s] of bag time
  double last_imu_heading_t_ = -std::numeric_limits<double>::infinity();  // [s]
  std::chrono::steady_clock::time_point last_report_;
};

}  // namespace asv_headless
