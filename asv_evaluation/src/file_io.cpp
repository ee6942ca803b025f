#include "asv_evaluation/file_io.h"

#include <asv_common/atomic_file.h>
#include <asv_common/number_format.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace asv_evaluation {

namespace {

// The text of the numbers: printf's %.17g (every double read back exactly) and %.12g for the
// metrics, the bytes `os << std::setprecision(p)` wrote on the classic-locale streams of
// writeFileAtomically and std::ostringstream. These files are the bulk of a run's text (tens to
// hundreds of MB): the rows are built in a buffer by asv_common::formatDouble, a tenth of
// printf's time, and handed to the stream in blocks, past num_put. The stream's own locale,
// precision and flags therefore play no part (they are left as they were).
constexpr int kFullPrecision = 17;
constexpr int kMetricsPrecision = 12;

class RowWriter {
 public:
  explicit RowWriter(std::ostream& os) : os_(os) { buffer_.reserve(kBlockBytes + 4096); }
  RowWriter& number(double value, int precision) {
    asv_common::appendDouble(buffer_, value, precision);
    return *this;
  }
  RowWriter& text(char c) {
    buffer_.push_back(c);
    return *this;
  }
  RowWriter& text(const char* s) {
    buffer_.append(s);
    return *this;
  }
  RowWriter& text(const std::string& s) {
    buffer_.append(s);
    return *this;
  }
  /// Ends the line; a full block goes to the stream.
  void endRow() {
    buffer_.push_back('\n');
    if (buffer_.size() >= kBlockBytes) flush();
  }
  void flush() {
    os_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
  }

 private:
  static constexpr std::size_t kBlockBytes = 64 * 1024;
  std::ostream& os_;
  std::string buffer_;
};

}  // namespace

void writeFileAtomically(const std::string& path, const std::string& content) {
  asv_common::writeFileAtomically(path, content);  // throws AtomicWriteError (a runtime_error)
}

void writeTumRows(std::ostream& os, const Trajectory& trajectory) {
  RowWriter out(os);
  out.text("# ")
      .text(trajectory.name())
      .text(": t[s] x[m] y[m] z[m] qx qy qz qw (map frame, ENU)\n");
  for (const TrajectorySample& s : trajectory.samples()) {
    const Eigen::Quaterniond& q = s.attitude;
    for (double v : {s.t, s.position.x(), s.position.y(), s.position.z(), q.x(), q.y(), q.z()})
      out.number(v, kFullPrecision).text(' ');
    out.number(q.w(), kFullPrecision).endRow();
  }
  out.flush();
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
  RowWriter out(os);
  out.text("t,x,y,z,qx,qy,qz,qw,vx,vy,vz\n");
  for (const TrajectorySample& s : trajectory.samples()) {
    const Eigen::Quaterniond& q = s.attitude;
    out.number(s.t, kFullPrecision);
    for (double v : {s.position.x(), s.position.y(), s.position.z(), q.x(), q.y(), q.z(), q.w()})
      out.text(',').number(v, kFullPrecision);
    if (s.has_velocity) {
      for (double v : {s.velocity.x(), s.velocity.y(), s.velocity.z()})
        out.text(',').number(v, kFullPrecision);
      out.endRow();
    } else {
      out.text(",,,").endRow();
    }
  }
  out.flush();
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
  RowWriter out(os);
  out.text("metric,series,t,value\n");
  for (const NamedSeries& s : series) {
    for (std::size_t i = 0; i < s.values->size(); ++i) {
      out.text(s.metric).text(',').text(s.series).text(',');
      out.number(s.values->t[i], kMetricsPrecision).text(',');
      out.number(s.values->value[i], kMetricsPrecision).endRow();
    }
  }
  out.flush();
}

std::string toMetricsCsv(const std::vector<NamedSeries>& series) {
  std::ostringstream os;
  writeMetricsCsv(os, series);
  return os.str();
}

}  // namespace asv_evaluation
