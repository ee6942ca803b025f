// Configuration, anchor sidecar files, registration CSV and bad session input: clear errors,
// counted rejections, never a crash or a silent wrong answer.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "asv_common/strict_config.h"
#include "asv_map_anchoring/anchor_file.h"
#include "asv_map_anchoring/anchor_smoother.h"
#include "asv_map_anchoring/session_io.h"
#include "synthetic_session.h"

namespace am = asv_map_anchoring;

namespace {

std::string shippedConfigText() {
  std::ifstream in(ASV_MAP_ANCHORING_CONFIG_DIR "/anchor_smoother.yaml");
  std::stringstream b;
  b << in.rdbuf();
  return b.str();
}

std::string configError(const std::string& text) {
  try {
    asv_common::StrictConfig c = asv_common::StrictConfig::fromString(text, "test.yaml");
    am::readSmootherParams(&c);
    c.finish();
  } catch (const asv_common::ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

am::AnchorRecord sampleRecord() {
  am::AnchorRecord r;
  r.map_file = "map.pcd";
  r.frame_id = "map";
  r.datum = "ENU 47.32023 8.553017 406.0";
  r.anchor_m = Eigen::Vector3d(0.812, -1.234567890123, 0.3);
  r.covariance_m2 << 0.25, 0.01, 0.0, 0.01, 0.30, 0.02, 0.0, 0.02, 1.1;
  r.sessions = {"oct2025", "apr2026"};
  return r;
}

std::string anchorError(const std::string& text) {
  try {
    am::parseAnchorYaml(text, "anchor.yaml");
  } catch (const am::AnchorFileError& e) {
    return e.what();
  }
  return "";
}

std::string tempPath(const std::string& name) {
  return "/tmp/asv_map_anchoring_test_" + std::to_string(::getpid()) + "_" + name;
}

}  // namespace

TEST(Params, ShippedConfigLoadsAndValidates) {
  EXPECT_EQ(configError(shippedConfigText()), "");
  asv_common::StrictConfig c = asv_common::StrictConfig::fromString(shippedConfigText(), "x");
  const am::SmootherParams p = am::readSmootherParams(&c);
  EXPECT_NO_THROW(am::validate(p));
  EXPECT_DOUBLE_EQ(p.offset_time_constant_s, 300.0);
  EXPECT_DOUBLE_EQ(p.grid_step_s, 1.0);
}

TEST(Params, AbsurdValuesAreNamed) {
  const std::string base = shippedConfigText();
  EXPECT_NE(configError(replaced(base, "time_constant_s: 300.0", "time_constant_s: -5"))
                .find("smoother.gps_offset.time_constant_s"),
            std::string::npos);
  EXPECT_NE(configError(replaced(base, "grid_step_s: 1.0", "grid_step_s: 0"))
                .find("smoother.grid_step_s"),
            std::string::npos);
  EXPECT_NE(
      configError(replaced(base, "white_horizontal_std_m: 0.5", "white_horizontal_std_m: .nan"))
          .find("smoother.gps_fix.white_horizontal_std_m"),
      std::string::npos);
  // Grid step not small against tau.
  EXPECT_NE(
      configError(replaced(base, "time_constant_s: 300.0", "time_constant_s: 5.0")).find("tenth"),
      std::string::npos);
  // Unknown and missing keys.
  EXPECT_NE(configError(replaced(base, "max_iterations: 50", "max_iterations: 50\n    typo_key: 1"))
                .find("typo_key"),
            std::string::npos);
  EXPECT_NE(configError(replaced(base, "    min_std_m: 0.05", "")).find("min_std_m"),
            std::string::npos);
  // Programmatic parameter sets are checked too.
  asv_common::StrictConfig c = asv_common::StrictConfig::fromString(base, "x");
  am::SmootherParams p = am::readSmootherParams(&c);
  p.odometry_horizontal_std_per_step_m = std::numeric_limits<double>::quiet_NaN();
  try {
    am::validate(p);
    FAIL() << "NaN accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("odometry_horizontal_std_per_step_m"), std::string::npos);
  }
}

TEST(AnchorFile, RoundTripIsExactAndAtomic) {
  const std::string path = tempPath("rt.anchor.yaml");
  EXPECT_EQ(am::anchorSidecarPath("/maps/lake/map.pcd"), "/maps/lake/map.pcd.anchor.yaml");
  am::writeAnchorFile(path, sampleRecord());
  const am::AnchorRecord back = am::readAnchorFile(path, "map", "ENU 47.32023 8.553017 406.0");
  EXPECT_EQ(back.anchor_m, sampleRecord().anchor_m);  // 17 digits: bit-exact
  EXPECT_EQ(back.covariance_m2, sampleRecord().covariance_m2);
  EXPECT_EQ(back.sessions, sampleRecord().sessions);
  EXPECT_EQ(back.map_file, "map.pcd");
  std::ifstream tmp(path + ".tmp." + std::to_string(::getpid()));
  EXPECT_FALSE(tmp.good()) << "temporary file left behind";
  // Mismatched frame or datum.
  EXPECT_THROW(am::readAnchorFile(path, "utm", "ENU 47.32023 8.553017 406.0"), am::AnchorFileError);
  try {
    am::readAnchorFile(path, "map", "LV95");
    FAIL();
  } catch (const am::AnchorFileError& e) {
    EXPECT_NE(std::string(e.what()).find("datum"), std::string::npos);
  }
  std::remove(path.c_str());
  EXPECT_THROW(am::readAnchorFile(path, "map", "x"), am::AnchorFileError);  // missing file
}

TEST(AnchorFile, CorruptFilesAreRefusedWithAReason) {
  const std::string good = am::toAnchorYaml(sampleRecord());
  EXPECT_EQ(anchorError(good), "");
  // Truncated anywhere: no checksum line or a broken one.
  EXPECT_NE(anchorError(good.substr(0, good.size() / 2)).find("truncated"), std::string::npos);
  EXPECT_NE(anchorError(good.substr(0, good.size() - 5)), "");
  // One changed digit.
  EXPECT_NE(anchorError(replaced(good, "0.812", "0.813")).find("checksum"), std::string::npos);
  // Not YAML at all, and garbage bytes.
  EXPECT_NE(anchorError("\x01\x02\xff{{{"), "");
  EXPECT_NE(anchorError(""), "");
  // A wrong format name is named even though the checksum would be recomputed by a forger.
  EXPECT_NE(anchorError(replaced(good, "format: asv_map_anchor", "format: other")), "");
  // Records that cannot be written.
  am::AnchorRecord bad = sampleRecord();
  bad.covariance_m2(0, 0) = -1.0;
  EXPECT_THROW(am::toAnchorYaml(bad), am::AnchorFileError);
  bad = sampleRecord();
  bad.sessions = {"a", "a"};
  EXPECT_THROW(am::toAnchorYaml(bad), am::AnchorFileError);
  bad = sampleRecord();
  bad.anchor_m.x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(am::toAnchorYaml(bad), am::AnchorFileError);
}

TEST(RegistrationsCsv, BothLayoutsAndClearErrors) {
  const auto diag = am::parseRegistrationsCsv(
      "# comment\nt,x,y,z,var_x,var_y,var_z\n10.5,1,2,3,0.01,0.02,0.04\n", "r.csv");
  ASSERT_EQ(diag.size(), 1u);
  EXPECT_DOUBLE_EQ(diag[0].t, 10.5);
  EXPECT_DOUBLE_EQ(diag[0].covariance(1, 1), 0.02);
  EXPECT_DOUBLE_EQ(diag[0].covariance(0, 1), 0.0);
  const auto full = am::parseRegistrationsCsv(
      "t,x,y,z,cov_xx,cov_xy,cov_xz,cov_yy,cov_yz,cov_zz\n1,0,0,0,0.01,0.002,0.001,0.02,0.003,0."
      "04\n",
      "r.csv");
  ASSERT_EQ(full.size(), 1u);
  EXPECT_DOUBLE_EQ(full[0].covariance(1, 0), 0.002);
  EXPECT_DOUBLE_EQ(full[0].covariance(2, 1), 0.003);
  EXPECT_DOUBLE_EQ(full[0].covariance(2, 2), 0.04);
  auto error = [](const std::string& text) {
    try {
      am::parseRegistrationsCsv(text, "r.csv");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("t,x,y\n1,2,3\n").find("header"), std::string::npos);
  EXPECT_NE(error("t,x,y,z,var_x,var_y,var_z\n1,2,3,4,0.1,0.1\n").find("r.csv:2"),
            std::string::npos);
  EXPECT_NE(error("t,x,y,z,var_x,var_y,var_z\n1,2,3,4,0.1,0.1,abc\n"), "");
  EXPECT_NE(error(""), "");
}

TEST(SessionInput, BadSessionsGiveClearErrors) {
  asv_common::StrictConfig c = asv_common::StrictConfig::fromString(shippedConfigText(), "x");
  const am::SmootherParams p = am::readSmootherParams(&c);
  auto error = [&](const am::SessionInput& in) {
    try {
      am::smoothSession(in, p);
    } catch (const am::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  am::test::SyntheticConfig cfg;
  cfg.duration_s = 60.0;
  const am::test::SyntheticSession s = am::test::simulateSession(cfg, Eigen::Vector3d::Zero(), 3);
  am::SessionInput in = s.input;
  in.estimator.resize(1);
  EXPECT_NE(error(in).find("at least two"), std::string::npos);
  in = s.input;
  in.estimator[10].t = in.estimator[9].t;  // duplicate stamp
  EXPECT_NE(error(in).find("strictly increasing"), std::string::npos);
  in = s.input;
  in.estimator.erase(in.estimator.begin() + 100, in.estimator.begin() + 130);  // 3 s gap
  EXPECT_NE(error(in).find("gap"), std::string::npos);
  in = s.input;
  in.estimator[5].position.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(error(in).find("non-finite"), std::string::npos);
  in = s.input;
  in.gps.clear();
  EXPECT_NE(error(in).find("no usable GPS"), std::string::npos);
  in = s.input;
  in.anchor_prior.available = true;
  in.anchor_prior.covariance = -Eigen::Matrix3d::Identity();
  EXPECT_NE(error(in).find("anchor prior"), std::string::npos);
}

TEST(SessionInput, BadFixesAndRegistrationsAreCountedNotUsed) {
  asv_common::StrictConfig c = asv_common::StrictConfig::fromString(shippedConfigText(), "x");
  const am::SmootherParams p = am::readSmootherParams(&c);
  am::test::SyntheticConfig cfg;
  cfg.duration_s = 60.0;
  const am::test::SyntheticSession s = am::test::simulateSession(cfg, Eigen::Vector3d(1, 2, 0), 4);
  const am::SmootherResult clean = am::smoothSession(s.input, p);
  am::SessionInput in = s.input;
  in.gps[3].position.x() = std::numeric_limits<double>::quiet_NaN();
  const am::TimedPosition duplicate_fix = in.gps[19];
  in.gps.insert(in.gps.begin() + 20, duplicate_fix);                     // duplicate stamp
  in.gps.push_back({in.gps.back().t + 100.0, Eigen::Vector3d::Zero()});  // after the session
  in.registrations[2].covariance(0, 0) = -1.0;                           // not positive definite
  in.registrations[4].position_map.z() = std::numeric_limits<double>::infinity();
  const am::Registration duplicate_registration = in.registrations[6];
  in.registrations.insert(in.registrations.begin() + 7, duplicate_registration);  // same stamp
  const am::SmootherResult r = am::smoothSession(in, p);
  EXPECT_EQ(r.input.gps_rejected_non_finite, 1);
  EXPECT_EQ(r.input.gps_rejected_order, 1);
  EXPECT_EQ(r.input.gps_rejected_outside_session, 1);
  EXPECT_EQ(r.input.gps_used, clean.input.gps_used - 1);
  EXPECT_EQ(r.input.registrations_rejected_covariance, 1);
  EXPECT_EQ(r.input.registrations_rejected_non_finite, 1);
  EXPECT_EQ(r.input.registrations_rejected_order, 1);
  EXPECT_EQ(r.input.registrations_used, clean.input.registrations_used - 2);
  // The rejected measurements did not bend the answer: the anchor stays within a tenth of its
  // std of the clean session's (two registrations and one fix fewer).
  const Eigen::Vector3d stated_std = clean.anchor_covariance.diagonal().cwiseSqrt();
  for (int a = 0; a < 3; ++a)
    EXPECT_LT(std::abs(r.anchor[a] - clean.anchor[a]), 0.1 * stated_std[a]);
}
