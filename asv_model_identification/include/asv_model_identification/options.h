// Loading of IdentificationOptions through asv_common::StrictConfig (config/identification.yaml).
#pragma once

#include "asv_model_identification/identifier.h"

#include <string>

namespace asv_common {
class StrictConfig;
}

namespace asv_model_identification {

/// Reads every key of the `identification:` section; the caller calls config.finish().
IdentificationOptions loadIdentificationOptions(asv_common::StrictConfig& config);
/// Whole file: throws asv_common::ConfigError naming every missing, unknown or out-of-range key.
IdentificationOptions loadIdentificationOptionsFile(const std::string& path);

}  // namespace asv_model_identification
