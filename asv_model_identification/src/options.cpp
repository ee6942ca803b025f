#include "asv_model_identification/options.h"

#include <asv_common/strict_config.h>

namespace asv_model_identification {

IdentificationOptions loadIdentificationOptions(asv_common::StrictConfig& c) {
  IdentificationOptions o;
  o.window_s = c.getDouble("identification.window_s", 0.2, 30.0);
  o.window_stride_s = c.getDouble("identification.window_stride_s", 0.05, 600.0);
  o.check_period_s = c.getDouble("identification.check_period_s", 0.005, 30.0);
  o.integration_dt_s = c.getDouble("identification.integration_dt_s", 1e-4, 0.1);
  o.max_sample_gap_s = c.getDouble("identification.max_sample_gap_s", 1e-3, 30.0);
  o.max_prior_factor = c.getDouble("identification.max_prior_factor", 1.0001, 1e6);
  o.max_relative_std = c.getDouble("identification.max_relative_std", 1e-4, 10.0);
  o.min_thrust_n = c.getDouble("identification.min_thrust_n", 0.0, 1e4);
  o.min_windows = c.getInt("identification.min_windows", 1, 1000000);
  o.max_iterations = c.getInt("identification.max_iterations", 1, 10000);
  o.fit_equilibrium_down = c.getBool("identification.fit_equilibrium_down");
  if (o.check_period_s > o.window_s) {
    c.addError("identification.check_period_s", "must not exceed identification.window_s");
  }
  return o;
}

IdentificationOptions loadIdentificationOptionsFile(const std::string& path) {
  asv_common::StrictConfig config = asv_common::StrictConfig::fromFile(path);
  const IdentificationOptions o = loadIdentificationOptions(config);
  config.finish();
  return o;
}

}  // namespace asv_model_identification
