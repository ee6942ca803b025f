// libFuzzer target: the strict YAML configuration loaders.
//
// Byte 0 selects the loader, the rest is YAML text. Every loader may only throw
// asv_common::ConfigError; any other exception escapes and is reported by libFuzzer.
#include <cstdint>
#include <string>

#include "asv_common/strict_config.h"
#include "asv_estimation/params.h"
#include "asv_simulation/scenario.h"

namespace {

// Reads every key the document holds with every getter (StrictConfig itself, without a schema).
void visit(asv_common::StrictConfig* config, const std::string& key, int depth) {
  const std::vector<std::string> children = config->childKeys(key);
  if (!children.empty() && depth < 6) {
    for (const std::string& child : children) {
      visit(config, key.empty() ? child : key + "." + child, depth + 1);
    }
    return;
  }
  config->getDouble(key, -1.0, 1.0);
  config->getInt(key, -10, 10);
  config->getBool(key);
  config->getString(key, {"a", "b"});
  config->getDoubleVector(key, 3);
  config->getDoubleVector(key);
  config->getStringVector(key);
  config->has(key);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const int mode = data[0] % 5;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    if (mode == 0) {
      asv_common::StrictConfig config = asv_common::StrictConfig::fromString(text, "fuzz");
      for (const std::string& key : config.childKeys("")) visit(&config, key, 0);
      config.finish();
    } else if (mode == 1) {
      asv_simulation::Scenario scenario = asv_simulation::loadScenarioText(text, "fuzz");
      (void)scenario.thrusterNames();
    } else {
      // The estimator's own sequence (EstimatorAdapter): filter params, output params, finish.
      asv_common::StrictConfig config = asv_common::StrictConfig::fromString(text, "fuzz");
      if (mode == 2) asv_estimation::loadIcParams(config);
      if (mode == 3) asv_estimation::loadMb3dParams(config);
      if (mode == 4) asv_estimation::loadMbcfParams(config);
      asv_estimation::loadOutputParams(config);
      config.finish();
    }
  } catch (const asv_common::ConfigError&) {
  }
  return 0;
}
