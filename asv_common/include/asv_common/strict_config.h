// Strict YAML configuration reader shared by every core of the stack.
//
// Every parameter must be present in the file (the shipped config/*.yaml holds the defaults) and
// every key in the file must be read by the program: a typo in a key would otherwise silently fall
// back to a default on a boat. Errors are collected, not thrown one by one, so that one start-up
// attempt names every missing, unknown, mistyped or out-of-range key at once.
#pragma once

#include <limits>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace asv_common {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class StrictConfig {
 public:
  /// Parses a YAML file; throws ConfigError naming the file when it cannot be read or parsed.
  static StrictConfig fromFile(const std::string& path);
  /// Parses YAML text; `source_name` appears in error messages.
  static StrictConfig fromString(const std::string& yaml_text, const std::string& source_name);
  StrictConfig(const YAML::Node& root, std::string source_name);

  // Keys are dotted paths into nested maps, e.g. "gps.noise_std". Out-of-range, missing or
  // mistyped keys record an error and return the lower bound (or empty) so that parsing can go on.
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  double getDouble(const std::string& key, double min_value = -kInf, double max_value = kInf);
  int getInt(const std::string& key, int min_value = std::numeric_limits<int>::min(),
             int max_value = std::numeric_limits<int>::max());
  bool getBool(const std::string& key);
  std::string getString(const std::string& key, const std::vector<std::string>& allowed = {});
  /// A sequence of numbers; `expected_size` 0 accepts any non-empty length.
  std::vector<double> getDoubleVector(const std::string& key, std::size_t expected_size = 0,
                                      double min_value = -kInf, double max_value = kInf);
  std::vector<std::string> getStringVector(const std::string& key);
  /// Child keys of a map (for lists of named items such as thrusters); their own keys must
  /// still be read one by one.
  std::vector<std::string> childKeys(const std::string& key);
  bool has(const std::string& key) const;

  /// Records an error found by the caller's own cross-key checks (e.g. min < max).
  void addError(const std::string& key, const std::string& message);
  /// Throws ConfigError listing every error and every key that was never read.
  void finish() const;

  const std::string& sourceName() const { return source_name_; }

 private:
  YAML::Node find(const std::string& key) const;
  YAML::Node require(const std::string& key);
  void collectLeaves(const YAML::Node& node, const std::string& prefix,
                     std::vector<std::string>* leaves) const;

  // yaml-cpp stays an implementation detail: users of this header need not find it.
  std::shared_ptr<const YAML::Node> root_;
  std::string source_name_;
  std::set<std::string> read_keys_;
  std::vector<std::string> errors_;
};

}  // namespace asv_common
