#include "bag_processor.h"

#include <asv_common/strict_config.h>

#include "bag_session.h"

namespace asv_headless {

void loadProcessConfig(const std::string& path, ProcessOptions* o) {
  asv_common::StrictConfig c = asv_common::StrictConfig::fromFile(path);
  o->filters = c.getStringVector("filters");
  for (const std::string& f : o->filters)
    if (f != "ic" && f != "mb3d" && f != "mbcf")
      c.addError("filters", "unknown filter '" + f + "'");
  o->pose_source = c.getString("pose_source", {"ic", "mb3d", "mbcf"});
  o->ic_config = c.getString("estimator_configs.ic");
  o->mb3d_config = c.getString("estimator_configs.mb3d");
  o->mbcf_config = c.getString("estimator_configs.mbcf");
  o->laser_enabled = c.getBool("laser.enabled");
  o->assembler_config = c.getString("laser.config");
  o->scan_pose_margin_s = c.getDouble("laser.scan_pose_margin_s", 0.0, 5.0);
  o->map_enabled = c.getBool("map.enabled");
  o->map_config = c.getString("map.config");
  o->map_feedback = c.getBool("map.feedback");
  o->compare_without_map = c.getBool("evaluation.compare_without_map");
  o->truth_source = c.getString("evaluation.truth", {"odometry", "prism", "none"});
  const std::vector<double> lever = c.getDoubleVector("evaluation.prism_lever_arm", 3, -10.0, 10.0);
  if (lever.size() == 3) o->prism_lever_arm = Eigen::Vector3d(lever[0], lever[1], lever[2]);
  o->discontinuity_period_s = c.getDouble("evaluation.discontinuity_period_s", 0.0, 10.0);
  o->write_bag = c.getBool("output.write_bag");
  o->bag_sweeps = c.getBool("output.bag_sweeps");
  readInputOptions(&c, &o->inputs);
  bool source_selected = false;
  for (const std::string& f : o->filters) source_selected = source_selected || f == o->pose_source;
  if (!source_selected && !o->filters.empty())
    c.addError("pose_source", "'" + o->pose_source + "' is not among the selected filters");
  if (o->map_enabled && !o->laser_enabled)
    c.addError("map.enabled", "the map needs the laser (laser.enabled: true)");
  c.finish();
}

BagProcessor::BagProcessor(ProcessOptions options) : options_(std::move(options)) {}

ProcessSummary BagProcessor::run() {
  return BagSession(options_).run();
}

}  // namespace asv_headless
