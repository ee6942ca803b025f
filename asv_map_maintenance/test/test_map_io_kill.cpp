// Persistence under abuse: a writer SIGKILLed at random moments of a large save never damages the
// previous map, and its orphaned temporary file neither breaks nor outlives the next save; every
// truncation and every single-bit flip of the header is refused with a message naming the problem.
#include "asv_map_maintenance/map_io.h"

#include <gtest/gtest.h>

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <thread>

using namespace asv_map_maintenance;

namespace {

// Version `version` of a map: positions, normals, probabilities and times fixed by the seed, the
// observation counts and sessions_seen by the version, so that a loaded file tells which save
// wrote it and can be compared with that save field by field.
PointMap versionedMap(std::size_t n, std::uint32_t version) {
  PointMap map{MapParams(), MapFilterParams()};
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-60.f, 60.f);
  std::uniform_real_distribution<float> prob(0.f, 1.f);
  for (std::size_t i = 0; i < n; ++i) {
    map.appendRaw({u(rng), u(rng), 0.1f * u(rng)},
                  Eigen::Vector3f(u(rng), u(rng), u(rng)).normalized(), prob(rng),
                  version * 1000u + static_cast<std::uint32_t>(i % 997), 1e9 + 0.25 * i,
                  1.5e9 + 0.5 * i);
  }
  map.metadata().frame_id = "map";
  map.metadata().datum_latitude_deg = 47.32023;
  map.metadata().datum_longitude_deg = 8.553017;
  map.metadata().datum_altitude_m = 406.0;
  map.metadata().sessions_seen = version;
  return map;
}

void setVersion(PointMap* map, std::uint32_t version) {
  auto& obs = map->observationsMutable();
  for (std::size_t i = 0; i < obs.size(); ++i) {
    obs[i] = version * 1000u + static_cast<std::uint32_t>(i % 997);
  }
  map->metadata().sessions_seen = version;
}

std::vector<std::string> temporariesIn(const std::string& dir, const std::string& prefix) {
  std::vector<std::string> names;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (const dirent* e = ::readdir(d)) {
      const std::string name = e->d_name;
      if (name.compare(0, prefix.size(), prefix) == 0) names.push_back(name);
    }
    ::closedir(d);
  }
  return names;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void writeAll(const std::string& path, const std::string& data) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << data;
}

// The problems loadMap names; a refusal must carry one of them.
const char* const kProblems[] = {"truncated",           "checksum mismatch",
                                 "no checksum line",    "not an asv_map_maintenance map",
                                 "unexpected fields",   "bad POINTS line",
                                 "DATA must be binary", "incomplete PCD header",
                                 "trailing bytes"};

std::string problemNamed(const std::string& message) {
  for (const char* p : kProblems) {
    if (message.find(p) != std::string::npos) return p;
  }
  return "";
}

}  // namespace

TEST(MapIoKill, WriterKilledMidSaveLeavesPreviousMapIntactAndNoLastingTemporary) {
  constexpr std::size_t kPoints = 250000;  // 12 MB file
  constexpr int kRounds = 10;
  char dir_template[] = "/tmp/asv_map_kill_XXXXXX";
  ASSERT_NE(::mkdtemp(dir_template), nullptr) << std::strerror(errno);
  const std::string dir = dir_template;
  const std::string path = dir + "/map.pcd";
  const std::string tmp_prefix = "map.pcd.tmp.";

  PointMap map = versionedMap(kPoints, 0);
  const auto t0 = std::chrono::steady_clock::now();
  saveMap(map, path);
  const double save_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[kill] one save of %zu points (%zu bytes): %.1f ms\n", kPoints, readAll(path).size(),
              save_ms);

  std::mt19937 rng(2024);
  std::uint32_t last_completed = 0;  // newest version known to be fully saved
  int kills_mid_write = 0, versions_saved_by_children = 0;
  std::map<std::string, int> outcomes;
  for (int round = 0; round < kRounds; ++round) {
    int report[2];
    ASSERT_EQ(::pipe(report), 0);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0) << std::strerror(errno);
    if (child == 0) {
      // Child: save newer versions back to back until killed, reporting each completed one.
      ::close(report[0]);
      for (std::uint32_t v = last_completed + 1;; ++v) {
        setVersion(&map, v);
        try {
          saveMap(map, path);
        } catch (const MapIoError&) {
          ::_exit(3);  // the parent sees an exit instead of the kill and fails
        }
        if (::write(report[1], &v, sizeof(v)) != static_cast<ssize_t>(sizeof(v))) ::_exit(4);
      }
    }
    ::close(report[1]);
    const std::string child_tmp_prefix = tmp_prefix + std::to_string(child) + ".";
    // Odd rounds kill just after the writer's temporary appears (inside the write); even rounds
    // at any moment of one to three saves.
    if (round % 2 == 1) {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
      while (temporariesIn(dir, child_tmp_prefix).empty() &&
             std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      std::this_thread::sleep_for(
          std::chrono::microseconds(std::uniform_int_distribution<int>(0, 2000)(rng)));
    } else {
      std::this_thread::sleep_for(std::chrono::microseconds(
          std::uniform_int_distribution<int>(0, static_cast<int>(3000.0 * save_ms))(rng)));
    }
    ASSERT_EQ(::kill(child, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
        << "the writer ended by itself (status " << status << "): a save failed";
    std::uint32_t v = 0, reported = last_completed;
    while (::read(report[0], &v, sizeof(v)) == static_cast<ssize_t>(sizeof(v))) reported = v;
    ::close(report[0]);
    versions_saved_by_children += static_cast<int>(reported - last_completed);
    const bool stray = !temporariesIn(dir, child_tmp_prefix).empty();
    kills_mid_write += stray;

    // The file on disk is a complete save: the last reported one, or the next if the kill came
    // between its rename and its report. Field by field equal to that version.
    std::unique_ptr<PointMap> loaded;
    try {
      loaded = loadMap(path, MapParams(), MapFilterParams(), &map.metadata());
    } catch (const MapIoError& e) {
      FAIL() << "round " << round << ": the map file was damaged by the kill: " << e.what();
    }
    const std::uint32_t on_disk = loaded->metadata().sessions_seen;
    ASSERT_TRUE(on_disk == reported || on_disk == reported + 1)
        << "round " << round << ": version " << on_disk << " on disk, " << reported << " reported";
    const PointMap expected = versionedMap(kPoints, on_disk);
    EXPECT_EQ(loaded->positions(), expected.positions());
    EXPECT_EQ(loaded->normals(), expected.normals());
    EXPECT_EQ(loaded->pDynamic(), expected.pDynamic());
    EXPECT_EQ(loaded->observations(), expected.observations());
    EXPECT_EQ(loaded->firstSeen(), expected.firstSeen());
    EXPECT_EQ(loaded->lastSeen(), expected.lastSeen());
    ++outcomes[std::string(stray ? "mid-write" : "outside write") +
               (on_disk == reported ? ", last reported version" : ", next version")];
    last_completed = on_disk;
  }
  for (const auto& o : outcomes) std::printf("[kill] %d kills %s\n", o.second, o.first.c_str());
  std::printf(
      "[kill] %d rounds, %d versions saved by the killed writers, %d kills left a temporary\n",
      kRounds, versions_saved_by_children, kills_mid_write);
  // The odd rounds kill inside the write: the test exercised what it claims.
  EXPECT_GE(kills_mid_write, kRounds / 2 - 1);
  EXPECT_GT(versions_saved_by_children, 0);  // saves kept succeeding next to the orphans

  // One more save succeeds next to the orphans and removes them (their writers are dead).
  setVersion(&map, last_completed + 1);
  saveMap(map, path);
  EXPECT_TRUE(temporariesIn(dir, tmp_prefix).empty());
  EXPECT_EQ(loadMap(path, MapParams(), MapFilterParams())->metadata().sessions_seen,
            last_completed + 1);
  std::remove(path.c_str());
  ::rmdir(dir.c_str());
}

TEST(MapIoKill, TemporaryOfALiveWriterIsLeftAlone) {
  char dir_template[] = "/tmp/asv_map_live_XXXXXX";
  ASSERT_NE(::mkdtemp(dir_template), nullptr);
  const std::string dir = dir_template;
  const std::string path = dir + "/map.pcd";
  // A temporary named after this (live) process and one after a process that cannot exist
  // (above the kernel's pid limit, so kill() answers ESRCH).
  const std::string live = path + ".tmp." + std::to_string(::getppid()) + ".abcdef";
  const std::string dead = path + ".tmp.999999999.abcdef";
  writeAll(live, "in progress");
  writeAll(dead, "orphan");
  saveMap(versionedMap(100, 1), path);
  EXPECT_TRUE(std::ifstream(live).good()) << "a live writer's temporary was removed";
  EXPECT_FALSE(std::ifstream(dead).good()) << "an orphaned temporary was kept";
  std::remove(live.c_str());
  std::remove(path.c_str());
  ::rmdir(dir.c_str());
}

// test_map_io.cpp cuts a file once in the payload and flips payload bits; here every cut and
// every bit of the header, each refused with a message that names the problem.
TEST(MapIoCorruption, EveryTruncationAndEveryHeaderBitFlipIsRefusedByName) {
  const PointMap map = versionedMap(20, 3);
  // Thousands of rewrites of one small file: in memory where the machine offers it (ext4 flushes
  // a file truncated and rewritten in place on close, which made this test wait on the disk).
  struct stat st;
  const std::string folder =
      ::stat("/dev/shm", &st) == 0 && S_ISDIR(st.st_mode) ? "/dev/shm/" : ::testing::TempDir();
  const std::string path = folder + "asv_map_corrupt_" + std::to_string(::getpid()) + ".pcd";
  saveMap(map, path);
  const std::string data = readAll(path);
  const std::size_t header_bytes = data.find("DATA binary\n") + std::strlen("DATA binary\n");
  ASSERT_LT(header_bytes, data.size());
  const std::string bad = path + ".bad";
  std::map<std::string, int> named;
  const auto refusal = [&](const std::string& content, const std::string& what) {
    writeAll(bad, content);
    try {
      loadMap(bad, MapParams(), MapFilterParams(), &map.metadata());
    } catch (const MapIoError& e) {
      const std::string problem = problemNamed(e.what());
      EXPECT_FALSE(problem.empty()) << what << ": unclear message: " << e.what();
      ++named[problem];
      return problem;
    }
    ADD_FAILURE() << what << ": accepted";
    return std::string();
  };
  for (std::size_t length = 0; length < data.size(); ++length) {
    const std::string problem = refusal(data.substr(0, length), "cut at " + std::to_string(length));
    // Once the header is complete the message says so exactly.
    if (length >= header_bytes) {
      EXPECT_EQ(problem, "truncated") << "cut at " << length;
    }
  }
  std::size_t flips = 0;
  for (std::size_t byte = 0; byte < header_bytes; ++byte) {
    for (int bit = 0; bit < 8; ++bit, ++flips) {
      std::string flipped = data;
      flipped[byte] = static_cast<char>(flipped[byte] ^ (1 << bit));
      refusal(flipped, "bit " + std::to_string(bit) + " of header byte " + std::to_string(byte));
    }
  }
  std::printf("[corruption] %zu cuts, %zu header bit flips (header %zu bytes); refused as:\n",
              data.size(), flips, header_bytes);
  for (const auto& n : named) std::printf("  %5d  %s\n", n.second, n.first.c_str());
  std::remove(path.c_str());
  std::remove(bad.c_str());
}
