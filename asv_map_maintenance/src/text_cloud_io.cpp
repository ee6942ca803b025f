#include "asv_map_maintenance/text_cloud_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace asv_map_maintenance {

TextCloud loadTextCloud(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open point cloud " + path);
  TextCloud cloud;
  std::string line;
  std::size_t line_no = 0;
  int columns = -1;
  while (std::getline(in, line)) {
    ++line_no;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    std::vector<double> values;
    std::string token;
    bool numeric = true;
    while (fields >> token) {
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);
      if (end == token.c_str() || *end != '\0') {
        numeric = false;
        break;
      }
      values.push_back(v);
    }
    if (values.empty() && numeric) continue;  // blank line
    if (!numeric) {
      if (line_no == 1) continue;  // header such as "x,y,z,nx,ny,nz"
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": not a number in '" + line +
                               "'");
    }
    if (columns < 0) columns = static_cast<int>(values.size());
    if ((columns != 3 && columns != 6) || static_cast<int>(values.size()) != columns) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": expected 3 or 6 columns " +
                               "consistently, got " + std::to_string(values.size()));
    }
    for (const double v : values) {
      if (!std::isfinite(v)) {
        throw std::runtime_error(path + ":" + std::to_string(line_no) + ": non-finite value");
      }
    }
    cloud.points.emplace_back(values[0], values[1], values[2]);
    if (columns == 6) cloud.normals.emplace_back(values[3], values[4], values[5]);
  }
  if (cloud.points.empty()) throw std::runtime_error("point cloud " + path + " holds no point");
  return cloud;
}

}  // namespace asv_map_maintenance
