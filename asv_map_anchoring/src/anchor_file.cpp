#include "asv_map_anchoring/anchor_file.h"

#include <asv_common/atomic_file.h>

#include <fcntl.h>
#include <unistd.h>

#include <Eigen/Cholesky>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

#include "asv_common/strict_config.h"

namespace asv_map_anchoring {

namespace {

constexpr const char* kFormat = "asv_map_anchor";
constexpr int kFormatVersion = 1;
constexpr const char* kChecksumKey = "checksum_fnv1a64:";

std::string fnv1a64Hex(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// Strings are written double-quoted; characters that would need escaping are refused instead.
bool plainString(const std::string& s) {
  for (char c : s)
    if (c == '"' || c == '\\' || c == '\n' || c == '\r' || static_cast<unsigned char>(c) < 0x20)
      return false;
  return !s.empty();
}

bool validSessionId(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ||
          c == ':'))
      return false;
  return true;
}

// Empty when valid, otherwise what is wrong.
std::string checkRecord(const AnchorRecord& r) {
  if (!plainString(r.map_file)) return "map_file must be a non-empty string without quotes";
  if (!plainString(r.frame_id)) return "frame_id must be a non-empty string without quotes";
  if (!plainString(r.datum)) return "datum must be a non-empty string without quotes";
  if (!r.anchor_m.allFinite()) return "anchor_m is not finite";
  const Eigen::Matrix3d& c = r.covariance_m2;
  if (!c.allFinite()) return "covariance_m2 is not finite";
  if ((c - c.transpose()).cwiseAbs().maxCoeff() > 1e-9 * std::max(1.0, c.cwiseAbs().maxCoeff()))
    return "covariance_m2 is not symmetric";
  Eigen::LLT<Eigen::Matrix3d> llt(c);
  if (llt.info() != Eigen::Success || c.diagonal().minCoeff() <= 0.0)
    return "covariance_m2 is not positive definite";
  if (r.sessions.empty()) return "sessions is empty (an anchor comes from at least one session)";
  std::set<std::string> seen;
  for (const std::string& s : r.sessions) {
    if (!validSessionId(s))
      return "session id '" + s + "' is not made of letters, digits, '_', '-', '.', ':'";
    if (!seen.insert(s).second) return "session id '" + s + "' appears twice";
  }
  return "";
}

}  // namespace

std::string anchorSidecarPath(const std::string& map_path) {
  return map_path + ".anchor.yaml";
}

std::string toAnchorYaml(const AnchorRecord& r) {
  const std::string problem = checkRecord(r);
  if (!problem.empty()) throw AnchorFileError("anchor record: " + problem);
  std::ostringstream os;
  os << std::setprecision(17);
  os << "# Anchor of the shore map " << r.map_file << " (asv_map_anchoring sidecar).\n"
     << "# anchor_m = map coordinates - true world (ENU of the datum) [m]; true = map - anchor_m.\n"
     << "# Checksummed: edit nothing by hand; regenerate with anchor_session.\n"
     << "format: " << kFormat << "\n"
     << "format_version: " << kFormatVersion << "\n"
     << "map_file: \"" << r.map_file << "\"\n"
     << "frame_id: \"" << r.frame_id << "\"\n"
     << "datum: \"" << r.datum << "\"\n"
     << "anchor_m: [" << r.anchor_m.x() << ", " << r.anchor_m.y() << ", " << r.anchor_m.z() << "]\n"
     << "covariance_m2: [";
  for (int i = 0; i < 9; ++i) os << (i ? ", " : "") << r.covariance_m2(i / 3, i % 3);
  os << "]  # row-major [m^2]\n"
     << "anchor_std_m: [" << std::sqrt(r.covariance_m2(0, 0)) << ", "
     << std::sqrt(r.covariance_m2(1, 1)) << ", " << std::sqrt(r.covariance_m2(2, 2))
     << "]  # [m] for reading; checked against covariance_m2\n"
     << "sessions: [";
  for (std::size_t i = 0; i < r.sessions.size(); ++i)
    os << (i ? ", " : "") << '"' << r.sessions[i] << '"';
  os << "]\n";
  const std::string payload = os.str();
  return payload + kChecksumKey + " \"" + fnv1a64Hex(payload) + "\"\n";
}

void writeFileAtomically(const std::string& path, const std::string& content) {
  try {
    asv_common::writeFileAtomically(path, content);
  } catch (const asv_common::AtomicWriteError& e) {
    throw AnchorFileError(e.what());
  }
}

void writeAnchorFile(const std::string& path, const AnchorRecord& record) {
  writeFileAtomically(path, toAnchorYaml(record));
}

AnchorRecord parseAnchorYaml(const std::string& text, const std::string& source) {
  const std::string where = source + ": ";
  const std::size_t key_pos = text.rfind(std::string("\n") + kChecksumKey);
  if (key_pos == std::string::npos)
    throw AnchorFileError(where + "no " + kChecksumKey +
                          " line: not an anchor file, or a truncated one");
  const std::string payload = text.substr(0, key_pos + 1);
  // The checksum first: a flipped bit anywhere is reported as what it is.
  std::string stored = text.substr(key_pos + 1 + std::strlen(kChecksumKey));
  stored.erase(0, stored.find_first_not_of(" \""));
  stored = stored.substr(0, stored.find_first_of("\"\n"));
  if (stored != fnv1a64Hex(payload))
    throw AnchorFileError(where + "checksum mismatch (file corrupted or edited by hand)");

  AnchorRecord r;
  std::string checksum;
  try {
    asv_common::StrictConfig c = asv_common::StrictConfig::fromString(text, source);
    const std::string format = c.getString("format", {kFormat});
    const int version = c.getInt("format_version", kFormatVersion, kFormatVersion);
    r.map_file = c.getString("map_file");
    r.frame_id = c.getString("frame_id");
    r.datum = c.getString("datum");
    const std::vector<double> a = c.getDoubleVector("anchor_m", 3);
    const std::vector<double> cov = c.getDoubleVector("covariance_m2", 9);
    const std::vector<double> stds = c.getDoubleVector("anchor_std_m", 3, 0.0);
    r.sessions = c.getStringVector("sessions");
    checksum = c.getString("checksum_fnv1a64");
    c.finish();
    (void)format;
    (void)version;
    r.anchor_m = Eigen::Vector3d(a[0], a[1], a[2]);
    for (int i = 0; i < 9; ++i) r.covariance_m2(i / 3, i % 3) = cov[i];
    for (int i = 0; i < 3; ++i)
      if (std::abs(stds[i] - std::sqrt(std::max(0.0, cov[4 * i]))) > 1e-9 * (1.0 + stds[i]))
        throw AnchorFileError(where + "anchor_std_m disagrees with covariance_m2");
  } catch (const asv_common::ConfigError& e) {
    throw AnchorFileError(std::string("corrupt anchor file: ") + e.what());
  }
  if (checksum != stored) throw AnchorFileError(where + "more than one checksum line");
  const std::string problem = checkRecord(r);
  if (!problem.empty()) throw AnchorFileError(where + problem);
  return r;
}

AnchorRecord readAnchorFile(const std::string& path, const std::string& expected_frame_id,
                            const std::string& expected_datum) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw AnchorFileError(path + ": cannot open anchor file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  AnchorRecord r = parseAnchorYaml(buffer.str(), path);
  if (r.frame_id != expected_frame_id)
    throw AnchorFileError(path + ": anchor is in frame '" + r.frame_id + "', expected '" +
                          expected_frame_id + "'");
  if (r.datum != expected_datum)
    throw AnchorFileError(path + ": anchor datum '" + r.datum + "' differs from the expected '" +
                          expected_datum + "'");
  return r;
}

}  // namespace asv_map_anchoring
