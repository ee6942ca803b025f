// Map persistence as binary PCD (readable by PCL: metadata lives in '#' comment lines).
//
// Fields: x y z normal_x normal_y normal_z p_dynamic observations first_seen last_seen. The
// comment lines carry the format version, frame, datum and sessions seen, and an FNV-1a 64-bit
// checksum over every other byte of the file. Writes are atomic (temp file in the same folder,
// fsync, rename, fsync of the folder): a writer killed at any moment leaves the previous file
// intact, and its orphaned "<name>.tmp.<pid>.*" file is removed by the next save of that name. A
// truncated, bit-flipped or mismatched file (other frame or datum) is refused with a MapIoError
// naming the problem; the caller's map is never touched.
#pragma once

#include "asv_map_maintenance/point_map.h"

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace asv_map_maintenance {

class MapIoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Writes the map (or only the points listed in `subset`) atomically. Throws MapIoError.
void saveMap(const PointMap& map, const std::string& path,
             const std::vector<std::size_t>* subset = nullptr);

/// Reads a map written by saveMap into a new PointMap (search structure built). When `expected`
/// is given, its frame and datum must match the file's. Throws MapIoError.
std::unique_ptr<PointMap> loadMap(const std::string& path, const MapParams& map_params,
                                  const MapFilterParams& filter_params,
                                  const MapMetadata* expected = nullptr);

/// True when `path` is a PCD file but not one written by saveMap (no "# asv_map_format" line
/// before its DATA line): a user's own cloud, for importPointCloud. Throws MapIoError when the
/// file cannot be read.
bool isForeignPointCloud(const std::string& path);

/// Reads any PCD with float fields x y z (DATA ascii or binary; other fields ignored; points with
/// a non-finite coordinate, as in organised clouds, skipped and counted in `skipped`) into a new
/// map with the given metadata: each point P(dynamic) = `prior_dynamic` (unknown), normals
/// computed, thinned to new_point_distance_m as sweeps are. Throws MapIoError naming the problem
/// (binary_compressed, missing or non-float x y z, truncated data, no finite point).
std::unique_ptr<PointMap> importPointCloud(const std::string& path, const MapParams& map_params,
                                           const MapFilterParams& filter_params,
                                           const MapMetadata& metadata, double prior_dynamic,
                                           std::size_t* skipped = nullptr);

/// Writes `text` to `path` atomically (temp + fsync + rename). Throws MapIoError.
void writeFileAtomically(const std::string& path, const std::string& text);

/// FNV-1a 64-bit hash.
std::uint64_t fnv1a64(const char* data, std::size_t size,
                      std::uint64_t seed = 14695981039346656037ull);

}  // namespace asv_map_maintenance
