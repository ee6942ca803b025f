#include "asv_laser_assembler/file_io.h"

#include <asv_common/atomic_file.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace asv_laser_assembler {

void writeFileAtomically(const std::string& path, const std::string& contents) {
  try {
    asv_common::writeFileAtomically(path, contents);
  } catch (const asv_common::AtomicWriteError& e) {
    throw FileError(e.what());
  }
}

namespace {

const char* const kFieldNames = "x y z intensity t_offset origin_x origin_y origin_z";

std::string pointBytes(const Sweep& sweep) {
  return std::string(reinterpret_cast<const char*>(sweep.points.data()),
                     sweep.points.size() * sizeof(SweepPoint));
}

}  // namespace

void writeSweepPcd(const std::string& path, const Sweep& sweep) {
  std::ostringstream header;
  header << "# .PCD v0.7 - asv_laser_assembler sweep, start_time " << std::fixed << sweep.start_time
         << " s\n"
         << "VERSION 0.7\nFIELDS " << kFieldNames << "\nSIZE 4 4 4 4 4 4 4 4\n"
         << "TYPE F F F F F F F F\nCOUNT 1 1 1 1 1 1 1 1\nWIDTH " << sweep.points.size()
         << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << sweep.points.size()
         << "\nDATA binary\n";
  writeFileAtomically(path, header.str() + pointBytes(sweep));
}

void writeSweepPly(const std::string& path, const Sweep& sweep) {
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\ncomment asv_laser_assembler sweep start_time "
         << std::fixed << sweep.start_time << "\nelement vertex " << sweep.points.size() << "\n";
  std::istringstream names(kFieldNames);
  std::string name;
  while (names >> name) header << "property float " << name << "\n";
  header << "end_header\n";
  writeFileAtomically(path, header.str() + pointBytes(sweep));
}

Sweep readSweepPcd(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError("cannot open " + path);
  std::string line;
  std::size_t points = 0;
  bool fields_ok = false, binary = false;
  while (std::getline(in, line)) {
    if (line.rfind("FIELDS ", 0) == 0) fields_ok = line.substr(7) == kFieldNames;
    if (line.rfind("POINTS ", 0) == 0) points = std::stoul(line.substr(7));
    if (line.rfind("DATA ", 0) == 0) {
      binary = line == "DATA binary";
      break;
    }
  }
  if (!fields_ok || !binary) throw FileError(path + ": not an asv_laser_assembler binary PCD");
  Sweep sweep;
  sweep.points.resize(points);
  in.read(reinterpret_cast<char*>(sweep.points.data()),
          static_cast<std::streamsize>(points * sizeof(SweepPoint)));
  if (static_cast<std::size_t>(in.gcount()) != points * sizeof(SweepPoint)) {
    throw FileError(path + ": truncated point data");
  }
  return sweep;
}

Trajectory readTumTrajectory(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FileError("cannot open TUM trajectory " + path);
  Trajectory trajectory;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    double v[8];
    for (double& x : v) fields >> x;
    std::string extra;
    const bool parsed = static_cast<bool>(fields) && !(fields >> extra);
    const std::string where = path + ":" + std::to_string(line_number);
    if (!parsed) throw FileError(where + ": expected 8 numbers 't x y z qx qy qz qw'");
    for (double x : v) {
      if (!std::isfinite(x)) throw FileError(where + ": non-finite value");
    }
    TrajectorySample s;
    s.time = v[0];
    s.position = Eigen::Vector3d(v[1], v[2], v[3]);
    s.orientation = Eigen::Quaterniond(v[7], v[4], v[5], v[6]);
    if (std::abs(s.orientation.norm() - 1.0) > 1e-3)
      throw FileError(where + ": quaternion not unit");
    s.orientation.normalize();
    if (!trajectory.empty() && s.time <= trajectory.back().time) {
      throw FileError(where + ": time not increasing");
    }
    trajectory.push_back(s);
  }
  if (trajectory.empty()) throw FileError(path + ": no trajectory samples");
  return trajectory;
}

}  // namespace asv_laser_assembler
