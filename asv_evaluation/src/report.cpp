#include "asv_evaluation/report.h"

#include <asv_common/atomic_file.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "asv_evaluation/file_io.h"

namespace asv_evaluation {

namespace {

bool hasVelocity(const Trajectory& t) {
  for (const TrajectorySample& s : t.samples())
    if (s.has_velocity) return true;
  return false;
}

const char* unitOf(const std::string& metric) {
  if (metric == "e_pos" || metric == "d_pos") return "m";
  if (metric == "e_vel" || metric == "d_vel") return "m/s";
  return "rad";
}

}  // namespace

namespace {
TrajectoryRefs refsOf(const std::map<std::string, Trajectory>& trajectories) {
  TrajectoryRefs refs;
  for (const auto& named : trajectories) refs.emplace(named.first, &named.second);
  return refs;
}
}  // namespace

EvaluationReport evaluate(const Trajectory& truth, const Trajectory& gps,
                          const std::map<std::string, Trajectory>& estimates,
                          const EvaluationOptions& options) {
  return evaluate(truth, gps, refsOf(estimates), options);
}

EvaluationReport evaluate(const Trajectory& truth_in, const Trajectory& gps,
                          const TrajectoryRefs& estimates, const EvaluationOptions& options) {
  EvaluationReport report;
  report.options = options;
  // The truth as it is when it carries velocity (no copy), else with the derived velocity.
  Trajectory derived;
  if (!hasVelocity(truth_in))
    derived = truth_in.withDifferentiatedVelocity(options.truth_velocity_half_window);
  const Trajectory& truth = hasVelocity(truth_in) ? truth_in : derived;
  auto& m = report.metrics;
  if (!gps.empty()) {
    // The raw GPS is judged at its own fixes (truth interpolated there): interpolating between
    // fixes would smooth the baseline. The norms are symmetric, so the arguments swap.
    m["e_pos"]["gps"] = positionError(truth, gps, options.alignment);
    const Trajectory gps_velocity =
        gps.withDifferentiatedVelocity(options.gps_velocity_half_window);
    m["e_vel"]["gps"] = velocityError(truth, gps_velocity, options.alignment);
  }
  for (const auto& named : estimates) {
    const std::string& name = named.first;
    const Trajectory& est = *named.second;
    m["e_pos"][name] = positionError(est, truth, options.alignment);
    m["e_vel"][name] = velocityError(est, truth, options.alignment);
    m["d_pos"][name] = positionDiscontinuity(est, options.discontinuity_period);
    m["d_vel"][name] = velocityDiscontinuity(est, options.discontinuity_period);
    m["d_att"][name] = attitudeDiscontinuity(est, options.discontinuity_period);
    const AttitudeErrors att = attitudeErrors(est, truth, options.alignment);
    if (att.roll.size() > 0) {
      m["e_roll"][name] = att.roll;
      m["e_pitch"][name] = att.pitch;
      m["e_yaw"][name] = att.yaw;
    }
  }
  for (const auto& metric : m) {
    std::vector<std::string> names;
    for (const auto& series : metric.second) {
      std::vector<double> values = series.second.value;
      // Signed attitude errors are summarised by magnitude (medians of |e|, RMS of e).
      if (metric.first.rfind("e_", 0) == 0)
        for (double& v : values) v = std::abs(v);
      report.summaries[metric.first][series.first] = summarize(values);
      names.push_back(series.first);
    }
    for (std::size_t i = 0; i < names.size(); ++i) {
      for (std::size_t j = i + 1; j < names.size(); ++j) {
        PairwiseTest test;
        test.metric = metric.first;
        test.a = names[i];
        test.b = names[j];
        test.result =
            mannWhitneyU(metric.second.at(names[i]).value, metric.second.at(names[j]).value);
        report.tests.push_back(test);
      }
    }
  }
  return report;
}

double EvaluationReport::improvementOverGps(const std::string& metric,
                                            const std::string& filter) const {
  const auto it = summaries.find(metric);
  if (it == summaries.end() || !it->second.count("gps") || !it->second.count(filter))
    return std::numeric_limits<double>::quiet_NaN();
  const double baseline = it->second.at("gps").median;
  return (baseline - it->second.at(filter).median) / baseline;
}

std::string EvaluationReport::toMarkdown() const {
  std::ostringstream os;
  os << std::setprecision(4);
  os << "## Metrics (paper Eq. 5-9): median [q1, q3]\n\n";
  os << "| metric | series | n | q1 | median | q3 | RMS | improvement over GPS |\n";
  os << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& metric : summaries) {
    for (const auto& series : metric.second) {
      const Summary& s = series.second;
      os << "| " << metric.first << " [" << unitOf(metric.first) << "] | " << series.first << " | "
         << s.count << " | " << s.q1 << " | " << s.median << " | " << s.q3 << " | " << s.rms
         << " | ";
      const double gain = improvementOverGps(metric.first, series.first);
      if (series.first != "gps" && std::isfinite(gain))
        os << std::setprecision(3) << 100.0 * gain << "%" << std::setprecision(4);
      os << " |\n";
    }
  }
  os << "\n## Mann-Whitney U tests (two-sided; significant when p < " << options.significance
     << ")\n\n| metric | a | b | U_a | p | significant |\n|---|---|---|---|---|---|\n";
  for (const PairwiseTest& t : tests) {
    os << "| " << t.metric << " | " << t.a << " | " << t.b << " | " << t.result.u_x << " | "
       << t.result.p_value << " | " << (t.result.p_value < options.significance ? "yes" : "no")
       << " |\n";
  }
  return os.str();
}

void EvaluationReport::writeCsv(std::ostream& os) const {
  std::vector<NamedSeries> all;
  for (const auto& metric : metrics)
    for (const auto& series : metric.second)
      all.push_back(NamedSeries{metric.first, series.first, &series.second});
  writeMetricsCsv(os, all);
}

void EvaluationReport::writeCsv(const std::string& path) const {
  asv_common::writeFileAtomically(path, [this](std::ostream& os) { writeCsv(os); });
}

std::string EvaluationReport::toCsv() const {
  std::ostringstream os;
  writeCsv(os);
  return os.str();
}

GpsAgreement agreementWithGps(const Trajectory& gps,
                              const std::map<std::string, Trajectory>& estimates) {
  return agreementWithGps(gps, refsOf(estimates));
}

GpsAgreement agreementWithGps(const Trajectory& gps, const TrajectoryRefs& estimates) {
  GpsAgreement a;
  const auto& fixes = gps.samples();
  if (fixes.size() < 3) return a;
  std::vector<double> intervals;
  for (std::size_t k = 1; k < fixes.size(); ++k) intervals.push_back(fixes[k].t - fixes[k - 1].t);
  a.period_s = summarize(intervals).median;
  AlignmentOptions alignment;
  alignment.max_gap = std::max(alignment.max_gap, 2.0 * a.period_s);
  a.d_pos["gps"] = summarize(positionDiscontinuity(gps, a.period_s).value);
  a.d_vel["gps"] = summarize(
      velocityDiscontinuity(gps.withDifferentiatedVelocity(a.period_s), a.period_s).value);
  for (const auto& e : estimates) {
    a.distance[e.first] = summarize(horizontalPositionError(*e.second, gps, alignment).value);
    a.d_pos[e.first] = summarize(positionDiscontinuity(*e.second, a.period_s).value);
    a.d_vel[e.first] = summarize(velocityDiscontinuity(*e.second, a.period_s).value);
  }
  return a;
}

std::string GpsAgreement::toMarkdown() const {
  std::ostringstream md;
  md << std::setprecision(4)
     << "| series | median horizontal distance to the fixes [m] | q3 [m] | median d_pos ["
     << "m] | median d_vel [m/s] |\n|---|---|---|---|---|\n";
  for (const auto& d : d_pos) {
    md << "| " << d.first << " | ";
    if (distance.count(d.first))
      md << distance.at(d.first).median << " | " << distance.at(d.first).q3;
    else
      md << " | ";
    md << " | " << d.second.median << " | " << d_vel.at(d.first).median << " |\n";
  }
  return md.str();
}

}  // namespace asv_evaluation
