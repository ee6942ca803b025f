// YAML output in the format of the `model:` section of asv_estimation's mb3d.yaml / mbcf.yaml.
#pragma once

#include <asv_estimation/params.h>

#include <string>

namespace asv_model_identification {

/// The `model:` section (top-level key `model`, every key loadBoatModelParams reads).
std::string modelSectionYaml(const asv_estimation::BoatModelParams& model,
                             const std::string& header_comment);

/// `base_yaml` (a whole mb3d.yaml / mbcf.yaml) with its top-level `model:` block replaced.
/// Throws std::runtime_error when the base has no `model:` block.
std::string replaceModelSection(const std::string& base_yaml, const std::string& model_section);

/// The top-level `model:` block of a whole mb3d.yaml / mbcf.yaml (throws when there is none).
std::string extractModelSection(const std::string& base_yaml);

/// Checks that `yaml_text` loads through asv_estimation::loadBoatModelParams with no missing or
/// unknown key (the model section alone); throws asv_common::ConfigError otherwise.
asv_estimation::BoatModelParams parseModelSection(const std::string& yaml_text);

/// Writes through a temporary file in the same directory and a rename, so that readers never see
/// a partial file. Throws std::runtime_error naming the path on failure.
void writeFileAtomically(const std::string& path, const std::string& contents);
std::string readFile(const std::string& path);

}  // namespace asv_model_identification
