#include "asv_laser_assembler/pole_analysis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace asv_laser_assembler {

Points3d extractPole(const Sweep& sweep, const PoleExtraction& extraction) {
  Points3d pole;
  for (const SweepPoint& p : sweep.points) {
    if (!(p.intensity >= extraction.min_intensity)) continue;
    const Eigen::Vector3d v(p.x, p.y, p.z);
    if (!v.allFinite()) continue;
    if (extraction.use_region && ((v.array() < extraction.region_min.array()).any() ||
                                  (v.array() > extraction.region_max.array()).any())) {
      continue;
    }
    pole.push_back(v);
  }
  return pole;
}

PoleResult analysePole(const Sweep& sweep, const PoleExtraction& extraction) {
  PoleResult result;
  const Points3d pole = extractPole(sweep, extraction);
  result.num_points = pole.size();
  if (pole.size() < std::max<std::size_t>(extraction.min_points, 2)) return result;
  result.line = fitLine(pole);
  result.valid = result.line.valid;
  result.rms_distance = result.line.rms_distance;
  result.inclination = result.line.inclination;
  return result;
}

BoxStatistics boxStatistics(std::vector<double> values) {
  values.erase(
      std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
      values.end());
  BoxStatistics stats;
  stats.count = values.size();
  if (values.empty()) return stats;
  std::sort(values.begin(), values.end());
  const auto quantile = [&values](double q) {
    const double pos = q * static_cast<double>(values.size() - 1);
    const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, values.size() - 1);
    return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
  };
  stats.min = values.front();
  stats.max = values.back();
  stats.q1 = quantile(0.25);
  stats.median = quantile(0.5);
  stats.q3 = quantile(0.75);
  double sum = 0.0;
  for (double v : values) sum += v;
  stats.mean = sum / static_cast<double>(values.size());
  return stats;
}

std::string poleSweepsCsv(const std::vector<PoleSweepRecord>& records) {
  std::ostringstream out;
  out << "source,sweep,start_time_s,num_points,valid,rms_m,inclination_deg\n";
  char line[256];
  for (const PoleSweepRecord& r : records) {
    std::snprintf(line, sizeof(line), ",%zu,%.6f,%zu,%d,%.6f,%.6f\n", r.sweep_index, r.start_time,
                  r.result.num_points, r.result.valid ? 1 : 0, r.result.rms_distance,
                  r.result.inclination * 180.0 / M_PI);
    out << r.source << line;
  }
  return out.str();
}

std::string poleSummaryCsv(const std::vector<PoleSweepRecord>& records) {
  std::vector<std::string> sources;
  for (const PoleSweepRecord& r : records) {
    if (std::find(sources.begin(), sources.end(), r.source) == sources.end())
      sources.push_back(r.source);
  }
  std::ostringstream out;
  out << "source,metric,count,min,q1,median,q3,max,mean\n";
  char line[256];
  for (const std::string& source : sources) {
    std::vector<double> rms, inclination;
    for (const PoleSweepRecord& r : records) {
      if (r.source != source || !r.result.valid) continue;
      rms.push_back(r.result.rms_distance);
      inclination.push_back(r.result.inclination * 180.0 / M_PI);
    }
    for (int m = 0; m < 2; ++m) {
      const BoxStatistics b = boxStatistics(m == 0 ? rms : inclination);
      std::snprintf(line, sizeof(line), ",%s,%zu,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n",
                    m == 0 ? "rms_m" : "inclination_deg", b.count, b.min, b.q1, b.median, b.q3,
                    b.max, b.mean);
      out << source << line;
    }
  }
  return out.str();
}

namespace {

void metricsOf(const std::vector<PoleSweepRecord>& records, const std::string& source,
               BoxStatistics* rms_m, BoxStatistics* inclination_deg) {
  std::vector<double> rms, inclination;
  for (const PoleSweepRecord& r : records) {
    if (r.source != source || !r.result.valid) continue;
    rms.push_back(r.result.rms_distance);
    inclination.push_back(r.result.inclination * 180.0 / M_PI);
  }
  *rms_m = boxStatistics(rms);
  *inclination_deg = boxStatistics(inclination);
}

std::string describe(const std::string& name, const BoxStatistics& rms,
                     const BoxStatistics& inclination) {
  char line[320];
  std::snprintf(line, sizeof(line),
                "%s: %zu sweeps, line RMS [m] q1 %.4f median %.4f q3 %.4f, inclination [deg] q1 "
                "%.3f median %.3f q3 %.3f",
                name.c_str(), rms.count, rms.q1, rms.median, rms.q3, inclination.q1,
                inclination.median, inclination.q3);
  return line;
}

}  // namespace

PoleCheckOutcome checkPoleSources(const std::vector<PoleSweepRecord>& records,
                                  const PoleCheckCriteria& criteria) {
  PoleCheckOutcome outcome;
  metricsOf(records, criteria.baseline, &outcome.baseline_rms_m, &outcome.baseline_inclination_deg);
  std::ostringstream report;
  report << "baseline "
         << describe(criteria.baseline, outcome.baseline_rms_m, outcome.baseline_inclination_deg)
         << "\n";
  const bool baseline_usable =
      outcome.baseline_rms_m.count >= criteria.min_sweeps && outcome.baseline_rms_m.median > 0.0;
  std::vector<std::string> sources;
  for (const PoleSweepRecord& r : records) {
    if (r.source != criteria.baseline &&
        std::find(sources.begin(), sources.end(), r.source) == sources.end())
      sources.push_back(r.source);
  }
  outcome.passed = !sources.empty() && baseline_usable;
  if (sources.empty()) report << "FAIL: no source besides the baseline\n";
  for (const std::string& source : sources) {
    PoleSourceVerdict v;
    v.source = source;
    metricsOf(records, source, &v.rms_m, &v.inclination_deg);
    std::ostringstream why;
    if (outcome.baseline_rms_m.median > 0.0)
      v.rms_ratio = v.rms_m.median / outcome.baseline_rms_m.median;
    if (!baseline_usable) {
      why << "baseline '" << criteria.baseline << "' has " << outcome.baseline_rms_m.count
          << " valid sweeps (needs " << criteria.min_sweeps << "); ";
    }
    if (v.rms_m.count < criteria.min_sweeps)
      why << v.rms_m.count << " valid sweeps (needs " << criteria.min_sweeps << "); ";
    if (!(outcome.baseline_rms_m.median > 0.0 && v.rms_ratio <= criteria.max_rms_ratio))
      why << "RMS ratio " << v.rms_ratio << " > " << criteria.max_rms_ratio << "; ";
    if (!(v.inclination_deg.median <= criteria.max_median_inclination_deg))
      why << "median inclination " << v.inclination_deg.median << " deg > "
          << criteria.max_median_inclination_deg << " deg; ";
    v.reason = why.str();
    v.passed = v.reason.empty();
    outcome.passed = outcome.passed && v.passed;
    char ratio[64];
    std::snprintf(ratio, sizeof(ratio), ", RMS ratio %.3f (max %.3f)", v.rms_ratio,
                  criteria.max_rms_ratio);
    report << (v.passed ? "PASS " : "FAIL ") << describe(source, v.rms_m, v.inclination_deg)
           << ratio << (v.passed ? "" : ": " + v.reason) << "\n";
    outcome.verdicts.push_back(v);
  }
  outcome.report = report.str();
  return outcome;
}

}  // namespace asv_laser_assembler
