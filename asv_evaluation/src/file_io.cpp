#include "asv_evaluation/file_io.h"

#include <asv_common/atomic_file.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace asv_evaluation {

void writeFileAtomically(const std::string& path, const std::string& content) {
  asv_common::writeFileAtomically(path, content);  // throws AtomicWriteError (a runtime_error)
}

void writeTumRows(std::ostream& os, const Trajectory& trajectory) {
  const std::streamsize precision = os.precision();
  os << "# " << trajectory.name() << ": t[s] x[m] y[m] z[m] qx qy qz qw (map frame, ENU)\n";
  os << std::setprecision(17);
  for (const TrajectorySample& s : trajectory.samples()) {
    const Eigen::Quaterniond& q = s.attitude;
    os << s.t << ' ' << s.position.x() << ' ' << s.position.y() << ' ' << s.position.z() << ' '
       << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w() << '\n';
  }
  os.precision(precision);
}

std::string toTum(const Trajectory& trajectory) {
  std::ostringstream os;
  writeTumRows(os, trajectory);
  return os.str();
}

void writeTum(const std::string& path, const Trajectory& trajectory) {
  asv_common::writeFileAtomically(path, [&](std::ostream& os) { writeTumRows(os, trajectory); });
}

void writeTrajectoryCsvRows(std::ostream& os, const Trajectory& trajectory) {
  const std::streamsize precision = os.precision();
  os << "t,x,y,z,qx,qy,qz,qw,vx,vy,vz\n" << std::setprecision(17);
  for (const TrajectorySample& s : trajectory.samples()) {
    const Eigen::Quaterniond& q = s.attitude;
    os << s.t << ',' << s.position.x() << ',' << s.position.y() << ',' << s.position.z() << ','
       << q.x() << ',' << q.y() << ',' << q.z() << ',' << q.w();
    if (s.has_velocity)
      os << ',' << s.velocity.x() << ',' << s.velocity.y() << ',' << s.velocity.z() << '\n';
    else
      os << ",,,\n";
  }
  os.precision(precision);
}

std::string toTrajectoryCsv(const Trajectory& trajectory) {
  std::ostringstream os;
  writeTrajectoryCsvRows(os, trajectory);
  return os.str();
}

void writeTrajectoryCsv(const std::string& path, const Trajectory& trajectory) {
  asv_common::writeFileAtomically(
      path, [&](std::ostream& os) { writeTrajectoryCsvRows(os, trajectory); });
}

Trajectory parseTum(const std::string& text, const std::string& source_name) {
  Trajectory trajectory(source_name);
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    TrajectorySample s;
    double qx, qy, qz, qw;
    std::string extra;
    if (!(fields >> s.t >> s.position.x() >> s.position.y() >> s.position.z() >> qx >> qy >> qz >>
          qw) ||
        (fields >> extra)) {
      throw std::runtime_error(source_name + ":" + std::to_string(line_number) +
                               ": expected 8 numbers 't x y z qx qy qz qw'");
    }
    s.attitude = Eigen::Quaterniond(qw, qx, qy, qz);
    s.has_attitude = true;
    if (!trajectory.append(s)) {
      throw std::runtime_error(source_name + ":" + std::to_string(line_number) +
                               ": non-finite value or stamp not increasing");
    }
  }
  return trajectory;
}

Trajectory readTum(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open TUM trajectory");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parseTum(buffer.str(), path);
}

void writeMetricsCsv(std::ostream& os, const std::vector<NamedSeries>& series) {
  const std::streamsize precision = os.precision(12);
  os << "metric,series,t,value\n";
  for (const NamedSeries& s : series) {
    for (std::size_t i = 0; i < s.values->size(); ++i)
      os << s.metric << ',' << s.series << ',' << s.values->t[i] << ',' << s.values->value[i]
         << '\n';
  }
  os.precision(precision);
}

std::string toMetricsCsv(const std::vector<NamedSeries>& series) {
  std::ostringstream os;
  writeMetricsCsv(os, series);
  return os.str();
}

}  // namespace asv_evaluation
