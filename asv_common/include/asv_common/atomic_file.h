// One atomic file writer for every output of the stack (maps, trajectories, reports, anchors,
// fitted models): a temporary file next to the target (mkstemp), written in full, fsync'ed and
// renamed over the target, then the folder fsync'ed so the new name survives a power cut. A
// writer killed at any moment leaves the previous file intact; its temporary is removed by the
// next save of the same path.
#pragma once

#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>

namespace asv_common {

struct AtomicWriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Writes `content` to `path` atomically (see above). Throws AtomicWriteError naming the file
/// and the system's reason. The file is created 0644.
void writeFileAtomically(const std::string& path, const std::string& content);

/// The same, the content streamed by `write` into the temporary file (buffered), so a large
/// output (metrics.csv of a 2 h bag: hundreds of MB) never has to sit in memory as one string.
/// An exception thrown by `write` removes the temporary and propagates; the target is untouched.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace asv_common
