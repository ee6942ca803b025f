#include <gtest/gtest.h>

#include <string>

#include "asv_common/strict_config.h"

using asv_common::ConfigError;
using asv_common::StrictConfig;

namespace {

std::string errorOf(StrictConfig& config) {
  try {
    config.finish();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(StrictConfig, ReadsNestedValuesOfEveryType) {
  StrictConfig c = StrictConfig::fromString(
      "gps:\n  rate: 5.0\n  enabled: true\n  frame: gps_antenna\n  lever_arm: [0.1, 0.0, 1.2]\n"
      "count: 7\nnames: [port, starboard]\n",
      "test.yaml");
  EXPECT_DOUBLE_EQ(c.getDouble("gps.rate", 0.0, 100.0), 5.0);
  EXPECT_TRUE(c.getBool("gps.enabled"));
  EXPECT_EQ(c.getString("gps.frame"), "gps_antenna");
  const std::vector<double> lever = c.getDoubleVector("gps.lever_arm", 3);
  ASSERT_EQ(lever.size(), 3u);
  EXPECT_DOUBLE_EQ(lever[2], 1.2);
  EXPECT_EQ(c.getInt("count", 0, 10), 7);
  EXPECT_EQ(c.getStringVector("names").size(), 2u);
  EXPECT_NO_THROW(c.finish());
}

TEST(StrictConfig, NamesEveryMissingUnknownAndOutOfRangeKey) {
  StrictConfig c = StrictConfig::fromString("rate: -3\nratee: 5\nmode: fast\n", "cfg.yaml");
  c.getDouble("rate", 0.0, 10.0);
  c.getDouble("noise_std", 0.0, 1.0);
  c.getString("mode", {"ic", "mb3d"});
  const std::string error = errorOf(c);
  EXPECT_NE(error.find("cfg.yaml"), std::string::npos) << error;
  EXPECT_NE(error.find("'rate': value -3 outside [0, 10]"), std::string::npos) << error;
  EXPECT_NE(error.find("'noise_std': missing"), std::string::npos) << error;
  EXPECT_NE(error.find("'ratee': unknown key"), std::string::npos) << error;
  EXPECT_NE(error.find("'mode': value 'fast' is not one of ic | mb3d"), std::string::npos) << error;
}

TEST(StrictConfig, RejectsWrongTypesAndSizes) {
  StrictConfig c =
      StrictConfig::fromString("a: hello\nb: [1, 2]\nc: [1, x, 3]\nd: 1.5\n", "t.yaml");
  c.getDouble("a");
  c.getDoubleVector("b", 3);
  c.getDoubleVector("c", 3);
  c.getInt("d");
  const std::string error = errorOf(c);
  EXPECT_NE(error.find("'a': expected a number"), std::string::npos) << error;
  EXPECT_NE(error.find("'b': expected 3 numbers, got 2"), std::string::npos) << error;
  EXPECT_NE(error.find("'c': element 1"), std::string::npos) << error;
  EXPECT_NE(error.find("'d': expected an integer"), std::string::npos) << error;
}

TEST(StrictConfig, LookupDoesNotInsertKeys) {
  StrictConfig c = StrictConfig::fromString("a: 1\n", "t.yaml");
  EXPECT_FALSE(c.has("b.c"));
  c.getDouble("a");
  EXPECT_NO_THROW(c.finish());
}

TEST(StrictConfig, ChildKeysStillRequireEachLeafToBeRead) {
  StrictConfig c = StrictConfig::fromString(
      "thrusters:\n  port: {y: -0.5}\n  starboard: {y: 0.5, typo: 1}\n", "t.yaml");
  for (const std::string& name : c.childKeys("thrusters")) c.getDouble("thrusters." + name + ".y");
  const std::string error = errorOf(c);
  EXPECT_NE(error.find("'thrusters.starboard.typo': unknown key"), std::string::npos) << error;
}

TEST(StrictConfig, UnreadableFileAndBadYamlAreNamed) {
  try {
    StrictConfig::fromFile("/nonexistent/asv.yaml");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/asv.yaml"), std::string::npos);
  }
  EXPECT_THROW(StrictConfig::fromString("a: [1, 2\n", "broken.yaml"), ConfigError);
  EXPECT_THROW(StrictConfig::fromString("- 1\n- 2\n", "list.yaml"), ConfigError);
}

TEST(StrictConfig, NonScalarKeysAreConfigErrorsNotCrashes) {
  // Found by fuzz/fuzz_config: yaml-cpp lets a sequence be a key.
  StrictConfig top = StrictConfig::fromString("? [a, b]\n: 1\n", "seq_key.yaml");
  EXPECT_THROW(top.finish(), ConfigError);
  StrictConfig nested = StrictConfig::fromString("m: {[1]: 2}\n", "nested.yaml");
  nested.childKeys("m");
  EXPECT_THROW(nested.finish(), ConfigError);
}
