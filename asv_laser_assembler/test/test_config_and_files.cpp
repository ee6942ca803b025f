// Configuration through asv_common::StrictConfig, and the file formats written by the tools.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "asv_common/strict_config.h"
#include "asv_laser_assembler/assembler_config.h"
#include "asv_laser_assembler/file_io.h"

namespace asv_laser_assembler {
namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const std::string kShippedConfig = std::string(ASV_PACKAGE_DIR) + "/config/assembler.yaml";

TEST(Config, ShippedFileLoadsCompletelyWithDocumentedDefaults) {
  asv_common::StrictConfig cfg = asv_common::StrictConfig::fromFile(kShippedConfig);
  const AssemblerConfig c = readAssemblerConfig(&cfg);
  const NodeOptions o = readNodeOptions(&cfg);
  EXPECT_NO_THROW(cfg.finish());
  EXPECT_EQ(c.validate(), "");
  EXPECT_TRUE(c.nod_axis_in_mount.isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(c.base_to_mount.translation().isApprox(Eigen::Vector3d(1.3, 0.0, 0.45)));
  EXPECT_EQ(c.sweep_mode, SweepMode::kHalf);
  EXPECT_EQ(o.fixed_frame, "map");
  EXPECT_EQ(o.base_frame, "base_link");
  EXPECT_EQ(o.mount_frame, "laser_mount");
  EXPECT_DOUBLE_EQ(o.tf_sample_period, 0.0025);
}

TEST(Config, UnknownMissingAndAbsurdKeysAreNamed) {
  std::string text = readText(kShippedConfig);
  text.replace(text.find("encoder_zero:"), 13, "encoder_zer0:");      // typo: missing + unknown
  text.replace(text.find("max_gap: 0.05   #"), 13, "max_gap: -3.0");  // pose.max_gap absurd
  asv_common::StrictConfig cfg = asv_common::StrictConfig::fromString(text, "edited.yaml");
  readAssemblerConfig(&cfg);
  readNodeOptions(&cfg);
  try {
    cfg.finish();
    FAIL() << "finish() accepted a broken configuration";
  } catch (const asv_common::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("calibration.encoder_zero"), std::string::npos) << what;
    EXPECT_NE(what.find("calibration.encoder_zer0"), std::string::npos) << what;
    EXPECT_NE(what.find("pose.max_gap"), std::string::npos) << what;
  }
}

TEST(Config, RpyIsZyx) {
  // R = Rz(90 deg) Ry(90 deg): body x -> Ry -> -z -> Rz -> -z; body y -> y -> Rz -> -x.
  const Eigen::Matrix3d r = rotationFromRpy(0.0, M_PI / 2, M_PI / 2);
  EXPECT_TRUE((r * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_TRUE((r * Eigen::Vector3d::UnitY()).isApprox(-Eigen::Vector3d::UnitX(), 1e-12));
  const Eigen::Matrix3d roll = rotationFromRpy(0.3, 0.0, 0.0);
  EXPECT_NEAR((roll * Eigen::Vector3d::UnitY()).z(), std::sin(0.3), 1e-12);
}

std::string tempPath(const std::string& name) {
  return "/tmp/asv_laser_assembler_test_" + std::to_string(::getpid()) + "_" + name;
}

TEST(Files, PcdRoundTripAndAtomicWrite) {
  Sweep sweep;
  sweep.start_time = 1234.5;
  for (int i = 0; i < 50; ++i) {
    sweep.points.push_back(
        SweepPoint{i * 0.1f, -i * 0.2f, 3.0f, 100.0f + i, i * 0.01f, 1.0f, 2.0f, 3.0f});
  }
  const std::string path = tempPath("sweep.pcd");
  writeSweepPcd(path, sweep);
  EXPECT_NE(::access((path + ".tmp." + std::to_string(::getpid())).c_str(), F_OK), 0);
  const Sweep back = readSweepPcd(path);
  ASSERT_EQ(back.points.size(), sweep.points.size());
  for (std::size_t i = 0; i < back.points.size(); ++i) {
    EXPECT_EQ(back.points[i].x, sweep.points[i].x);
    EXPECT_EQ(back.points[i].intensity, sweep.points[i].intensity);
    EXPECT_EQ(back.points[i].t_offset, sweep.points[i].t_offset);
    EXPECT_EQ(back.points[i].origin_z, sweep.points[i].origin_z);
  }
  const std::string text = readText(path);
  EXPECT_NE(text.find("FIELDS x y z intensity t_offset origin_x origin_y origin_z"),
            std::string::npos);
  EXPECT_NE(text.find("POINTS 50\n"), std::string::npos);
  std::remove(path.c_str());

  const std::string ply = tempPath("sweep.ply");
  writeSweepPly(ply, sweep);
  const std::string ply_text = readText(ply);
  EXPECT_EQ(ply_text.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
  const std::size_t body = ply_text.find("end_header\n") + 11;
  EXPECT_EQ(ply_text.size() - body, 50 * sizeof(SweepPoint));
  std::remove(ply.c_str());

  // A corrupt (truncated) PCD is reported, not read as garbage.
  const std::string truncated = tempPath("bad.pcd");
  writeFileAtomically(truncated, text.substr(0, text.size() - 7));
  EXPECT_THROW(readSweepPcd(truncated), FileError);
  std::remove(truncated.c_str());
  EXPECT_THROW(writeFileAtomically("/nonexistent_dir/x.pcd", "x"), FileError);
}

TEST(Files, TumTrajectoryParsedAndErrorsNameTheLine) {
  const std::string path = tempPath("traj.tum");
  writeFileAtomically(
      path, "# t x y z qx qy qz qw\n1.0 1 2 3 0 0 0 1\n1.5 2 3 4 0 0 0.7071068 0.7071068\n");
  const Trajectory t = readTumTrajectory(path);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t[1].time, 1.5);
  EXPECT_TRUE(t[1].position.isApprox(Eigen::Vector3d(2, 3, 4)));
  EXPECT_NEAR(t[1].orientation.toRotationMatrix()(1, 0), 1.0, 1e-6);  // yaw 90 deg
  for (const char* bad : {"1.0 1 2 3 0 0 0 1\n0.5 1 2 3 0 0 0 1\n", "1.0 1 2 3 0 0 0\n",
                          "1.0 1 2 nan 0 0 0 1\n", "1.0 1 2 3 0 0 0 3\n", "# nothing\n"}) {
    writeFileAtomically(path, bad);
    EXPECT_THROW(readTumTrajectory(path), FileError) << bad;
  }
  writeFileAtomically(path, "1.0 1 2 3 0 0 0 1\nbroken line\n");
  try {
    readTumTrajectory(path);
    FAIL();
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find(":2:"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace asv_laser_assembler
