#include "asv_map_maintenance/map_io.h"

#include <asv_common/atomic_file.h>

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace asv_map_maintenance {

namespace {

// Format 2 adds the persistence rule's record (PointEvidence); format 1 files still load, each
// point's record rebuilt from its confirmations (observations hits, no misses).
constexpr int kFormatVersion = 2;
const char* const kFieldsV1 =
    "x y z normal_x normal_y normal_z p_dynamic observations first_seen last_seen";
const char* const kFields =
    "x y z normal_x normal_y normal_z p_dynamic observations first_seen last_seen hits misses "
    "miss_run";
constexpr std::size_t kRowBytesV1 = 7 * 4 + 4 + 2 * 8;
constexpr std::size_t kRowBytes = kRowBytesV1 + 3 * 4;
const char* const kChecksumKey = "# checksum_fnv1a64 ";

std::string hex64(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

template <typename T>
void put(std::string* out, const T& v) {
  out->append(reinterpret_cast<const char*>(&v), sizeof(T));
}

template <typename T>
T get(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

}  // namespace

std::uint64_t fnv1a64(const char* data, std::size_t size, std::uint64_t seed) {
  std::uint64_t h = seed;
  for (std::size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  try {
    asv_common::writeFileAtomically(path, text);
  } catch (const asv_common::AtomicWriteError& e) {
    throw MapIoError(e.what());
  }
}

void saveMap(const PointMap& map, const std::string& path, const std::vector<std::size_t>* subset) {
  const std::size_t n = subset ? subset->size() : map.size();
  const MapMetadata& md = map.metadata();
  std::ostringstream meta;
  meta << std::setprecision(17);
  meta << "# .PCD v0.7 - asv_map_maintenance point map\n"
       << "# asv_map_format " << kFormatVersion << "\n"
       << "# frame_id " << md.frame_id << "\n"
       << "# datum_latitude_deg " << md.datum_latitude_deg << "\n"
       << "# datum_longitude_deg " << md.datum_longitude_deg << "\n"
       << "# datum_altitude_m " << md.datum_altitude_m << "\n"
       << "# sessions_seen " << md.sessions_seen << "\n";
  std::ostringstream header;
  header << "VERSION 0.7\nFIELDS " << kFields << "\nSIZE 4 4 4 4 4 4 4 4 8 8 4 4 4\n"
         << "TYPE F F F F F F F U F F F F F\nCOUNT 1 1 1 1 1 1 1 1 1 1 1 1 1\nWIDTH " << n
         << "\nHEIGHT 1\n"
         << "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << "\nDATA binary\n";
  std::string body = header.str();
  body.reserve(body.size() + n * kRowBytes);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = subset ? (*subset)[k] : k;
    if (i >= map.size()) throw MapIoError("saveMap: subset index out of range");
    for (int a = 0; a < 3; ++a) put(&body, map.positions()[i][a]);
    for (int a = 0; a < 3; ++a) put(&body, map.normals()[i][a]);
    put(&body, map.pDynamic()[i]);
    put(&body, map.observations()[i]);
    put(&body, map.firstSeen()[i]);
    put(&body, map.lastSeen()[i]);
    const PointEvidence& e = map.evidence()[i];
    put(&body, e.hits);
    put(&body, e.misses);
    put(&body, e.miss_run);
  }
  const std::string meta_text = meta.str();
  std::uint64_t h = fnv1a64(meta_text.data(), meta_text.size());
  h = fnv1a64(body.data(), body.size(), h);
  writeFileAtomically(path, meta_text + kChecksumKey + hex64(h) + "\n" + body);
}

std::unique_ptr<PointMap> loadMap(const std::string& path, const MapParams& map_params,
                                  const MapFilterParams& filter_params,
                                  const MapMetadata* expected) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapIoError("cannot open map file " + path);
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string where = "map file " + path + ": ";

  // Header: comment lines, then PCD keys up to "DATA binary".
  std::size_t pos = 0;
  std::size_t checksum_begin = std::string::npos, checksum_end = 0;
  MapMetadata md;
  int format = -1;
  std::size_t points = 0;
  bool have_points = false, have_data = false;
  std::string fields_line;
  while (pos < data.size()) {
    const std::size_t eol = data.find('\n', pos);
    if (eol == std::string::npos) throw MapIoError(where + "truncated header");
    const std::string line = data.substr(pos, eol - pos);
    const std::size_t line_begin = pos;
    pos = eol + 1;
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "#") {
      std::string name;
      ls >> name;
      if (name == "asv_map_format")
        ls >> format;
      else if (name == "frame_id")
        ls >> md.frame_id;
      else if (name == "datum_latitude_deg")
        ls >> md.datum_latitude_deg;
      else if (name == "datum_longitude_deg")
        ls >> md.datum_longitude_deg;
      else if (name == "datum_altitude_m")
        ls >> md.datum_altitude_m;
      else if (name == "sessions_seen")
        ls >> md.sessions_seen;
      else if (name == "checksum_fnv1a64") {
        checksum_begin = line_begin;
        checksum_end = pos;
      }
      continue;
    }
    if (key == "FIELDS") {
      fields_line = line;
    } else if (key == "POINTS") {
      long long v = -1;
      ls >> v;
      if (!ls || v < 0) throw MapIoError(where + "bad POINTS line");
      points = static_cast<std::size_t>(v);
      have_points = true;
    } else if (key == "DATA") {
      std::string kind;
      ls >> kind;
      if (kind != "binary") throw MapIoError(where + "DATA must be binary, got '" + kind + "'");
      have_data = true;
      break;
    }
  }
  if (!have_data) {
    throw MapIoError(where + "truncated header: " + std::to_string(data.size()) +
                     " bytes without a 'DATA binary' line (cut short, or not a map file)");
  }
  if (format != kFormatVersion && format != 1) {
    throw MapIoError(where + "not an asv_map_maintenance map of format 1 or " +
                     std::to_string(kFormatVersion) + " (found " + std::to_string(format) + ")");
  }
  const bool with_evidence = format == kFormatVersion;
  const std::size_t row_bytes = with_evidence ? kRowBytes : kRowBytesV1;
  const bool have_fields = !fields_line.empty();
  if (have_fields && fields_line != std::string("FIELDS ") + (with_evidence ? kFields : kFieldsV1))
    throw MapIoError(where + "unexpected fields '" + fields_line + "'");
  if (checksum_begin == std::string::npos) throw MapIoError(where + "no checksum line");
  if (!have_fields || !have_points) {
    throw MapIoError(where + "incomplete PCD header (no " + (have_fields ? "POINTS" : "FIELDS") +
                     " line)");
  }
  const std::size_t found_bytes = data.size() - pos;
  // Compare before multiplying: a POINTS count near 2^64 / 48 would wrap the product (found by
  // fuzz/fuzz_map_io) and let the rows be read past the end of the data.
  if (points > found_bytes / row_bytes + 1) {
    throw MapIoError(where + "truncated: " + std::to_string(points) + " points announced, " +
                     std::to_string(found_bytes) + " bytes of data found");
  }
  const std::size_t expected_bytes = points * row_bytes;
  if (found_bytes < expected_bytes) {
    throw MapIoError(where + "truncated: " + std::to_string(points) + " points need " +
                     std::to_string(expected_bytes) + " bytes of data, found " +
                     std::to_string(found_bytes));
  }
  if (found_bytes > expected_bytes) {
    throw MapIoError(where + std::to_string(found_bytes - expected_bytes) + " trailing bytes");
  }
  const std::string stored =
      data.substr(checksum_begin + std::strlen(kChecksumKey),
                  checksum_end - checksum_begin - std::strlen(kChecksumKey) - 1);
  std::uint64_t h = fnv1a64(data.data(), checksum_begin);
  h = fnv1a64(data.data() + checksum_end, data.size() - checksum_end, h);
  if (stored != hex64(h)) {
    throw MapIoError(where + "checksum mismatch (stored " + stored + ", computed " + hex64(h) +
                     "): the file is corrupt");
  }
  if (expected) {
    if (md.frame_id != expected->frame_id) {
      throw MapIoError(where + "frame '" + md.frame_id + "' does not match the expected '" +
                       expected->frame_id + "'");
    }
    if (std::fabs(md.datum_latitude_deg - expected->datum_latitude_deg) > 1e-9 ||
        std::fabs(md.datum_longitude_deg - expected->datum_longitude_deg) > 1e-9 ||
        std::fabs(md.datum_altitude_m - expected->datum_altitude_m) > 1e-3) {
      std::ostringstream msg;
      msg << std::setprecision(10) << where << "datum " << md.datum_latitude_deg << ", "
          << md.datum_longitude_deg << ", " << md.datum_altitude_m
          << " does not match the expected " << expected->datum_latitude_deg << ", "
          << expected->datum_longitude_deg << ", " << expected->datum_altitude_m;
      throw MapIoError(msg.str());
    }
  }
  auto map = std::unique_ptr<PointMap>(new PointMap(map_params, filter_params));
  map->metadata() = md;
  map->reserve(points);
  const char* row = data.data() + pos;
  for (std::size_t k = 0; k < points; ++k, row += row_bytes) {
    const Eigen::Vector3f p(get<float>(row), get<float>(row + 4), get<float>(row + 8));
    const Eigen::Vector3f n(get<float>(row + 12), get<float>(row + 16), get<float>(row + 20));
    const float p_dyn = get<float>(row + 24);
    if (!p.allFinite() || !(p_dyn >= 0.f && p_dyn <= 1.f)) {
      throw MapIoError(where + "point " + std::to_string(k) +
                       " has a non-finite position or a "
                       "probability outside [0, 1]");
    }
    const std::uint32_t observations = get<std::uint32_t>(row + 28);
    PointEvidence e;
    if (with_evidence) {
      e = PointEvidence{get<float>(row + 48), get<float>(row + 52), get<float>(row + 56)};
      if (!(e.hits >= 0.f && e.misses >= 0.f && e.miss_run >= 0.f) ||
          !std::isfinite(e.hits + e.misses + e.miss_run)) {
        throw MapIoError(where + "point " + std::to_string(k) +
                         " has a negative or non-finite hit/miss record");
      }
    } else {
      e.hits = static_cast<float>(std::max<std::uint32_t>(1u, observations));
    }
    map->appendRaw(p, n, p_dyn, observations, get<double>(row + 32), get<double>(row + 40), e);
  }
  map->rebuildIndex();
  return map;
}

namespace {

// The PCD header keys of a foreign cloud (PCL's layout: one row per point, fields in order).
struct PcdLayout {
  std::vector<std::string> fields;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  std::size_t points = 0;
  std::string data;  // ascii | binary | binary_compressed
  std::size_t data_offset = 0;
};

std::vector<std::string> words(std::istringstream* in) {
  std::vector<std::string> out;
  for (std::string w; *in >> w;) out.push_back(w);
  return out;
}

PcdLayout readPcdHeader(const std::string& data, const std::string& where) {
  PcdLayout l;
  std::size_t pos = 0;
  while (pos < data.size()) {
    const std::size_t eol = data.find('\n', pos);
    if (eol == std::string::npos) throw MapIoError(where + "truncated header");
    std::istringstream ls(data.substr(pos, eol - pos));
    pos = eol + 1;
    std::string key;
    ls >> key;
    if (key.empty() || key[0] == '#') continue;
    const std::vector<std::string> v = words(&ls);
    if (key == "FIELDS") {
      l.fields = v;
    } else if (key == "SIZE" || key == "COUNT") {
      for (const std::string& w : v)
        (key == "SIZE" ? l.sizes : l.counts).push_back(std::atoi(w.c_str()));
    } else if (key == "TYPE") {
      for (const std::string& w : v) l.types.push_back(w.empty() ? '?' : w[0]);
    } else if (key == "POINTS" && !v.empty()) {
      l.points = static_cast<std::size_t>(std::strtoull(v[0].c_str(), nullptr, 10));
    } else if (key == "DATA") {
      l.data = v.empty() ? "" : v[0];
      l.data_offset = pos;
      break;
    }
  }
  if (l.data.empty()) throw MapIoError(where + "no DATA line: not a PCD file");
  if (l.counts.empty()) l.counts.assign(l.fields.size(), 1);
  if (l.fields.empty() || l.sizes.size() != l.fields.size() || l.types.size() != l.fields.size() ||
      l.counts.size() != l.fields.size()) {
    throw MapIoError(where + "FIELDS, SIZE, TYPE and COUNT do not describe the same fields");
  }
  if (l.data != "ascii" && l.data != "binary") {
    throw MapIoError(where + "DATA " + l.data +
                     " is not supported: save the cloud as binary or ascii (PCL's "
                     "pcl_convert_pcd_ascii_binary)");
  }
  return l;
}

}  // namespace

bool isForeignPointCloud(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapIoError("cannot open map file " + path);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("# asv_map_format", 0) == 0) return false;
    if (line.rfind("DATA", 0) == 0) return true;
  }
  return false;  // no DATA line: not a PCD at all, loadMap says so
}

std::unique_ptr<PointMap> importPointCloud(const std::string& path, const MapParams& map_params,
                                           const MapFilterParams& filter_params,
                                           const MapMetadata& metadata, double prior_dynamic,
                                           std::size_t* skipped) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapIoError("cannot open point cloud " + path);
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string where = "point cloud " + path + ": ";
  const PcdLayout l = readPcdHeader(data, where);
  // Offsets (bytes, binary) and columns (ascii) of x, y, z.
  int column[3] = {-1, -1, -1};
  std::size_t offset[3] = {0, 0, 0};
  int bytes[3] = {4, 4, 4};
  std::size_t row_bytes = 0, row_columns = 0;
  for (std::size_t f = 0; f < l.fields.size(); ++f) {
    const int axis = l.fields[f] == "x" ? 0 : l.fields[f] == "y" ? 1 : l.fields[f] == "z" ? 2 : -1;
    if (axis >= 0) {
      if (l.types[f] != 'F' || (l.sizes[f] != 4 && l.sizes[f] != 8) || l.counts[f] != 1)
        throw MapIoError(where + "field " + l.fields[f] + " is not one float of 4 or 8 bytes");
      column[axis] = static_cast<int>(row_columns);
      offset[axis] = row_bytes;
      bytes[axis] = l.sizes[f];
    }
    row_bytes += static_cast<std::size_t>(l.sizes[f]) * static_cast<std::size_t>(l.counts[f]);
    row_columns += static_cast<std::size_t>(l.counts[f]);
  }
  if (column[0] < 0 || column[1] < 0 || column[2] < 0)
    throw MapIoError(where + "needs the fields x y z");
  std::vector<Eigen::Vector3f> points;
  std::size_t non_finite = 0;
  const auto keep = [&](const Eigen::Vector3d& p) {
    if (p.allFinite())
      points.push_back(p.cast<float>());
    else
      ++non_finite;
  };
  if (l.data == "binary") {
    if (row_bytes == 0 || (data.size() - l.data_offset) / row_bytes < l.points)
      throw MapIoError(where + "truncated: " + std::to_string(l.points) + " points announced");
    for (std::size_t k = 0; k < l.points; ++k) {
      const char* row = data.data() + l.data_offset + k * row_bytes;
      Eigen::Vector3d p;
      for (int a = 0; a < 3; ++a)
        p[a] = bytes[a] == 4 ? get<float>(row + offset[a]) : get<double>(row + offset[a]);
      keep(p);
    }
  } else {
    std::istringstream rows(data.substr(l.data_offset));
    std::string line;
    for (std::size_t k = 0; k < l.points; ++k) {
      if (!std::getline(rows, line))
        throw MapIoError(where + "truncated: " + std::to_string(k) + " of " +
                         std::to_string(l.points) + " points");
      std::istringstream cells(line);
      const std::vector<std::string> v = words(&cells);
      if (v.size() != row_columns)
        throw MapIoError(where + "point " + std::to_string(k) + " has " + std::to_string(v.size()) +
                         " values, the header " + std::to_string(row_columns));
      Eigen::Vector3d p;
      for (int a = 0; a < 3; ++a)
        p[a] = std::strtod(v[static_cast<std::size_t>(column[a])].c_str(), nullptr);
      keep(p);
    }
  }
  if (points.empty()) throw MapIoError(where + "no point with finite x y z");
  auto map = std::unique_ptr<PointMap>(new PointMap(map_params, filter_params));
  map->metadata() = metadata;
  map->metadata().sessions_seen = 1;  // whoever made it: one earlier view of the place
  map->addPoints(points, 0.0, prior_dynamic);
  map->rebuildIndex();
  if (skipped) *skipped = non_finite;
  return map;
}

}  // namespace asv_map_maintenance
