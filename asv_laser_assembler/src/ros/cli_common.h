// Small helpers shared by the headless commands (argument parsing, config loading).
#pragma once

#include <cstdlib>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "asv_common/strict_config.h"
#include "bag_input.h"

namespace asv_laser_assembler {

/// "--key value" pairs; repeated keys keep every value; "--flag" without value maps to "".
/// --help (or -h) anywhere prints `usage` on stdout and exits with status 0.
class Arguments {
 public:
  Arguments(int argc, char** argv, const std::vector<std::string>& flags,
            const std::string& usage) {
    for (int i = 1; i < argc; ++i) {
      if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
        std::cout << usage;
        std::exit(0);
      }
    }
    for (int i = 1; i < argc; ++i) {
      const std::string key = argv[i];
      if (key.rfind("--", 0) != 0) throw std::invalid_argument("unexpected argument '" + key + "'");
      bool is_flag = false;
      for (const std::string& f : flags) is_flag = is_flag || f == key;
      if (is_flag) {
        values_[key].push_back("");
      } else {
        if (i + 1 >= argc) throw std::invalid_argument(key + " needs a value");
        values_[key].push_back(argv[++i]);
      }
    }
  }
  bool has(const std::string& key) const { return values_.count(key) != 0; }
  std::string get(const std::string& key, const std::string& fallback) const {
    return has(key) ? values_.at(key).back() : fallback;
  }
  std::string require(const std::string& key) const {
    if (!has(key)) throw std::invalid_argument("missing " + key);
    return values_.at(key).back();
  }
  std::vector<std::string> all(const std::string& key) const {
    return has(key) ? values_.at(key) : std::vector<std::string>();
  }

 private:
  std::map<std::string, std::vector<std::string>> values_;
};

/// Loads config/assembler.yaml-style files strictly (throws asv_common::ConfigError).
inline void loadConfig(const std::string& path, BagAssemblyOptions* options) {
  asv_common::StrictConfig cfg = asv_common::StrictConfig::fromFile(path);
  options->config = readAssemblerConfig(&cfg);
  options->node_options = readNodeOptions(&cfg);
  cfg.finish();
}

}  // namespace asv_laser_assembler
