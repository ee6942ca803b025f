#include "asv_common/strict_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>

namespace asv_common {

namespace {

std::vector<std::string> splitKey(const std::string& key) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream stream(key);
  while (std::getline(stream, part, '.')) parts.push_back(part);
  return parts;
}

std::string formatRange(double lo, double hi) {
  std::ostringstream os;
  os << "[" << lo << ", " << hi << "]";
  return os.str();
}

}  // namespace

StrictConfig StrictConfig::fromFile(const std::string& path) {
  try {
    return StrictConfig(YAML::LoadFile(path), path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open configuration file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": YAML parse error: " + e.what());
  }
}

StrictConfig StrictConfig::fromString(const std::string& yaml_text,
                                      const std::string& source_name) {
  try {
    return StrictConfig(YAML::Load(yaml_text), source_name);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name + ": YAML parse error: " + e.what());
  }
}

StrictConfig::StrictConfig(const YAML::Node& root, std::string source_name)
    : root_(std::make_shared<const YAML::Node>(root)), source_name_(std::move(source_name)) {
  if (!root_->IsMap()) {
    throw ConfigError(source_name_ + ": top level must be a map of keys");
  }
}

YAML::Node StrictConfig::find(const std::string& key) const {
  // Walk with const nodes: operator[] on a non-const yaml-cpp node would insert the key.
  const YAML::Node root = *root_;
  std::vector<YAML::Node> path{root};
  for (const std::string& part : splitKey(key)) {
    const YAML::Node& current = path.back();
    if (!current.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node child = current[part];
    if (!child.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    path.push_back(child);
  }
  return path.back();
}

bool StrictConfig::has(const std::string& key) const {
  return find(key).IsDefined();
}

YAML::Node StrictConfig::require(const std::string& key) {
  read_keys_.insert(key);
  const YAML::Node node = find(key);
  if (!node.IsDefined() || node.IsNull()) addError(key, "missing (required key)");
  return node;
}

void StrictConfig::addError(const std::string& key, const std::string& message) {
  errors_.push_back("'" + key + "': " + message);
}

double StrictConfig::getDouble(const std::string& key, double min_value, double max_value) {
  const YAML::Node node = require(key);
  if (!node.IsDefined() || node.IsNull()) return min_value;
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value)) {
    addError(key, "expected a number");
    return min_value;
  }
  if (!std::isfinite(value) || value < min_value || value > max_value) {
    std::ostringstream os;
    os << "value " << value << " outside " << formatRange(min_value, max_value);
    addError(key, os.str());
    return min_value;
  }
  return value;
}

int StrictConfig::getInt(const std::string& key, int min_value, int max_value) {
  const YAML::Node node = require(key);
  if (!node.IsDefined() || node.IsNull()) return min_value;
  long long value = 0;
  if (!node.IsScalar() || !YAML::convert<long long>::decode(node, value)) {
    addError(key, "expected an integer");
    return min_value;
  }
  if (value < min_value || value > max_value) {
    addError(key,
             "value " + std::to_string(value) + " outside " + formatRange(min_value, max_value));
    return min_value;
  }
  return static_cast<int>(value);
}

bool StrictConfig::getBool(const std::string& key) {
  const YAML::Node node = require(key);
  if (!node.IsDefined() || node.IsNull()) return false;
  bool value = false;
  if (!node.IsScalar() || !YAML::convert<bool>::decode(node, value)) {
    addError(key, "expected true or false");
    return false;
  }
  return value;
}

std::string StrictConfig::getString(const std::string& key,
                                    const std::vector<std::string>& allowed) {
  const YAML::Node node = require(key);
  if (!node.IsDefined() || node.IsNull()) return {};
  if (!node.IsScalar()) {
    addError(key, "expected a string");
    return {};
  }
  const std::string value = node.Scalar();
  if (!allowed.empty()) {
    bool ok = false;
    std::string choices;
    for (const std::string& a : allowed) {
      ok = ok || a == value;
      choices += (choices.empty() ? "" : " | ") + a;
    }
    if (!ok) {
      addError(key, "value '" + value + "' is not one of " + choices);
      return {};
    }
  }
  return value;
}

std::vector<double> StrictConfig::getDoubleVector(const std::string& key, std::size_t expected_size,
                                                  double min_value, double max_value) {
  const YAML::Node node = require(key);
  if (!node.IsDefined() || node.IsNull()) return {};
  if (!node.IsSequence() || node.size() == 0) {
    addError(key, "expected a non-empty sequence of numbers");
    return {};
  }
  if (expected_size != 0 && node.size() != expected_size) {
    addError(key, "expected " + std::to_string(expected_size) + " numbers, got " +
                      std::to_string(node.size()));
    return {};
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < node.size(); ++i) {
    double v = 0.0;
    if (!node[i].IsScalar() || !YAML::convert<double>::decode(node[i], v) || !std::isfinite(v) ||
        v < min_value || v > max_value) {
      addError(key, "element " + std::to_string(i) + " is not a number in " +
                        formatRange(min_value, max_value));
      return {};
    }
    values.push_back(v);
  }
  return values;
}

std::vector<std::string> StrictConfig::getStringVector(const std::string& key) {
  const YAML::Node node = require(key);
  if (!node.IsDefined() || node.IsNull()) return {};
  if (!node.IsSequence()) {
    addError(key, "expected a sequence of strings");
    return {};
  }
  std::vector<std::string> values;
  for (std::size_t i = 0; i < node.size(); ++i) {
    if (!node[i].IsScalar()) {
      addError(key, "element " + std::to_string(i) + " is not a string");
      return {};
    }
    values.push_back(node[i].Scalar());
  }
  return values;
}

std::vector<std::string> StrictConfig::childKeys(const std::string& key) {
  const YAML::Node node = find(key);
  std::vector<std::string> keys;
  if (!node.IsDefined() || !node.IsMap()) {
    read_keys_.insert(key);
    addError(key, "missing or not a map");
    return keys;
  }
  for (const auto& item : node) {
    if (!item.first.IsScalar()) {
      addError(key, "has a key that is not a plain name");
      continue;
    }
    keys.push_back(item.first.Scalar());
  }
  return keys;
}

void StrictConfig::collectLeaves(const YAML::Node& node, const std::string& prefix,
                                 std::vector<std::string>* leaves) const {
  if (node.IsMap() && node.size() > 0) {
    for (const auto& item : node) {
      // A sequence or map used as a key (YAML allows it) cannot name a parameter.
      const std::string name =
          item.first.IsScalar() ? item.first.Scalar() : std::string("<non-scalar key>");
      collectLeaves(item.second, prefix.empty() ? name : prefix + "." + name, leaves);
    }
  } else {
    leaves->push_back(prefix);
  }
}

void StrictConfig::finish() const {
  std::vector<std::string> problems = errors_;
  std::vector<std::string> leaves;
  collectLeaves(*root_, "", &leaves);
  for (const std::string& leaf : leaves) {
    // A leaf is known when it, or a map above it that was read whole, was read.
    bool known = false;
    std::string path;
    for (const std::string& part : splitKey(leaf)) {
      path = path.empty() ? part : path + "." + part;
      if (read_keys_.count(path)) known = true;
    }
    if (!known) problems.push_back("'" + leaf + "': unknown key (misspelt or not used)");
  }
  if (problems.empty()) return;
  std::ostringstream os;
  os << source_name_ << ": invalid configuration (" << problems.size() << " problem"
     << (problems.size() > 1 ? "s" : "") << "):";
  for (const std::string& p : problems) os << "\n  " << p;
  throw ConfigError(os.str());
}

}  // namespace asv_common
