// Headless path: a bag written from the analytic scene (scan, encoder, odometry, TF) is assembled
// by assembleBag (the code behind assemble_bag and pole_experiment) with each pose source, and
// the two commands are run end to end.
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <asv_msgs/EncoderAngle.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include "../src/ros/bag_input.h"
#include "analytic_scene.h"
#include "asv_laser_assembler/file_io.h"
#include "asv_laser_assembler/geometry_fit.h"
#include "asv_laser_assembler/pole_analysis.h"

namespace asv_laser_assembler {
namespace {

constexpr double kDeg = M_PI / 180.0;
const std::string kDir = "/tmp/asv_laser_assembler_bag_test_" + std::to_string(::getpid());

geometry_msgs::Transform toMsg(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  geometry_msgs::Transform t;
  t.translation.x = p.x();
  t.translation.y = p.y();
  t.translation.z = p.z();
  t.rotation.w = q.w();
  t.rotation.x = q.x();
  t.rotation.y = q.y();
  t.rotation.z = q.z();
  return t;
}

test::Simulator makeSimulator() {
  test::Simulator sim;
  sim.range_noise = 0.01;
  sim.motion.nod_period = 2.0;  // reversals at 0.5, 1.5, 2.5 s
  return sim;
}

// The simulator's clock starts at t0 (a realistic epoch: ROS time 0 is invalid for rosbag).
constexpr double kT0 = 1000.0;

void writeBag(const std::string& path, double duration, bool with_mount_tf) {
  test::Simulator sim = makeSimulator();
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  if (with_mount_tf) {
    tf2_msgs::TFMessage tf_static;
    geometry_msgs::TransformStamped mount;
    mount.header.stamp = ros::Time(kT0);
    mount.header.frame_id = "base_link";
    mount.child_frame_id = "laser_mount";
    mount.transform = toMsg(sim.calibration.base_to_mount.translation(),
                            Eigen::Quaterniond(sim.calibration.base_to_mount.linear()));
    tf_static.transforms.push_back(mount);
    bag.write("/tf_static", ros::Time(kT0), tf_static);
  }
  for (int k = 0; k * 0.01 <= duration + 0.2; ++k) {
    const double t = -0.1 + k * 0.01;
    const ros::Time stamp(kT0 + t);
    asv_msgs::EncoderAngle enc;
    const double te = t + sim.calibration.encoder_time_offset;
    enc.header.stamp = ros::Time(kT0 + te);
    enc.header.frame_id = "laser_mount";
    enc.angle = sim.encoderReading(te);
    bag.write("/laser/encoder", enc.header.stamp, enc);
    nav_msgs::Odometry odom;
    odom.header.stamp = stamp;
    odom.header.frame_id = "map";
    odom.child_frame_id = "base_link";
    const Eigen::Vector3d p = sim.motion.position(t);
    const Eigen::Quaterniond q = sim.motion.attitude(t);
    odom.pose.pose.position.x = p.x();
    odom.pose.pose.position.y = p.y();
    odom.pose.pose.position.z = p.z();
    odom.pose.pose.orientation.w = q.w();
    odom.pose.pose.orientation.x = q.x();
    odom.pose.pose.orientation.y = q.y();
    odom.pose.pose.orientation.z = q.z();
    bag.write("/ground_truth/odometry", stamp, odom);
    tf2_msgs::TFMessage tf;
    geometry_msgs::TransformStamped body;
    body.header = odom.header;
    body.child_frame_id = "base_link";
    body.transform = toMsg(p, q);
    tf.transforms.push_back(body);
    bag.write("/tf", stamp, tf);
  }
  for (double t = 0.0; t < duration; t += sim.scan_period) {
    const test::SimulatedScan s = sim.scan(t);
    sensor_msgs::LaserScan scan;
    scan.header.stamp = ros::Time(kT0 + t);
    scan.header.frame_id = "laser";
    scan.angle_min = sim.angle_min;
    scan.angle_increment = sim.angle_increment;
    scan.angle_max = sim.angle_min + (sim.num_beams - 1) * sim.angle_increment;
    scan.time_increment = sim.time_increment;
    scan.scan_time = sim.scan_period;
    scan.range_min = 0.02;
    scan.range_max = 60.0;
    scan.ranges = s.ranges;
    scan.intensities = s.intensities;
    bag.write("/laser/scan", scan.header.stamp, scan);
  }
}

class BagTools : public ::testing::Test {
 protected:
  static void SetUpTestCase() {
    ::mkdir(kDir.c_str(), 0755);
    ros::Time::init();
    writeBag(kDir + "/scene.bag", 3.0, true);
    writeBag(kDir + "/no_mount.bag", 0.5, false);
  }
  static void TearDownTestCase() {
    const int rc = std::system(("rm -rf '" + kDir + "'").c_str());
    (void)rc;
  }
  BagAssemblyOptions options(const std::string& pose) const {
    BagAssemblyOptions o;
    o.bag_path = kDir + "/scene.bag";
    o.pose_source = PoseSource::parse(pose);
    o.config = test::sceneCalibration();
    o.config.base_to_mount.setIdentity();  // must come from the bag's /tf_static
    o.node_options.mount_from_tf = true;
    return o;
  }
};

struct Figures {
  std::size_t sweeps = 0;
  double worst_wall_rms = 0.0, worst_pole_inclination = 0.0;
};

Figures assembleAndMeasure(const BagAssemblyOptions& options,
                           AssemblerCounters* counters = nullptr) {
  Figures f;
  std::vector<Sweep> sweeps;
  const AssemblerCounters c = assembleBag(options, [&](const Sweep& s) { sweeps.push_back(s); });
  if (counters != nullptr) *counters = c;
  f.sweeps = sweeps.size();
  PoleExtraction extraction;
  extraction.min_intensity = 2500.0f;
  for (std::size_t k = 1; k + 1 < sweeps.size(); ++k) {  // complete strokes
    Points3d wall;
    for (const SweepPoint& p : sweeps[k].points) {
      if (p.intensity == 1000.0f) wall.emplace_back(p.x, p.y, p.z);
    }
    f.worst_wall_rms = std::max(f.worst_wall_rms, fitPlane(wall).rms_distance);
    f.worst_pole_inclination =
        std::max(f.worst_pole_inclination, analysePole(sweeps[k], extraction).inclination);
  }
  return f;
}

TEST_F(BagTools, EveryPoseSourceAssemblesTheSceneAndTheBaselineDistorts) {
  AssemblerCounters c;
  const Figures odom = assembleAndMeasure(options("odom:/ground_truth/odometry"), &c);
  const Figures tf = assembleAndMeasure(options("tf"));
  const Figures flat = assembleAndMeasure(options("odom:/ground_truth/odometry:flat"));
  std::printf(
      "bag (odometry): %zu sweeps, worst wall RMS %.4f m, worst pole inclination %.3f deg\n",
      odom.sweeps, odom.worst_wall_rms, odom.worst_pole_inclination / kDeg);
  std::printf(
      "bag (/tf every 2.5 ms): %zu sweeps, worst wall RMS %.4f m, worst pole inclination %.3f "
      "deg\n",
      tf.sweeps, tf.worst_wall_rms, tf.worst_pole_inclination / kDeg);
  std::printf(
      "bag (odometry, roll/pitch ignored): worst wall RMS %.4f m, worst pole inclination %.3f "
      "deg\n",
      flat.worst_wall_rms, flat.worst_pole_inclination / kDeg);
  EXPECT_EQ(odom.sweeps, 4u);
  EXPECT_EQ(tf.sweeps, 4u);
  EXPECT_EQ(c.scans_processed, c.scans_received);
  EXPECT_EQ(c.beams_no_pose, 0u);
  EXPECT_EQ(c.beams_no_encoder, 0u);
  // Range noise 1 cm along the beam: below 1 cm across the wall, and no distortion on top.
  EXPECT_LT(odom.worst_wall_rms, 0.0095);
  EXPECT_LT(tf.worst_wall_rms, 0.0095);
  EXPECT_LT(odom.worst_pole_inclination, 0.3 * kDeg);
  EXPECT_LT(tf.worst_pole_inclination, 0.3 * kDeg);
  EXPECT_GT(flat.worst_wall_rms, 2.0 * odom.worst_wall_rms);
  EXPECT_GT(flat.worst_pole_inclination, 0.5 * kDeg);
}

TEST_F(BagTools, ProblemsAreNamed) {
  BagAssemblyOptions o = options("odom:/nonexistent/odometry");
  EXPECT_THROW(assembleAndMeasure(o), BagInputError);
  o = options("odom:/laser/scan");  // wrong type
  EXPECT_THROW(assembleAndMeasure(o), BagInputError);
  o = options("odom:/ground_truth/odometry");
  o.node_options.fixed_frame = "utm";
  try {
    assembleAndMeasure(o);
    FAIL();
  } catch (const BagInputError& e) {
    EXPECT_NE(std::string(e.what()).find("utm"), std::string::npos) << e.what();
  }
  o = options("odom:/ground_truth/odometry");
  o.bag_path = kDir + "/no_mount.bag";
  EXPECT_THROW(assembleAndMeasure(o), BagInputError);
  o.node_options.mount_from_tf = false;
  o.config.base_to_mount = test::sceneCalibration().base_to_mount;
  EXPECT_NO_THROW(assembleAndMeasure(o));
  o.bag_path = kDir + "/missing.bag";
  EXPECT_THROW(assembleAndMeasure(o), BagInputError);
  EXPECT_THROW(PoseSource::parse("gps"), BagInputError);
  EXPECT_TRUE(PoseSource::parse("tum:/x.tum:flat").ignore_roll_pitch);
  // Odometry from a second bag (an estimator run over the scan bag).
  const PoseSource second = PoseSource::parse("odom:/mbcf/odometry@/data/est.bag:flat");
  EXPECT_EQ(second.location, "/mbcf/odometry");
  EXPECT_EQ(second.odometry_bag, "/data/est.bag");
  EXPECT_TRUE(second.ignore_roll_pitch);
  EXPECT_TRUE(PoseSource::parse("odom:/mbcf/odometry").odometry_bag.empty());
  EXPECT_THROW(PoseSource::parse("odom:@/data/est.bag"), BagInputError);
  EXPECT_THROW(PoseSource::parse("odom:/mbcf/odometry@"), BagInputError);
  o.bag_path = kDir + "/scene.bag";
  o.pose_source = PoseSource::parse("odom:/ground_truth/odometry@" + kDir + "/missing.bag");
  EXPECT_THROW(assembleAndMeasure(o), BagInputError);
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST_F(BagTools, CommandsWritePcdFilesAndThePoleReport) {
  // sceneCalibration() as a strict config file (mount from the bag's /tf_static).
  const std::string config = std::string(ASV_PACKAGE_DIR) + "/test/scene_calibration.yaml";
  const std::string pcd_dir = kDir + "/pcd";
  ::mkdir(pcd_dir.c_str(), 0755);
  const std::string assemble = std::string(ASSEMBLE_BAG_EXE) + " --bag " + kDir +
                               "/scene.bag --config " + config +
                               " --pose odom:/ground_truth/odometry --pcd-dir " + pcd_dir;
  ASSERT_EQ(std::system(assemble.c_str()), 0) << assemble;
  std::size_t total = 0;
  for (int k = 0; k < 4; ++k) {
    char name[64];
    std::snprintf(name, sizeof(name), "/sweep_%05d.pcd", k);
    const Sweep s = readSweepPcd(pcd_dir + name);
    EXPECT_GT(s.points.size(), 1000u);
    total += s.points.size();
  }
  struct stat st;
  EXPECT_NE(::stat((pcd_dir + "/sweep_00004.pcd").c_str(), &st), 0);  // exactly 4 sweeps
  EXPECT_GT(total, 20000u);

  // Output bag: one PointCloud2 per sweep on /laser/sweep, written atomically.
  const std::string out_bag = kDir + "/sweeps.bag";
  const std::string to_bag = std::string(ASSEMBLE_BAG_EXE) + " --bag " + kDir +
                             "/scene.bag --config " + config + " --pose tf --out-bag " + out_bag;
  ASSERT_EQ(std::system(to_bag.c_str()), 0) << to_bag;
  {
    rosbag::Bag bag(out_bag, rosbag::bagmode::Read);
    rosbag::View view(bag, rosbag::TopicQuery("/laser/sweep"));
    std::size_t points = 0;
    for (const rosbag::MessageInstance& m : view) {
      const sensor_msgs::PointCloud2ConstPtr cloud = m.instantiate<sensor_msgs::PointCloud2>();
      ASSERT_TRUE(cloud);
      EXPECT_EQ(cloud->header.frame_id, "map");
      EXPECT_EQ(cloud->fields.size(), 8u);
      points += cloud->width;
    }
    EXPECT_EQ(view.size(), 4u);
    EXPECT_EQ(points, total);  // the same assembly as the PCD files (TF sampled vs odometry)
  }

  // A TUM trajectory of the truth as a further pose source.
  std::ostringstream tum;
  tum.precision(12);
  const test::Simulator sim = makeSimulator();
  for (int k = 0; k <= 340; ++k) {
    const double t = -0.1 + 0.01 * k;
    const Eigen::Vector3d p = sim.motion.position(t);
    const Eigen::Quaterniond q = sim.motion.attitude(t);
    tum << kT0 + t << " " << p.x() << " " << p.y() << " " << p.z() << " " << q.x() << " " << q.y()
        << " " << q.z() << " " << q.w() << "\n";
  }
  writeFileAtomically(kDir + "/truth.tum", tum.str());

  const std::string out = kDir + "/pole";
  ::mkdir(out.c_str(), 0755);
  const std::string pole =
      std::string(POLE_EXPERIMENT_EXE) + " --bag " + kDir + "/scene.bag --config " + config +
      " --min-intensity 2500 --source truth=odom:/ground_truth/odometry"
      " --source tf=tf --source tum=tum:" +
      kDir + "/truth.tum --source baseline_2d=odom:/ground_truth/odometry:flat --out-dir " + out +
      " --plot";
  ASSERT_EQ(std::system(pole.c_str()), 0) << pole;
  // Summary: the paper's comparison, with a known answer (truth and TF vertical, baseline not).
  std::istringstream summary(readText(out + "/pole_summary.csv"));
  std::string line;
  std::getline(summary, line);
  EXPECT_EQ(line, "source,metric,count,min,q1,median,q3,max,mean");
  std::map<std::string, double> median_inclination;
  while (std::getline(summary, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) f.push_back(cell);
    ASSERT_EQ(f.size(), 9u) << line;
    EXPECT_EQ(f[2], "4") << line;
    if (f[1] == "inclination_deg") median_inclination[f[0]] = std::stod(f[5]);
  }
  ASSERT_EQ(median_inclination.size(), 4u);
  EXPECT_LT(median_inclination["truth"], 0.3);
  EXPECT_LT(median_inclination["tf"], 0.3);
  EXPECT_LT(median_inclination["tum"], 0.3);
  EXPECT_GT(median_inclination["baseline_2d"], 0.5);
  const std::string png = readText(out + "/pole_boxplots.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_EQ(readText(out + "/pole_sweeps.csv")
                .rfind("source,sweep,start_time_s,num_points,valid,rms_m,inclination_deg\n", 0),
            0u);
}

}  // namespace
}  // namespace asv_laser_assembler
