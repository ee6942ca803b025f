// The wording of a bag that cannot be read, in one place for every command that reads bags.
#pragma once

#include <string>

namespace asv_common {

/// "<what> <path>: <cause>", and when the cause is what rosbag says of a bag without a complete
/// index (a recording cut short: the recorder killed, the disk full, a copy interrupted), how to
/// rebuild it: `rosbag reindex` keeps the original as <name>.orig.bag.
inline std::string bagReadError(const std::string& what, const std::string& path,
                                const std::string& cause) {
  std::string text = what + " " + path + ": " + cause;
  const bool cut_short = cause.find("unindexed") != std::string::npos ||
                         cause.find("reading from file") != std::string::npos ||
                         cause.find("index") != std::string::npos;
  if (cut_short) {
    text += " (the bag looks cut short, e.g. a recording killed part way: `rosbag reindex " + path +
            "` rebuilds its index, keeping the original as .orig.bag; then run again)";
  }
  return text;
}

}  // namespace asv_common
