// libFuzzer target: asv_map_maintenance::loadMap on arbitrary file contents.
//
// The bytes are written to a temporary file and loaded. loadMap may only throw MapIoError.
// When the first byte is odd, the harness rewrites the "# checksum_fnv1a64" line with the correct
// checksum first, so that the fuzzer gets past the checksum test into the point decoding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "asv_map_maintenance/map_io.h"

namespace {

std::string tempPath() {
  static std::string path;
  if (path.empty()) {
    char name[] = "/tmp/fuzz_map_io.XXXXXX";
    const int fd = mkstemp(name);
    if (fd < 0) std::abort();
    close(fd);
    path = name;
  }
  return path;
}

std::string hex64(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

// Recomputes the checksum the way saveMap does: FNV-1a over every byte but the checksum line.
std::string fixChecksum(const std::string& data) {
  const std::string key = "# checksum_fnv1a64 ";
  const std::size_t begin = data.find(key);
  if (begin == std::string::npos || (begin != 0 && data[begin - 1] != '\n')) return data;
  const std::size_t eol = data.find('\n', begin);
  if (eol == std::string::npos) return data;
  const std::string before = data.substr(0, begin);
  const std::string after = data.substr(eol + 1);
  std::uint64_t h = asv_map_maintenance::fnv1a64(before.data(), before.size());
  h = asv_map_maintenance::fnv1a64(after.data(), after.size(), h);
  return before + key + hex64(h) + "\n" + after;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const bool fix = data[0] & 1;
  const bool with_expected = data[0] & 2;
  std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  if (fix) text = fixChecksum(text);
  const std::string path = tempPath();
  {
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) std::abort();
    if (!text.empty() && std::fwrite(text.data(), 1, text.size(), f) != text.size()) std::abort();
    std::fclose(f);
  }
  asv_map_maintenance::MapParams map_params;
  asv_map_maintenance::MapFilterParams filter_params;
  asv_map_maintenance::MapMetadata expected;
  try {
    auto map = asv_map_maintenance::loadMap(path, map_params, filter_params,
                                            with_expected ? &expected : nullptr);
    // Touch the result so that a bogus map is noticed by the sanitizers.
    volatile std::size_t n = map->size();
    (void)n;
    if (!map->empty()) {
      auto near = map->indicesWithin(map->positions()[0], 1.0);
      (void)near;
    }
  } catch (const asv_map_maintenance::MapIoError&) {
  }
  return 0;
}
