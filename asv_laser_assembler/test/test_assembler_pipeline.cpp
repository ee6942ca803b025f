// Bad-input matrix through AssemblerPipeline, the class the nodelet and the node run (the nodelet
// adds only subscriptions, publishing and /diagnostics). Fed from the analytic scene the way the
// boat feeds the nodelet: TF and encoder at 100 Hz delivered at their stamps, scans at 40 Hz
// delivered once their last beam is past, the clock running with the scene. Every case checks: no
// crash, every emitted point finite and on the known scene (wall plane, pole cylinder), the bad
// input counted, and correct sweeps from the good data after it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "analytic_scene.h"
#include "assembler_pipeline.h"
#include "asv_laser_assembler/geometry_fit.h"
#include "stamped_transform.h"

namespace asv_laser_assembler {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kOnScene = 0.001;  // [m] exact scene: interpolation error only (clean: 0.15 mm)
constexpr double kStampOffset = 10000.0;  // [s] ROS stamp = scene time + offset (ros::Time >= 0)
constexpr double kHour = 3600.0;          // [s]

geometry_msgs::TransformStamped transform(double stamp, const std::string& parent,
                                          const std::string& child, const Eigen::Vector3d& p,
                                          const Eigen::Quaterniond& q) {
  return test::stampedTransform(ros::Time(stamp), parent, child, p, q);
}

struct Event {
  enum Kind { kScan, kEncoder, kTf } kind = kScan;
  double deliver = 0.0;     ///< [s] scene time at which it reaches the pipeline
  double scene_time = 0.0;  ///< [s] of the sample (scan: first beam)
  sensor_msgs::LaserScanPtr scan;
  asv_msgs::EncoderAngle encoder;
  tf2_msgs::TFMessage tf;
};
using Events = std::vector<Event>;

/// Events of one kind, in delivery order.
std::vector<Event*> ofKind(Events* events, Event::Kind kind) {
  std::vector<Event*> out;
  for (Event& e : *events) {
    if (e.kind == kind) out.push_back(&e);
  }
  return out;
}

struct SceneCheck {
  std::size_t points = 0, wall_points = 0, pole_points = 0, unknown_points = 0, non_finite = 0;
  double max_wall_error = 0.0, max_pole_error = 0.0;  // [m]
};

class Feed {
 public:
  test::Simulator sim;
  AssemblerConfig config;
  NodeOptions options;
  tf2::BufferCore tf;
  std::unique_ptr<AssemblerPipeline> pipeline;
  std::vector<Sweep> sweeps;
  double stamp_offset = kStampOffset;  ///< [s] stamps = scene time + this
  double clock_offset = kStampOffset;  ///< [s] clock = scene delivery time + this

  explicit Feed(bool send_mount = true, const test::Motion& motion = nodMotion()) {
    sim.motion = motion;
    config = sim.calibration;
    pipeline = std::make_unique<AssemblerPipeline>(config, options, &tf);
    if (send_mount) sendMount(0.0);
  }
  static test::Motion nodMotion() {
    test::Motion m;
    m.nod_period = 2.0;  // reversals at 0.5 s, 1.5 s, 2.5 s, ...
    return m;
  }

  void sendMount(double scene_time) {
    tf2_msgs::TFMessage m;
    m.transforms.push_back(transform(scene_time + stamp_offset, "base_link", "laser_mount",
                                     sim.calibration.base_to_mount.translation(),
                                     Eigen::Quaterniond(sim.calibration.base_to_mount.linear())));
    pipeline->addTf(m, true, scene_time + clock_offset);
  }

  Events events(double t0, double t1) {
    Events out;
    for (long k = std::lround(std::ceil(t0 / 0.01 - 1e-9)); k * 0.01 < t1 - 1e-9; ++k) {
      const double t = k * 0.01;
      Event tf_event;
      tf_event.kind = Event::kTf;
      tf_event.deliver = tf_event.scene_time = t;
      tf_event.tf.transforms.push_back(transform(t + stamp_offset, "map", "base_link",
                                                 sim.motion.position(t), sim.motion.attitude(t)));
      out.push_back(tf_event);
      Event enc;
      enc.kind = Event::kEncoder;
      enc.deliver = enc.scene_time = t;
      const double te = t + sim.calibration.encoder_time_offset;
      enc.encoder.header.stamp = ros::Time(te + stamp_offset);
      enc.encoder.header.frame_id = "laser_mount";
      enc.encoder.angle = sim.encoderReading(te);
      out.push_back(enc);
    }
    for (long k = std::lround(std::ceil(t0 / sim.scan_period - 1e-9));
         k * sim.scan_period < t1 - 1e-9; ++k) {
      const double t = k * sim.scan_period;
      const test::SimulatedScan s = sim.scan(t);
      Event e;
      e.kind = Event::kScan;
      e.scene_time = t;
      e.deliver = t + 0.02;  // after its last beam (18.75 ms)
      e.scan.reset(new sensor_msgs::LaserScan);
      e.scan->header.stamp = ros::Time(t + stamp_offset);
      e.scan->header.frame_id = "laser";
      e.scan->angle_min = sim.angle_min;
      e.scan->angle_increment = sim.angle_increment;
      e.scan->angle_max = sim.angle_min + (sim.num_beams - 1) * sim.angle_increment;
      e.scan->time_increment = sim.time_increment;
      e.scan->scan_time = sim.scan_period;
      e.scan->range_min = 0.02;
      e.scan->range_max = 60.0;
      e.scan->ranges = s.ranges;
      e.scan->intensities = s.intensities;
      out.push_back(e);
    }
    std::stable_sort(out.begin(), out.end(),
                     [](const Event& a, const Event& b) { return a.deliver < b.deliver; });
    return out;
  }

  void deliver(Events events) {
    std::stable_sort(events.begin(), events.end(),
                     [](const Event& a, const Event& b) { return a.deliver < b.deliver; });
    for (const Event& e : events) {
      const double now = e.deliver + clock_offset;
      switch (e.kind) {
        case Event::kScan:
          pipeline->addScan(e.scan, now);
          break;
        case Event::kEncoder:
          pipeline->addEncoder(e.encoder, now);
          break;
        case Event::kTf:
          pipeline->addTf(e.tf, false, now);
          break;
      }
      for (Sweep& s : pipeline->process(now)) sweeps.push_back(std::move(s));
      const AssemblerPipeline::BufferSizes b = pipeline->sizes();
      max_encoder_samples = std::max(max_encoder_samples, b.encoder_samples);
      max_pose_samples = std::max(max_pose_samples, b.pose_samples);
      max_pending = std::max(max_pending, b.pending_scans);
    }
  }

  void run(double t0, double t1, const std::function<void(Events*)>& mutate = {}) {
    Events e = events(t0, t1);
    if (mutate) mutate(&e);
    deliver(std::move(e));
  }

  AssemblerPipeline::Counters counters() const { return pipeline->counters(); }
  /// Lets the clock reach scene time `t` without new data (every waiting scan is assembled).
  void settle(double t) {
    for (Sweep& s : pipeline->process(t + clock_offset)) sweeps.push_back(std::move(s));
  }

  /// Every emitted point: finite, and on the wall or on the pole (by its intensity); points whose
  /// beam time (scene time) lies in (skip_begin, skip_end) are left out.
  SceneCheck check(double skip_begin = kInf, double skip_end = kInf) const {
    SceneCheck c;
    for (const Sweep& s : sweeps) {
      for (const SweepPoint& p : s.points) {
        const double t = s.start_time + p.t_offset - stamp_offset;
        if (t > skip_begin && t < skip_end) continue;
        ++c.points;
        const float v[] = {p.x,        p.y,        p.z,        p.intensity,
                           p.t_offset, p.origin_x, p.origin_y, p.origin_z};
        bool finite = true;
        for (float x : v) finite = finite && std::isfinite(x);
        if (!finite) {
          ++c.non_finite;
          continue;
        }
        const Eigen::Vector3d q(p.x, p.y, p.z);
        if (p.intensity == sim.scene.wall_intensity) {
          ++c.wall_points;
          c.max_wall_error = std::max(
              c.max_wall_error, std::abs(sim.scene.wall_normal.dot(q) - sim.scene.wall_offset));
        } else if (p.intensity == sim.scene.pole_intensity) {
          ++c.pole_points;
          c.max_pole_error =
              std::max(c.max_pole_error,
                       std::abs((q.head<2>() - sim.scene.pole_xy).norm() - sim.scene.pole_radius));
        } else {
          ++c.unknown_points;
        }
      }
    }
    return c;
  }

  /// Sweeps starting at or after scene time `t` (at the current stamp offset) whose wall is a
  /// plane within 1 mm RMS over > 5000 points.
  std::size_t goodSweepsFrom(double t) const {
    std::size_t n = 0;
    for (const Sweep& s : sweeps) {
      if (s.start_time < t + stamp_offset - 1e-6) continue;
      Points3d wall;
      for (const SweepPoint& p : s.points) {
        if (p.intensity == sim.scene.wall_intensity) wall.emplace_back(p.x, p.y, p.z);
      }
      const PlaneFit fit = fitPlane(wall);
      if (wall.size() > 5000 && fit.valid && fit.rms_distance < 1e-3) ++n;
    }
    return n;
  }

  std::size_t max_encoder_samples = 0, max_pose_samples = 0, max_pending = 0;
};

void expectOnScene(const Feed& f, const char* what) {
  const SceneCheck c = f.check();
  std::printf(
      "%s: %zu sweeps, %zu points (wall %zu, pole %zu), max error wall %.2e m, pole %.2e m\n", what,
      f.sweeps.size(), c.points, c.wall_points, c.pole_points, c.max_wall_error, c.max_pole_error);
  EXPECT_GT(c.points, 0u) << what;
  EXPECT_EQ(c.non_finite, 0u) << what;
  EXPECT_EQ(c.unknown_points, 0u) << what;
  EXPECT_LT(c.max_wall_error, kOnScene) << what;
  EXPECT_LT(c.max_pole_error, kOnScene) << what;
}

/// Beams (of the 40 Hz scans) whose laser time lies in (t0, t1).
std::uint64_t beamsBetween(const test::Simulator& sim, double t0, double t1) {
  std::uint64_t n = 0;
  for (long k = 0; k * sim.scan_period < t1 + 1.0; ++k) {
    for (int i = 0; i < sim.num_beams; ++i) {
      const double t = k * sim.scan_period + i * sim.time_increment;
      n += (t > t0 && t < t1) ? 1 : 0;
    }
  }
  return n;
}

// A clean run: the reference the bad-input runs are compared with.
TEST(AssemblerPipeline, CleanFeedGivesExactSweeps) {
  Feed f;
  f.run(0.0, 6.2);
  expectOnScene(f, "clean");
  EXPECT_EQ(f.goodSweepsFrom(0.4), 5u);  // [0.5, 1.5) ... [4.5, 5.5)
  const AssemblerCounters c = f.counters().core;
  EXPECT_EQ(c.scans_processed, c.scans_received);
  EXPECT_EQ(c.beams_no_pose, 0u);
  EXPECT_EQ(c.beams_no_encoder, 0u);
}

// The nodelet asks for the rays without return only while someone subscribes to them: without,
// the sweeps are bitwise those made with the rays and hold none, also after a restart (bag loop).
TEST(AssemblerPipeline, RaysWithoutReturnOnlyForAConsumerAndTheSameSweepsEitherWay) {
  Feed with_rays, without_rays;
  without_rays.pipeline->setNoReturnRaysWanted(false);
  for (Feed* f : {&with_rays, &without_rays}) {
    f->run(0.0, 2.2);
    f->pipeline->restart();
    f->run(2.2, 4.8);  // sweeps 0.5-1.5 s, then after the restart 2.5-3.5 s and 3.5-4.5 s
  }
  ASSERT_EQ(with_rays.sweeps.size(), without_rays.sweeps.size());
  ASSERT_GE(with_rays.sweeps.size(), 3u);
  std::size_t rays = 0;
  for (std::size_t k = 0; k < with_rays.sweeps.size(); ++k) {
    const Sweep& a = with_rays.sweeps[k];
    const Sweep& b = without_rays.sweeps[k];
    EXPECT_EQ(a.start_time, b.start_time) << "sweep " << k;
    ASSERT_EQ(a.points.size(), b.points.size()) << "sweep " << k;
    EXPECT_EQ(std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(SweepPoint)),
              0)
        << "sweep " << k;
    EXPECT_TRUE(b.no_return.empty()) << "sweep " << k;
    rays += a.no_return.size();
  }
  EXPECT_GT(rays, 10000u);
  EXPECT_EQ(without_rays.counters().core.beams_no_return, 0u);
  EXPECT_GE(with_rays.counters().core.beams_no_return, rays);
  expectOnScene(without_rays, "without rays");
}

TEST(AssemblerPipeline, NonFiniteScanFieldsRejectEachScan) {
  Feed f;
  f.run(0.0, 2.0);
  f.run(2.0, 3.0, [](Events* e) {
    const std::vector<Event*> scans = ofKind(e, Event::kScan);
    int k = 0;
    for (const double bad : {kNaN, kInf, -kInf}) {
      scans[k++]->scan->angle_min = bad;
      scans[k++]->scan->angle_max = bad;
      scans[k++]->scan->angle_increment = bad;
      scans[k++]->scan->time_increment = bad;
      scans[k++]->scan->scan_time = bad;
      scans[k++]->scan->range_min = bad;
      scans[k++]->scan->range_max = bad;
    }
  });
  f.run(3.0, 6.2);
  const AssemblerCounters c = f.counters().core;
  EXPECT_EQ(c.scans_rejected_angles, 9u);
  EXPECT_EQ(c.scans_rejected_time_increment, 6u);
  EXPECT_EQ(c.scans_rejected_range_limits, 6u);
  EXPECT_EQ(c.scans_processed + 21u, c.scans_received);
  expectOnScene(f, "non-finite scan fields");
  EXPECT_GE(f.goodSweepsFrom(3.0), 2u);
}

// Non-finite ranges and intensities drop exactly those beams (the rest of the scan is used).
TEST(AssemblerPipeline, NonFiniteRangesAndIntensitiesDropOnlyThoseBeams) {
  Feed clean, f;
  clean.run(0.0, 4.2);
  std::size_t corrupted_ranges = 0, corrupted_intensities = 0;
  f.run(0.0, 4.2, [&](Events* e) {
    const std::vector<Event*> scans = ofKind(e, Event::kScan);
    const float bad[] = {std::nanf(""), INFINITY, -INFINITY};
    // Scans 90 and 100 (2.25 s, 2.5 s): the first 30 beams on the wall or pole.
    for (std::size_t i = 0, n = 0; n < 30 && i < scans[90]->scan->ranges.size(); ++i) {
      float& r = scans[90]->scan->ranges[i];
      if (std::isfinite(r) && r > 0.1f && r < 30.0f) r = bad[n++ % 3], ++corrupted_ranges;
    }
    for (std::size_t i = 0, n = 0; n < 30 && i < scans[100]->scan->ranges.size(); ++i) {
      if (std::isfinite(scans[100]->scan->ranges[i]) && scans[100]->scan->ranges[i] < 30.0f) {
        scans[100]->scan->intensities[i] = bad[n++ % 3];
        ++corrupted_intensities;
      }
    }
  });
  ASSERT_EQ(corrupted_ranges, 30u);
  ASSERT_EQ(corrupted_intensities, 30u);
  const AssemblerCounters a = clean.counters().core, b = f.counters().core;
  EXPECT_EQ(b.scans_processed, a.scans_processed);
  EXPECT_EQ(b.beams_out_of_range, a.beams_out_of_range + 30u);
  EXPECT_EQ(b.beams_bad_intensity, 30u);
  EXPECT_EQ(b.points_assembled + 60u, a.points_assembled);
  expectOnScene(f, "non-finite ranges/intensities");
}

TEST(AssemblerPipeline, EmptyWrongSizedAndAbsurdlyTimedScansAreRejected) {
  Feed f;
  f.run(0.0, 2.0);
  f.run(2.0, 3.0, [](Events* e) {
    const std::vector<Event*> s = ofKind(e, Event::kScan);
    s[0]->scan->ranges.clear();
    s[0]->scan->intensities.clear();
    s[1]->scan->ranges.clear();  // intensities without ranges
    s[2]->scan->intensities.resize(1080);
    s[3]->scan->intensities.resize(1082);
    s[4]->scan->time_increment = -1e-5f;
    s[5]->scan->time_increment = 0.03f / 1080.0f;  // 30 ms > scan_time 25 ms
    s[6]->scan->time_increment = 0.1f / 1080.0f;   // 100 ms > scan.max_duration 50 ms ...
    s[6]->scan->scan_time = 0.2f;                  // ... even with a matching scan_time
    s[7]->scan->time_increment = 1.0f;             // an 18-minute scan
  });
  f.run(3.0, 6.2);
  const AssemblerCounters c = f.counters().core;
  EXPECT_EQ(c.scans_rejected_empty, 2u);
  EXPECT_EQ(c.scans_rejected_intensity_size, 2u);
  EXPECT_EQ(c.scans_rejected_time_increment, 4u);
  EXPECT_EQ(c.scans_processed + 8u, c.scans_received);
  expectOnScene(f, "empty / wrong-sized / absurd timing");
  EXPECT_GE(f.goodSweepsFrom(3.0), 2u);
}

TEST(AssemblerPipeline, DisorderedDuplicatedAndStrayScanStampsAreRejected) {
  Feed f;
  f.run(0.0, 2.0);
  f.run(2.0, 3.0, [](Events* e) {
    const std::vector<Event*> s = ofKind(e, Event::kScan);
    Event duplicate = *s[5];
    duplicate.deliver += 0.001;
    std::swap(s[10]->deliver, s[11]->deliver);  // 11 arrives first, 10 is then out of order
    s[11]->deliver -= 0.001;
    s[15]->scan->header.stamp += ros::Duration(2.0 * kHour);  // stray, two hours ahead
    Event stale = *s[20];
    stale.scan.reset(new sensor_msgs::LaserScan(*s[20]->scan));
    stale.scan->header.stamp -= ros::Duration(kHour);  // one scan from an hour ago
    stale.deliver += 0.001;
    e->push_back(duplicate);
    e->push_back(stale);
  });
  f.run(3.0, 6.2);
  const AssemblerPipeline::Counters p = f.counters();
  EXPECT_EQ(p.core.scans_rejected_stamp, 3u);  // duplicate, out of order, stale
  EXPECT_EQ(p.scans_rejected_future, 1u);
  EXPECT_EQ(p.restarts_scan_jump, 0u);  // one stale scan does not restart anything
  expectOnScene(f, "disordered scan stamps");
  EXPECT_GE(f.goodSweepsFrom(2.0), 3u);
}

// rosbag play --loop with /clock: the clock, scans, encoder and TF all jump back.
TEST(AssemblerPipeline, BagLoopWithSimTimeRestartsAndAssemblesTheSecondPass) {
  Feed f;
  f.run(0.0, 3.0);
  const std::size_t first_pass = f.sweeps.size();
  f.run(0.0, 4.2);
  const AssemblerPipeline::Counters p = f.counters();
  EXPECT_EQ(p.restarts_clock_jump, 1u);
  expectOnScene(f, "bag loop, sim time");
  const std::size_t good_second = f.sweeps.size() - first_pass;
  EXPECT_EQ(good_second, 4u);  // [0, 0.5), [0.5, 1.5), [1.5, 2.5), [2.5, 3.5) again
  EXPECT_EQ(f.goodSweepsFrom(0.4), 5u);
}

// The same loop without sim time: the stamps go back, the (wall) clock does not.
TEST(AssemblerPipeline, BagLoopWithoutSimTimeRestartsEveryStream) {
  Feed f;
  f.run(0.0, 3.0);
  const std::size_t first_pass = f.sweeps.size();
  f.clock_offset += 3.5;
  f.run(0.0, 4.2);
  const AssemblerPipeline::Counters p = f.counters();
  EXPECT_EQ(p.restarts_clock_jump, 0u);
  EXPECT_EQ(p.restarts_scan_jump, 1u);
  EXPECT_GE(p.tf_restarts, 1u);
  EXPECT_GE(p.core.encoder_restarts, 1u);
  expectOnScene(f, "bag loop, wall clock");
  EXPECT_EQ(f.sweeps.size() - first_pass, 4u);  // as in the first pass, from a partial [0, 0.5)
  EXPECT_EQ(f.goodSweepsFrom(0.4), 5u);
}

// Everything (stamps and clock) jumps two hours ahead: the sweep in progress is closed, not
// stitched across the jump, and the buffers do not keep the old data.
TEST(AssemblerPipeline, ForwardJumpOfEveryStreamClosesTheSweepAndGoesOn) {
  Feed f;
  f.run(0.0, 3.0);
  f.stamp_offset += 2.0 * kHour;
  f.clock_offset += 2.0 * kHour;
  f.run(3.0, 6.2);
  const AssemblerPipeline::Counters p = f.counters();
  EXPECT_EQ(p.core.sweeps_closed_by_gap, 1u);
  EXPECT_EQ(p.restarts_clock_jump + p.restarts_scan_jump, 0u);
  for (const Sweep& s : f.sweeps) EXPECT_LT(s.end_time - s.start_time, 1.1);
  expectOnScene(f, "forward jump");
  EXPECT_GE(f.goodSweepsFrom(3.0), 2u);
  EXPECT_LE(f.pipeline->sizes().encoder_samples, 600u);
  EXPECT_LE(f.pipeline->sizes().pose_samples, 2200u);
}

TEST(AssemblerPipeline, StrayEncoderAndTfStampsAreRejectedWithoutWedging) {
  Feed f;
  f.run(0.0, 2.0);
  f.run(2.0, 3.0, [](Events* e) {
    const std::vector<Event*> enc = ofKind(e, Event::kEncoder);
    const std::vector<Event*> tf = ofKind(e, Event::kTf);
    enc[10]->encoder.header.stamp += ros::Duration(2.0 * kHour);
    enc[50]->encoder.header.stamp -= ros::Duration(kHour);
    // tf2 would keep a transform two hours ahead and evict every normal one as too old.
    tf[20]->tf.transforms[0].header.stamp += ros::Duration(2.0 * kHour);
    tf[60]->tf.transforms[0].header.stamp -= ros::Duration(kHour);
  });
  f.run(3.0, 6.2);
  const AssemblerPipeline::Counters p = f.counters();
  EXPECT_EQ(p.encoder_rejected_future, 1u);
  EXPECT_EQ(p.core.encoder_samples_rejected, 1u);  // the stale one, out of order
  EXPECT_EQ(p.core.encoder_restarts, 0u);
  EXPECT_EQ(p.tf_rejected, 2u);
  EXPECT_EQ(p.tf_restarts, 0u);
  expectOnScene(f, "stray encoder/TF stamps");
  EXPECT_GE(f.goodSweepsFrom(2.0), 3u);
}

TEST(AssemblerPipeline, NonFiniteDisorderedAndDuplicatedEncoderSamplesAreRejected) {
  Feed f;
  f.run(0.0, 2.0);
  f.run(2.0, 3.0, [](Events* e) {
    const std::vector<Event*> enc = ofKind(e, Event::kEncoder);
    enc[10]->encoder.angle = kNaN;
    enc[14]->encoder.angle = kInf;
    enc[18]->encoder.angle = -kInf;
    Event duplicate = *enc[30];
    duplicate.deliver += 0.001;
    e->push_back(duplicate);
    std::swap(enc[40]->deliver, enc[41]->deliver);
    enc[41]->deliver -= 0.001;
  });
  f.run(3.0, 6.2);
  const AssemblerPipeline::Counters p = f.counters();
  EXPECT_EQ(p.core.encoder_samples_rejected, 5u);
  EXPECT_EQ(p.core.encoder_restarts, 0u);
  expectOnScene(f, "bad encoder samples");
  EXPECT_GE(f.goodSweepsFrom(2.0), 3u);
}

// The motor controller's clock resets (its stamps go back an hour for a second): the encoder
// buffer restarts, those beams are dropped, and assembly resumes with the right clock.
TEST(AssemblerPipeline, EncoderClockResetRestartsTheEncoderBuffer) {
  Feed f;
  f.run(0.0, 2.0);
  f.run(2.0, 3.0, [](Events* e) {
    for (Event* enc : ofKind(e, Event::kEncoder)) enc->encoder.header.stamp -= ros::Duration(kHour);
  });
  f.run(3.0, 6.2);
  const AssemblerPipeline::Counters p = f.counters();
  EXPECT_EQ(p.core.encoder_restarts, 1u);
  EXPECT_GT(p.core.beams_no_encoder, 30u * 1081u);
  expectOnScene(f, "encoder clock reset");
  EXPECT_GE(f.goodSweepsFrom(3.0), 2u);
}

TEST(AssemblerPipeline, NonFiniteAndDisorderedTfIsRejectedOrHarmless) {
  Feed f;
  f.run(0.0, 2.0);
  f.run(2.0, 3.0, [](Events* e) {
    const std::vector<Event*> tf = ofKind(e, Event::kTf);
    tf[10]->tf.transforms[0].transform.translation.x = kNaN;
    tf[14]->tf.transforms[0].transform.rotation.w = kNaN;
    tf[18]->tf.transforms[0].transform.translation.z = kInf;
    tf[22]->tf.transforms[0].transform.rotation = geometry_msgs::Quaternion();  // all zero
    tf[22]->tf.transforms[0].transform.rotation.w = 0.0;
    Event duplicate = *tf[30];
    duplicate.deliver += 0.001;
    e->push_back(duplicate);
    std::swap(tf[40]->deliver, tf[41]->deliver);
    tf[41]->deliver -= 0.001;
  });
  f.run(3.0, 6.2);
  const AssemblerPipeline::Counters p = f.counters();
  // NaN twice and Inf (screened by the pipeline: tf2 would store the Inf), the zero quaternion
  // and the duplicate (refused by tf2: TF_DENORMALIZED_QUATERNION, TF_REPEATED_DATA); the
  // swapped pair is sorted in.
  EXPECT_EQ(p.tf_rejected, 5u);
  EXPECT_EQ(p.tf_restarts, 0u);
  EXPECT_EQ(p.core.pose_samples_rejected, 0u);
  expectOnScene(f, "bad TF");
  EXPECT_GE(f.goodSweepsFrom(2.0), 3u);
}

// TF missing for one second. tf2 alone would interpolate across the hole for the scans still
// waiting when TF comes back (0.9 s of rocking: centimetres off the wall).
TEST(AssemblerPipeline, TfHoleDropsBeamsInsteadOfInterpolatingAcrossIt) {
  Feed f;
  f.run(0.0, 2.0);
  f.run(2.0, 3.0, [](Events* e) {
    e->erase(
        std::remove_if(e->begin(), e->end(), [](const Event& x) { return x.kind == Event::kTf; }),
        e->end());
  });
  f.run(3.0, 6.2);
  const AssemblerPipeline::Counters p = f.counters();
  EXPECT_GT(p.core.beams_no_pose, 35u * 1081u);
  EXPECT_GT(p.pose_samples_without_tf, 0u);
  expectOnScene(f, "TF hole");
  EXPECT_GE(f.goodSweepsFrom(3.0), 2u);
}

// TF 0.3 s late for a second (after the scans' ros.tf_wait): those beams have no pose; late TF
// must not be bridged either. TF 50 ms late throughout (within tf_wait) costs nothing.
TEST(AssemblerPipeline, LateTfIsDroppedBeyondTfWaitAndUsedWithinIt) {
  Feed late;
  late.run(0.0, 2.0);
  late.run(2.0, 3.0, [](Events* e) {
    for (Event* tf : ofKind(e, Event::kTf)) tf->deliver += 0.3;
  });
  late.run(3.0, 6.2);
  EXPECT_GT(late.counters().core.beams_no_pose, 30u * 1081u);
  expectOnScene(late, "TF 0.3 s late");
  EXPECT_GE(late.goodSweepsFrom(3.0), 2u);

  Feed clean, slow;
  clean.run(0.0, 4.2);
  slow.run(0.0, 4.2, [](Events* e) {
    for (Event* tf : ofKind(e, Event::kTf)) tf->deliver += 0.05;
  });
  clean.settle(4.5);
  slow.settle(4.5);
  EXPECT_EQ(slow.counters().core.scans_processed, clean.counters().core.scans_processed);
  EXPECT_EQ(slow.counters().core.beams_no_pose, clean.counters().core.beams_no_pose);
  EXPECT_EQ(slow.counters().core.points_assembled, clean.counters().core.points_assembled);
  expectOnScene(slow, "TF 50 ms late");
}

// The TF publisher's clock resets: two stale transforms in a row restart the TF buffer (tf2
// would otherwise refuse everything as older than its cache); beams are dropped meanwhile.
TEST(AssemblerPipeline, TfClockResetRestartsTheTfBuffer) {
  Feed f;
  f.run(0.0, 2.0);
  f.run(2.0, 3.0, [](Events* e) {
    for (Event* tf : ofKind(e, Event::kTf)) {
      tf->tf.transforms[0].header.stamp -= ros::Duration(kHour);
    }
  });
  f.run(3.0, 6.2);
  const AssemblerPipeline::Counters p = f.counters();
  EXPECT_EQ(p.tf_restarts, 1u);
  EXPECT_GT(p.core.beams_no_pose, 30u * 1081u);
  expectOnScene(f, "TF clock reset");
  EXPECT_GE(f.goodSweepsFrom(3.0), 2u);
}

TEST(AssemblerPipeline, ScansWaitForNothingWithoutTheMountAndAssembleOnceItArrives) {
  Feed f(false);
  f.run(0.0, 2.0);
  EXPECT_FALSE(f.pipeline->mountKnown());
  EXPECT_GT(f.counters().scans_dropped_no_mount, 70u);
  EXPECT_TRUE(f.sweeps.empty());
  f.sendMount(2.0);
  f.run(2.0, 5.2);
  EXPECT_TRUE(f.pipeline->mountKnown());
  expectOnScene(f, "mount TF late");
  EXPECT_GE(f.goodSweepsFrom(2.0), 2u);
}

// ---- Encoder stall (issue 9, item 2)

// The motor stops for 2 s mid-stroke and the encoder says so. Beams more than
// encoder.stall_timeout (0.5 s) into the stall are dropped and counted; the sweep in progress is
// closed (its points are right: the motor really stood still); a new one starts on resumption.
TEST(AssemblerPipeline, StalledMotorBeamsAreDroppedAndAssemblyResumes) {
  test::Motion motion = Feed::nodMotion();
  motion.hold_begin = 2.2;
  motion.hold_end = 4.2;
  Feed f(true, motion);
  f.run(0.0, 7.2);
  const AssemblerCounters c = f.counters().core;
  // Stalled from the first held encoder sample (motor time 2.204 = laser 2.2) + 0.5 s to 4.2 s.
  const std::uint64_t expected = beamsBetween(f.sim, 2.7, 4.2);
  std::printf("stalled beams %lu, expected %lu\n",
              static_cast<unsigned long>(c.beams_encoder_stalled),
              static_cast<unsigned long>(expected));
  EXPECT_NEAR(static_cast<double>(c.beams_encoder_stalled), static_cast<double>(expected), 1081.0);
  EXPECT_EQ(c.sweeps_closed_by_gap, 1u);
  for (const Sweep& s : f.sweeps) {
    for (const SweepPoint& p : s.points) {
      const double t = s.start_time + p.t_offset - kStampOffset;
      EXPECT_FALSE(t > 2.71 && t < 4.19) << "point at " << t << " s, inside the stall";
    }
  }
  expectOnScene(f, "motor stall");
  // After the resumption at 4.2 s the stroke reverses at 4.5 s and 5.5 s and 6.5 s.
  EXPECT_GE(f.goodSweepsFrom(4.4), 2u);
}

// The encoder stops publishing for 1.5 s while the motor and the scanner go on: those beams have
// no encoder angle (dropped, counted), none is interpolated across the silence.
TEST(AssemblerPipeline, SilentEncoderBeamsAreDroppedAndAssemblyResumes) {
  Feed f;
  f.run(0.0, 2.2);
  f.run(2.2, 3.7, [](Events* e) {
    e->erase(std::remove_if(e->begin(), e->end(),
                            [](const Event& x) { return x.kind == Event::kEncoder; }),
             e->end());
  });
  f.run(3.7, 6.7);
  const AssemblerCounters c = f.counters().core;
  // Encoder samples at laser times 2.19 s and then 3.70 s.
  const std::uint64_t expected = beamsBetween(f.sim, 2.19, 3.70);
  std::printf("beams without encoder %lu, expected %lu\n",
              static_cast<unsigned long>(c.beams_no_encoder), static_cast<unsigned long>(expected));
  EXPECT_NEAR(static_cast<double>(c.beams_no_encoder), static_cast<double>(expected), 1081.0);
  EXPECT_EQ(c.sweeps_closed_by_gap, 1u);
  for (const Sweep& s : f.sweeps) {
    for (const SweepPoint& p : s.points) {
      const double t = s.start_time + p.t_offset - kStampOffset;
      EXPECT_FALSE(t > 2.20 && t < 3.69) << "point at " << t << " s, encoder silent";
    }
  }
  expectOnScene(f, "encoder silent");
  EXPECT_GE(f.goodSweepsFrom(3.7), 2u);
}

// The encoder freezes at one reading for 1.5 s while the motor goes on (a stuck sensor). For
// encoder.stall_timeout it cannot be told from a stopped motor: those points are wrong, and that
// window is the bound. After it the beams are dropped as stalled, and the jump back to the true
// angle (faster than encoder.max_rate) is not interpolated either.
TEST(AssemblerPipeline, FrozenEncoderGivesWrongPointsOnlyWithinTheStallTimeout) {
  Feed f;
  f.run(0.0, 2.2);
  const double frozen = f.sim.encoderReading(2.2 + f.sim.calibration.encoder_time_offset);
  f.run(2.2, 3.7, [frozen](Events* e) {
    for (Event* enc : ofKind(e, Event::kEncoder)) enc->encoder.angle = frozen;
  });
  f.run(3.7, 6.7);
  const AssemblerCounters c = f.counters().core;
  const std::uint64_t expected = beamsBetween(f.sim, 2.7, 3.69);
  EXPECT_NEAR(static_cast<double>(c.beams_encoder_stalled), static_cast<double>(expected), 1081.0);
  EXPECT_GT(c.beams_encoder_too_fast, 200u);  // the 10 ms from the frozen to the true reading
  std::size_t after_timeout = 0;
  for (const Sweep& s : f.sweeps) {
    for (const SweepPoint& p : s.points) {
      const double t = s.start_time + p.t_offset - kStampOffset;
      after_timeout += (t > 2.71 && t < 3.70) ? 1 : 0;
    }
  }
  EXPECT_EQ(after_timeout, 0u);
  const SceneCheck all = f.check();
  const SceneCheck outside = f.check(2.2, 2.71);
  std::printf("frozen encoder: max wall error %.2e m with the stall window, %.2e m without\n",
              all.max_wall_error, outside.max_wall_error);
  EXPECT_GT(all.max_wall_error, kOnScene);  // the limitation is real (the bound is the window)
  EXPECT_EQ(outside.non_finite, 0u);
  EXPECT_LT(outside.max_wall_error, kOnScene);
  EXPECT_LT(outside.max_pole_error, kOnScene);
  EXPECT_GE(f.goodSweepsFrom(3.7), 2u);
}

// One encoder sample 0.3 rad off: the two intervals around it imply 30 rad/s, their beams are
// dropped (counted) instead of being placed along the spike.
TEST(AssemblerPipeline, EncoderSpikeIsNotInterpolated) {
  Feed f;
  f.run(0.0, 2.0);
  f.run(2.0, 3.0, [](Events* e) { ofKind(e, Event::kEncoder)[50]->encoder.angle += 0.3; });
  f.run(3.0, 6.2);
  const AssemblerCounters c = f.counters().core;
  EXPECT_GT(c.beams_encoder_too_fast, 400u);
  EXPECT_LT(c.beams_encoder_too_fast, 2u * 1081u);
  expectOnScene(f, "encoder spike");
  EXPECT_GE(f.goodSweepsFrom(2.0), 3u);
}

// ---- Bounded memory (issue 9, item 3): an hour of stamps with one stream missing.

struct HourFigures {
  AssemblerPipeline::BufferSizes max;
  AssemblerPipeline::Counters counters;
};

HourFigures feedAnHour(bool scans, bool encoder, bool tf, bool mount) {
  AssemblerConfig config = test::sceneCalibration();
  NodeOptions options;
  tf2::BufferCore buffer;
  AssemblerPipeline pipeline(config, options, &buffer);
  const double t0 = kStampOffset;
  if (mount) {
    tf2_msgs::TFMessage m;
    m.transforms.push_back(transform(t0, "base_link", "laser_mount", Eigen::Vector3d(1, 0, 0),
                                     Eigen::Quaterniond::Identity()));
    pipeline.addTf(m, true, t0);
  }
  // A small scan (21 beams ahead) keeps an hour fast; the buffering does not depend on its size.
  sensor_msgs::LaserScan proto;
  proto.angle_min = -0.1f;
  proto.angle_increment = 0.01f;
  proto.angle_max = 0.1f;
  proto.time_increment = 1e-4f;
  proto.scan_time = 0.025f;
  proto.range_min = 0.1f;
  proto.range_max = 30.0f;
  proto.ranges.assign(21, 10.0f);
  HourFigures h;
  long next_scan = 0;
  for (long k = 0; k < static_cast<long>(kHour * 100.0); ++k) {
    const double t = t0 + k * 0.01;
    if (tf) {
      tf2_msgs::TFMessage m;
      m.transforms.push_back(transform(t, "map", "base_link", Eigen::Vector3d(0.001 * k, 0, 0),
                                       Eigen::Quaterniond::Identity()));
      pipeline.addTf(m, false, t);
    }
    if (encoder) {
      asv_msgs::EncoderAngle e;
      e.header.stamp = ros::Time(t);
      e.angle = 0.3 * std::sin(0.5 * M_PI * k * 0.01);
      pipeline.addEncoder(e, t);
    }
    // 40 Hz scans, each delivered 20 ms after its stamp.
    for (; scans && t0 + next_scan * 0.025 + 0.02 <= t + 1e-9; ++next_scan) {
      sensor_msgs::LaserScanPtr s(new sensor_msgs::LaserScan(proto));
      s->header.stamp = ros::Time(t0 + next_scan * 0.025);
      pipeline.addScan(s, t);
    }
    pipeline.process(t);
    if (k % 100 == 0) {
      const AssemblerPipeline::BufferSizes b = pipeline.sizes();
      h.max.pending_scans = std::max(h.max.pending_scans, b.pending_scans);
      h.max.encoder_samples = std::max(h.max.encoder_samples, b.encoder_samples);
      h.max.pose_samples = std::max(h.max.pose_samples, b.pose_samples);
      h.max.base_tf_stamps = std::max(h.max.base_tf_stamps, b.base_tf_stamps);
      h.max.sweep_points = std::max(h.max.sweep_points, b.sweep_points);
    }
  }
  h.counters = pipeline.counters();
  std::printf(
      "hour (scans %d, encoder %d, tf %d, mount %d): max pending %zu, encoder %zu, pose %zu, TF "
      "stamps %zu, sweep points %zu; %lu scans assembled, %lu points\n",
      scans, encoder, tf, mount, h.max.pending_scans, h.max.encoder_samples, h.max.pose_samples,
      h.max.base_tf_stamps, h.max.sweep_points,
      static_cast<unsigned long>(h.counters.core.scans_processed),
      static_cast<unsigned long>(h.counters.core.points_assembled));
  return h;
}

// ros.buffer_duration 5 s behind the newest stamp: 100 Hz encoder -> about 500 samples, TF
// sampled every 2.5 ms -> about 2000 pose samples, 100 Hz TF -> about 500 stamps; scans wait
// ros.tf_wait (0.1 s) -> a handful.
constexpr std::size_t kMaxEncoder = 600, kMaxPose = 2200, kMaxTfStamps = 600, kMaxPending = 10;

TEST(AssemblerPipelineMemory, AnHourWithoutTfStaysBounded) {
  const HourFigures h = feedAnHour(true, true, false, true);
  EXPECT_LE(h.max.pending_scans, kMaxPending);
  EXPECT_LE(h.max.encoder_samples, kMaxEncoder);
  EXPECT_EQ(h.max.pose_samples, 0u);
  EXPECT_EQ(h.counters.core.points_assembled, 0u);
  // No beam without pose is assembled (the first scans also lack the encoder).
  EXPECT_EQ(h.counters.core.beams_no_pose + h.counters.core.beams_no_encoder,
            h.counters.core.beams_total);
  EXPECT_GT(h.counters.core.scans_processed, 143000u);
}

TEST(AssemblerPipelineMemory, AnHourWithoutEncoderStaysBounded) {
  const HourFigures h = feedAnHour(true, false, true, true);
  EXPECT_LE(h.max.pending_scans, kMaxPending);
  EXPECT_EQ(h.max.encoder_samples, 0u);
  EXPECT_LE(h.max.pose_samples, kMaxPose);
  EXPECT_LE(h.max.base_tf_stamps, kMaxTfStamps);
  EXPECT_EQ(h.counters.core.beams_no_encoder, h.counters.core.beams_total);
}

TEST(AssemblerPipelineMemory, AnHourWithoutMountOrScansStaysBounded) {
  const HourFigures no_mount = feedAnHour(true, true, true, false);
  EXPECT_LE(no_mount.max.pending_scans, kMaxPending);
  EXPECT_LE(no_mount.max.encoder_samples, kMaxEncoder);
  EXPECT_LE(no_mount.max.base_tf_stamps, kMaxTfStamps);
  EXPECT_GT(no_mount.counters.scans_dropped_no_mount, 143000u);
  const HourFigures no_scans = feedAnHour(false, true, true, true);
  EXPECT_LE(no_scans.max.encoder_samples, kMaxEncoder);
  EXPECT_LE(no_scans.max.base_tf_stamps, kMaxTfStamps);
}

// ---- /diagnostics content

TEST(AssemblerPipelineDiagnostics, CountersAreReportedAndGrowthWarns) {
  AssemblerPipeline::Counters before, after;
  after.core.scans_processed = 40;
  after.core.sweeps_emitted = 1;
  AssemblerPipeline::BufferSizes sizes;
  sizes.encoder_samples = 17;
  diagnostic_msgs::DiagnosticStatus ok = diagnosticStatus("la", after, before, sizes, true);
  EXPECT_EQ(ok.level, diagnostic_msgs::DiagnosticStatus::OK);
  after.core.scans_rejected_angles = 2;
  after.tf_rejected = 3;
  const diagnostic_msgs::DiagnosticStatus warn = diagnosticStatus("la", after, before, sizes, true);
  EXPECT_EQ(warn.level, diagnostic_msgs::DiagnosticStatus::WARN);
  const auto value = [&warn](const std::string& key) {
    for (const diagnostic_msgs::KeyValue& kv : warn.values) {
      if (kv.key == key) return kv.value;
    }
    return std::string("missing");
  };
  EXPECT_EQ(value("scans_rejected_angles"), "2");
  EXPECT_EQ(value("tf_rejected"), "3");
  EXPECT_EQ(value("scans_processed"), "40");
  EXPECT_EQ(value("encoder_samples_buffered"), "17");
  EXPECT_EQ(value("restarts_clock_jump"), "0");
  // Same counters again: nothing new, back to OK.
  EXPECT_EQ(diagnosticStatus("la", after, after, sizes, true).level,
            diagnostic_msgs::DiagnosticStatus::OK);
}

}  // namespace
}  // namespace asv_laser_assembler
