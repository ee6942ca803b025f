#include "asv_map_anchoring/session_io.h"

#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace asv_map_anchoring {

namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ')) s.pop_back();
  std::size_t b = 0;
  while (b < s.size() && s[b] == ' ') ++b;
  return s.substr(b);
}

bool parseNumber(const std::string& text, double* value) {
  const std::string t = trimmed(text);
  if (t.empty()) return false;
  std::size_t used = 0;
  try {
    *value = std::stod(t, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == t.size();
}

}  // namespace

std::vector<Registration> parseRegistrationsCsv(const std::string& text,
                                                const std::string& source) {
  static const std::string kDiagonal = "t,x,y,z,var_x,var_y,var_z";
  static const std::string kFull = "t,x,y,z,cov_xx,cov_xy,cov_xz,cov_yy,cov_yz,cov_zz";
  std::vector<Registration> out;
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  std::size_t columns = 0;
  while (std::getline(in, line)) {
    ++line_number;
    line = trimmed(line);
    if (line.empty() || line[0] == '#') continue;
    const std::string where = source + ":" + std::to_string(line_number) + ": ";
    if (columns == 0) {
      std::string header;
      for (char c : line)
        if (c != ' ') header += c;
      if (header == kDiagonal)
        columns = 7;
      else if (header == kFull)
        columns = 10;
      else
        throw std::runtime_error(where + "header must be '" + kDiagonal + "' or '" + kFull + "'");
      continue;
    }
    const std::vector<std::string> fields = splitCsv(line);
    std::vector<double> v(fields.size());
    bool ok = fields.size() == columns;
    for (std::size_t i = 0; ok && i < fields.size(); ++i) ok = parseNumber(fields[i], &v[i]);
    if (!ok)
      throw std::runtime_error(where + "expected " + std::to_string(columns) +
                               " comma-separated numbers");
    Registration r;
    r.t = v[0];
    r.position_map = Eigen::Vector3d(v[1], v[2], v[3]);
    if (columns == 7) {
      r.covariance = Eigen::Vector3d(v[4], v[5], v[6]).asDiagonal();
    } else {
      r.covariance << v[4], v[5], v[6], v[5], v[7], v[8], v[6], v[8], v[9];
    }
    out.push_back(r);
  }
  if (columns == 0) throw std::runtime_error(source + ": no header line (empty file?)");
  return out;
}

std::vector<Registration> readRegistrationsCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open registrations CSV");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parseRegistrationsCsv(buffer.str(), path);
}

std::string toStatesCsv(const SmootherResult& r) {
  std::ostringstream os;
  os << "t,offset_x,offset_y,offset_z,offset_std_x,offset_std_y,offset_std_z,x,y,z,"
        "position_std_x,position_std_y,position_std_z,gps_fixes,registrations\n"
     << std::setprecision(12);
  for (const GridState& s : r.states) {
    os << s.t;
    for (const Eigen::Vector3d* v : {&s.offset, &s.offset_std, &s.position, &s.position_std})
      os << ',' << v->x() << ',' << v->y() << ',' << v->z();
    os << ',' << s.gps_fixes << ',' << s.registrations << '\n';
  }
  return os.str();
}

std::string toSummaryMarkdown(const SmootherResult& r) {
  std::ostringstream os;
  os << std::setprecision(4);
  const Eigen::Vector3d stated_std = r.anchor_covariance.diagonal().cwiseSqrt();
  os << "# Anchor smoother\n\n"
     << "anchor a = [" << r.anchor.x() << ", " << r.anchor.y() << ", " << r.anchor.z()
     << "] m, std [" << stated_std.x() << ", " << stated_std.y() << ", " << stated_std.z() << "] m"
     << (r.anchor_observed ? "" : " (no registration: the prior, unchanged)") << "\n\n"
     << "solver: " << r.solver_iterations << " iterations, "
     << (r.converged ? "converged" : "NOT converged") << "; " << r.solver_report << "\n\n"
     << "| factor | count | RMS [sigma] | max [sigma] | RMS [m] |\n|---|---|---|---|---|\n";
  const std::pair<const char*, const ResidualStats*> rows[] = {{"GPS fix", &r.gps},
                                                               {"registration", &r.registration},
                                                               {"odometry", &r.odometry},
                                                               {"Gauss-Markov", &r.gauss_markov}};
  for (const auto& row : rows)
    os << "| " << row.first << " | " << row.second->count << " | " << row.second->rms_whitened
       << " | " << row.second->max_whitened << " | " << row.second->rms_m << " |\n";
  const InputCounters& c = r.input;
  os << "\nGPS fixes: " << c.gps_used << " used, " << r.gps_downweighted
     << " beyond the robust threshold; rejected: " << c.gps_rejected_non_finite << " non-finite, "
     << c.gps_rejected_order << " out of order, " << c.gps_rejected_outside_session
     << " outside the session, " << c.gps_rejected_outlier
     << " beyond the outlier gate (multipath).\n"
     << "Registrations: " << c.registrations_used
     << " used; rejected: " << c.registrations_rejected_non_finite << " non-finite, "
     << c.registrations_rejected_covariance << " bad covariance, " << c.registrations_rejected_order
     << " out of order, " << c.registrations_rejected_outside_session << " outside the session.\n";
  return os.str();
}

}  // namespace asv_map_anchoring
