// Persistence: exact round trip; truncated, bit-flipped and mismatched files refused with the
// in-memory map untouched; change report between two sessions with a known change.
#include "asv_map_maintenance/change_report.h"
#include "asv_map_maintenance/map_io.h"
#include "asv_map_maintenance/map_maintainer.h"
#include "asv_map_maintenance/text_cloud_io.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

using namespace asv_map_maintenance;

namespace {

std::string tempPath(const std::string& name) {
  return "/tmp/asv_map_maintenance_test_" + std::to_string(::getpid()) + "_" + name;
}

PointMap randomMap(std::size_t n, const MapMaintenanceParams& p) {
  PointMap map(p.map, p.map_filters);
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> u(-50.f, 50.f);
  std::uniform_real_distribution<float> prob(0.f, 1.f);
  for (std::size_t i = 0; i < n; ++i) {
    map.appendRaw({u(rng), u(rng), u(rng)}, Eigen::Vector3f(u(rng), u(rng), u(rng)).normalized(),
                  prob(rng), static_cast<std::uint32_t>(i * 7), 1e9 + 0.123456789 * i,
                  2e9 + 0.987654321 * i);
  }
  map.metadata().frame_id = "map";
  map.metadata().datum_latitude_deg = 47.32023;
  map.metadata().datum_longitude_deg = 8.553017;
  map.metadata().datum_altitude_m = 406.0;
  map.metadata().sessions_seen = 3;
  return map;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
void writeAll(const std::string& path, const std::string& data) {
  std::ofstream(path, std::ios::binary) << data;
}

}  // namespace

TEST(MapIo, RoundTripIsExact) {
  MapMaintenanceParams p;
  const PointMap map = randomMap(2000, p);
  const std::string path = tempPath("roundtrip.pcd");
  saveMap(map, path);
  const auto loaded = loadMap(path, p.map, p.map_filters, &map.metadata());
  ASSERT_EQ(loaded->size(), map.size());
  EXPECT_EQ(loaded->positions(), map.positions());
  EXPECT_EQ(loaded->normals(), map.normals());
  EXPECT_EQ(loaded->pDynamic(), map.pDynamic());
  EXPECT_EQ(loaded->observations(), map.observations());
  EXPECT_EQ(loaded->firstSeen(), map.firstSeen());
  EXPECT_EQ(loaded->lastSeen(), map.lastSeen());
  EXPECT_EQ(loaded->metadata().sessions_seen, 3u);
  EXPECT_EQ(loaded->metadata().datum_longitude_deg, 8.553017);
  EXPECT_EQ(loaded->indexedCount(), loaded->size());  // search structure ready
  // The header is a valid PCD header (PCL reads the '#' lines as comments).
  const std::string text = readAll(path);
  EXPECT_NE(text.find("\nFIELDS x y z normal_x"), std::string::npos);
  EXPECT_NE(text.find("\nDATA binary\n"), std::string::npos);
  std::remove(path.c_str());
}

TEST(MapIo, CorruptOrMismatchedFilesAreRefusedAndOldMapKept) {
  MapMaintenanceParams p;
  MapMaintainer maintainer(p);
  // The maintainer's current map: one sweep of the harbour.
  const Sweep sweep = asv_test::castSweep(asv_test::harbourScene(), {0.f, 0.f, 1.5f},
                                          {0.f, 0.f, 1.5f}, asv_test::ScanPattern(), 1.0);
  ASSERT_TRUE(maintainer.processSweep(sweep, Eigen::Isometry3d::Identity()).processed);
  const std::vector<Eigen::Vector3f> before = maintainer.map().positions();
  ASSERT_GT(before.size(), 1000u);

  const PointMap other = randomMap(500, p);
  const std::string good = tempPath("good.pcd");
  saveMap(other, good);
  const std::string data = readAll(good);
  const std::string bad = tempPath("bad.pcd");
  const auto expectRefused = [&](const std::string& content, const std::string& words) {
    writeAll(bad, content);
    try {
      maintainer.loadMap(bad);
      ADD_FAILURE() << "accepted a file that should be refused (" << words << ")";
    } catch (const MapIoError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
    EXPECT_EQ(maintainer.map().positions(), before);  // untouched
  };
  expectRefused(data.substr(0, data.size() - 100), "truncated");
  expectRefused(data.substr(0, 200), "");  // cut inside the header
  for (const std::size_t offset : {data.size() / 2, data.size() - 1, std::size_t(60)}) {
    std::string flipped = data;
    flipped[offset] = static_cast<char>(flipped[offset] ^ 0x10);
    expectRefused(flipped, offset == 60 ? "" : "checksum mismatch");
  }
  expectRefused(data + "x", "trailing");
  expectRefused("", "");
  // A map of another datum.
  PointMap elsewhere = randomMap(100, p);
  elsewhere.metadata().datum_latitude_deg = 46.0;
  saveMap(elsewhere, bad);
  expectRefused(readAll(bad), "datum");
  elsewhere.metadata().datum_latitude_deg = 47.32023;
  elsewhere.metadata().frame_id = "utm";
  saveMap(elsewhere, bad);
  expectRefused(readAll(bad), "frame");
  // A missing file.
  EXPECT_THROW(maintainer.loadMap(tempPath("does_not_exist.pcd")), MapIoError);
  EXPECT_EQ(maintainer.map().positions(), before);
  // And the valid file is taken.
  maintainer.loadMap(good);
  EXPECT_EQ(maintainer.map().positions(), other.positions());
  std::remove(good.c_str());
  std::remove(bad.c_str());
}

TEST(MapIo, AtomicWriteLeavesNoTemporaryAndReplacesWhole) {
  const std::string path = tempPath("atomic.txt");
  writeFileAtomically(path, "first version\n");
  writeFileAtomically(path, "second\n");
  EXPECT_EQ(readAll(path), "second\n");
  EXPECT_THROW(writeFileAtomically("/nonexistent_dir_asv/x.pcd", "x"), MapIoError);
  std::remove(path.c_str());
}

TEST(ChangeReport, FindsTheShedThatAppearedAndTheBoatThatLeft) {
  MapMaintenanceParams p;
  const asv_test::Box boat{{3.f, 3.5f, 0.f}, {5.f, 7.5f, 1.2f}};
  const asv_test::Box shed{{-3.f, 12.f, 0.f}, {0.f, 15.f, 2.5f}};
  asv_test::Scene first = asv_test::harbourScene();
  first.boxes.push_back(boat);
  asv_test::Scene second = asv_test::harbourScene();
  second.boxes.push_back(shed);
  const Eigen::Vector3f origin(-2.f, 5.f, 1.5f);
  const auto mapOf = [&](const asv_test::Scene& scene) {
    PointMap map(p.map, p.map_filters);
    map.addPoints(asv_test::castSweep(scene, origin, origin, asv_test::ScanPattern(), 0.0).points,
                  0.0, 0.1);  // as if confirmed static
    map.rebuildIndex();
    return map;
  };
  const PointMap before = mapOf(first);
  const PointMap after = mapOf(second);
  const ChangeReport report = compareSessions(before, after, p.map.change_voxel_m, 30);
  const std::string yaml = changeReportToYaml(report);
  std::printf("%s", yaml.c_str());
  ASSERT_FALSE(report.appeared.empty());
  ASSERT_FALSE(report.vanished.empty());
  // One appeared cluster is the shed's visible faces, one vanished cluster the boat's. (Ground
  // that the boat hid in the first session also appears: newly observed structure.)
  const auto matches = [](const std::vector<ChangeCluster>& clusters, const asv_test::Box& box) {
    for (const auto& c : clusters) {
      const Eigen::Vector3d center = 0.5 * (box.min + box.max).cast<double>();
      if (c.points > 100 && (c.min_m.array() >= box.min.cast<double>().array() - 0.6).all() &&
          (c.max_m.array() <= box.max.cast<double>().array() + 0.6).all() &&
          (c.centroid_m - center).norm() < 2.0) {
        return true;
      }
    }
    return false;
  };
  EXPECT_TRUE(matches(report.appeared, shed));
  EXPECT_TRUE(matches(report.vanished, boat));
  EXPECT_FALSE(matches(report.vanished, shed));
  EXPECT_FALSE(matches(report.appeared, boat));
  // Identical sessions: no change at all.
  const ChangeReport none = compareSessions(before, before, p.map.change_voxel_m, 1);
  EXPECT_TRUE(none.appeared.empty());
  EXPECT_TRUE(none.vanished.empty());
}

TEST(TextCloud, ReadsBothLayoutsAndRefusesCorruptLines) {
  const std::string path = tempPath("cloud.csv");
  writeAll(path, "x,y,z,nx,ny,nz\n1 , 2 , 3 , 0,0,1\n4,5,6,1,0,0\n");
  TextCloud c = loadTextCloud(path);
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.points[1], Eigen::Vector3f(4.f, 5.f, 6.f));
  EXPECT_EQ(c.normals[0], Eigen::Vector3f(0.f, 0.f, 1.f));
  writeAll(path, "   1.5e+00   2.0e+00  -3.0e+00\n   4 5 6\n");
  c = loadTextCloud(path);
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_TRUE(c.normals.empty());
  EXPECT_EQ(c.points[0], Eigen::Vector3f(1.5f, 2.f, -3.f));
  const auto refused = [&](const std::string& text, const std::string& words) {
    writeAll(path, text);
    try {
      loadTextCloud(path);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  refused("1 2 3\n4 5 x\n", ":2: not a number");
  refused("1 2 3\n4 5 6 7 8 9\n", "columns");
  refused("1 2 nan\n", "non-finite");
  refused("", "no point");
  std::remove(path.c_str());
  EXPECT_THROW(loadTextCloud(path), std::runtime_error);  // missing file
}

TEST(MapIo, PointCountThatWrapsTheSizeIsRefused) {
  // Found by fuzz/fuzz_map_io: POINTS = 2^60 + 2 made points * 48 wrap to 96 bytes, so the size
  // check passed and the rows were read past the end of the file. Its checksum is valid.
  const std::string rows(
      "\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000"
      "\200\077\000\000\000\077\001\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000"
      "\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000\000"
      "\000\000\000\000\200\077\000\000\000\077\001\000\000\000\000\000\000\000\000\000\000\000"
      "\000\000\000\000\000\000\000\000",
      96);
  const std::string path = ::testing::TempDir() + "asv_map_points_overflow.pcd";
  {
    std::ofstream out(path, std::ios::binary);
    out << "# asv_map_format 1\n# pad " << std::string(199, 'x') << "\n"
        << "# checksum_fnv1a64 1c45de93fcb6ca42\n"
        << "FIELDS x y z normal_x normal_y normal_z p_dynamic observations first_seen last_seen\n"
        << "POINTS 1152921504606846978\nDATA binary\n"
        << rows;
  }
  EXPECT_THROW(loadMap(path, MapParams(), MapFilterParams(), nullptr), MapIoError);
}
