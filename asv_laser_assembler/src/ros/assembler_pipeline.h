// Message-level half of the ROS wrapper, without a node handle: scans wait here for the TF
// latency, TF and encoder messages are screened, TF is sampled into the core's pose buffer and the
// core's sweeps come out. The nodelet, the node and the in-process tests drive this one class, so
// the bad-input handling tested without a master is the one the nodelet runs.
//
// Every entry point takes the clock `now` [s] (ros::Time::now() in the nodelet). What it guards
// against, each counted in Counters:
// - stamps further than ros.max_stamp_lead ahead of the clock (a stray stamp hours ahead would
//   otherwise block the scan queue, make every later encoder sample look out of order, or make
//   tf2 evict all normal TF as too old);
// - a stream or the clock going back by more than ros.max_backward_jump (bag loop, clock reset):
//   the clock, or two scans in a row, restart the whole pipeline; two encoder samples or TF
//   stamps of base_frame in a row restart only that buffer (one stale stamp is just rejected);
// - holes in the TF of base_frame: tf2 interpolates across any hole, so a pose is sampled only
//   between two TF stamps of base_frame at most pose.max_gap apart;
// - buffers: pending scans, encoder and pose samples and TF stamps are bounded in time (and
//   count), whichever stream stays silent.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <asv_msgs/EncoderAngle.h>
#include <diagnostic_msgs/DiagnosticStatus.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/buffer_core.h>
#include <tf2_msgs/TFMessage.h>
#include <Eigen/Geometry>

#include "asv_laser_assembler/assembler_config.h"
#include "asv_laser_assembler/laser_assembler.h"

namespace asv_laser_assembler {

class AssemblerPipeline {
 public:
  /// Everything rejected or dropped since construction (the core's counters summed over restarts).
  struct Counters {
    AssemblerCounters core;
    std::uint64_t scans_rejected_future = 0;     ///< stamped > max_stamp_lead ahead of the clock
    std::uint64_t scans_dropped_queue_full = 0;  ///< clock stalled while scans kept coming
    std::uint64_t scans_dropped_no_mount = 0;    ///< no TF base_frame -> mount_frame yet
    std::uint64_t encoder_rejected_future = 0;   ///< stamped > max_stamp_lead ahead of the clock
    std::uint64_t tf_rejected = 0;  ///< stamped ahead of the clock, or refused by tf2 (NaN, old)
    std::uint64_t tf_restarts = 0;  ///< TF of base_frame jumped back: TF buffer cleared
    /// TF-grid samples not taken because no two TF stamps of base_frame within pose.max_gap
    /// bracket them (a hole or TF not there yet): those beams end up without pose
    std::uint64_t pose_samples_without_tf = 0;
    std::uint64_t restarts_scan_jump = 0;   ///< scan stamps jumped back: pipeline restarted
    std::uint64_t restarts_clock_jump = 0;  ///< the clock jumped back: pipeline restarted
  };
  struct BufferSizes {
    std::size_t pending_scans = 0;
    std::size_t encoder_samples = 0;
    std::size_t pose_samples = 0;
    std::size_t base_tf_stamps = 0;
    std::size_t sweep_points = 0;  ///< points of the sweep in progress
  };

  /// Pending scans beyond this are dropped oldest first (10 s at 40 Hz).
  static constexpr std::size_t kMaxPendingScans = 400;
  /// TF stamps of base_frame kept at most (on top of the time bound).
  static constexpr std::size_t kMaxBaseTfStamps = 20000;

  /// `tf` receives every transform given to addTf() and is cleared on restarts (not owned).
  AssemblerPipeline(const AssemblerConfig& config, const NodeOptions& options, tf2::BufferCore* tf);

  void addScan(const sensor_msgs::LaserScanConstPtr& scan, double now);
  void addEncoder(const asv_msgs::EncoderAngle& encoder, double now);
  void addTf(const tf2_msgs::TFMessage& message, bool is_static, double now);
  /// Assembles every scan whose last beam is ros.tf_wait behind `now`; returns completed sweeps.
  std::vector<Sweep> process(double now);
  /// Forgets all data (not the counters, not a mount already known): e.g. no more subscribers.
  void restart();
  /// Whether the rays without return (Sweep::no_return) are assembled from the next scan on (see
  /// LaserAssembler::setNoReturnRaysWanted); default true, kept across restarts.
  void setNoReturnRaysWanted(bool wanted);
  /// Hands a sweep from process() back once published (see LaserAssembler::recycle).
  void recycle(Sweep&& sweep) { core_->recycle(std::move(sweep)); }

  Counters counters() const;
  BufferSizes sizes() const;
  bool mountKnown() const { return mount_known_; }

 private:
  void checkClock(double now);
  bool ensureMount();
  void sampleTf(double t_begin, double t_end);
  bool tfStampsBracket(double t) const;
  void discardBefore(double time);

  AssemblerConfig config_;
  NodeOptions options_;
  tf2::BufferCore* tf_;
  std::unique_ptr<LaserAssembler> core_;
  AssemblerCounters earlier_core_counters_;  ///< of the cores before the last restart
  Counters counters_;                        ///< pipeline's own (core field unused)

  bool mount_known_ = false;
  bool no_return_rays_wanted_ = true;
  Eigen::Isometry3d base_to_mount_ = Eigen::Isometry3d::Identity();

  std::deque<sensor_msgs::LaserScanConstPtr> pending_;
  std::deque<double> base_tf_stamps_;  ///< [s] sorted stamps of TF into base_frame
  bool have_now_ = false, have_scan_ = false, have_encoder_ = false, have_tf_ = false;
  double newest_now_ = 0.0;      ///< [s]
  double newest_scan_ = 0.0;     ///< [s]
  double newest_encoder_ = 0.0;  ///< [s] motor clock
  double newest_tf_ = 0.0;       ///< [s] of base_frame
  double last_tf_sample_ = 0.0;  ///< [s] newest pose sample taken from TF
  bool have_tf_sample_ = false;
  /// One stamp of that stream jumped back already (the next one in a row restarts it).
  bool scan_jump_seen_ = false, encoder_jump_seen_ = false, tf_jump_seen_ = false;
};

/// Sum of two counter sets (field by field).
AssemblerCounters operator+(const AssemblerCounters& a, const AssemblerCounters& b);

/// /diagnostics entry: every counter and buffer size as a key, level WARN when a rejection or drop
/// counter grew since `previous`, else OK; `active` false = nobody subscribes to /laser/sweep.
diagnostic_msgs::DiagnosticStatus diagnosticStatus(const std::string& name,
                                                   const AssemblerPipeline::Counters& current,
                                                   const AssemblerPipeline::Counters& previous,
                                                   const AssemblerPipeline::BufferSizes& sizes,
                                                   bool active);

}  // namespace asv_laser_assembler
