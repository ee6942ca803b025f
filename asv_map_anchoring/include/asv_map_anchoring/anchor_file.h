// The map's anchor: a sidecar YAML file next to the map (the map file itself belongs to
// asv_map_maintenance and is never rewritten here). For a map "<dir>/map.pcd" the anchor lives in
// "<dir>/map.pcd.anchor.yaml". It holds
//   anchor_m       a = map coordinates - true world (ENU of the datum) [m]; true = map - a,
//   covariance_m2  its 3x3 covariance [m^2], row-major,
//   frame_id, datum, map_file: what the coordinates refer to (checked on reading),
//   sessions       ids of the sessions fused so far (a session is never fused twice),
//   checksum_fnv1a64 over every byte before that line (truncation or hand edits are refused).
// Files are written atomically: temporary file in the same folder, fsync, rename.
#pragma once

#include <Eigen/Core>

#include <stdexcept>
#include <string>
#include <vector>

namespace asv_map_anchoring {

class AnchorFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct AnchorRecord {
  std::string map_file;  // basename of the map the anchor belongs to, e.g. "map.pcd"
  std::string frame_id;  // frame of the map's coordinates, e.g. "map"
  std::string datum;     // e.g. "ENU 47.32023 8.553017 406.0" (lat [deg], lon [deg], h [m])
  Eigen::Vector3d anchor_m = Eigen::Vector3d::Zero();           // [m]
  Eigen::Matrix3d covariance_m2 = Eigen::Matrix3d::Identity();  // [m^2]
  std::vector<std::string> sessions;
};

/// "<map_path>.anchor.yaml".
std::string anchorSidecarPath(const std::string& map_path);

/// YAML text of a record; throws AnchorFileError for a record that could not be read back
/// (non-finite numbers, covariance not symmetric positive definite, bad or duplicate ids).
std::string toAnchorYaml(const AnchorRecord& record);
void writeAnchorFile(const std::string& path, const AnchorRecord& record);

/// Parses and checks the text: checksum, format and version, every key present and known,
/// finite numbers, a symmetric positive-definite covariance, unique session ids. Throws
/// AnchorFileError naming `source_name` and the problem.
AnchorRecord parseAnchorYaml(const std::string& text, const std::string& source_name);

/// Reads a file and also refuses one whose frame_id or datum differs from the expected ones
/// (an anchor of another frame would silently shift the map).
AnchorRecord readAnchorFile(const std::string& path, const std::string& expected_frame_id,
                            const std::string& expected_datum);

/// Writes `content` to `path` atomically (temp file in the same folder, fsync, rename).
void writeFileAtomically(const std::string& path, const std::string& content);

}  // namespace asv_map_anchoring
