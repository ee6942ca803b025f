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
                  2e9 + 0.987654321 * i,
                  PointEvidence{1.f + 9.f * prob(rng), 5.f * prob(rng), 3.f * prob(rng), 0.f});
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
  for (std::size_t i = 0; i < map.size(); ++i) {
    ASSERT_EQ(loaded->evidence()[i].hits, map.evidence()[i].hits) << i;
    ASSERT_EQ(loaded->evidence()[i].misses, map.evidence()[i].misses) << i;
    ASSERT_EQ(loaded->evidence()[i].miss_run, map.evidence()[i].miss_run) << i;
  }
  EXPECT_EQ(loaded->metadata().sessions_seen, 3u);
  EXPECT_EQ(loaded->metadata().datum_longitude_deg, 8.553017);
  EXPECT_EQ(loaded->indexedCount(), loaded->size());  // search structure ready
  // The header is a valid PCD header (PCL reads the '#' lines as comments).
  const std::string text = readAll(path);
  EXPECT_NE(text.find("\nFIELDS x y z normal_x"), std::string::npos);
  EXPECT_NE(text.find("\nDATA binary\n"), std::string::npos);
  std::remove(path.c_str());
}

// A map written before the persistence rule (format 1, no hit/miss record) still loads: each
// point's confirmations become its hits, with no misses.
TEST(MapIo, FormatOneMapsLoadWithTheirConfirmationsAsHits) {
  const std::string meta = "# asv_map_format 1\n# frame_id map\n# sessions_seen 2\n";
  std::string body =
      "VERSION 0.7\nFIELDS x y z normal_x normal_y normal_z p_dynamic observations first_seen "
      "last_seen\nSIZE 4 4 4 4 4 4 4 4 8 8\nTYPE F F F F F F F U F F\nCOUNT 1 1 1 1 1 1 1 1 1 "
      "1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA binary\n";
  const auto put = [&body](const auto& v) {
    body.append(reinterpret_cast<const char*>(&v), sizeof(v));
  };
  for (const std::uint32_t observations : {0u, 6u}) {
    for (const float c : {1.f, 2.f, 3.f, 0.f, 0.f, 1.f, 0.2f}) put(c);
    put(observations);
    put(10.0);
    put(20.0);
  }
  char checksum[17];
  std::snprintf(checksum, sizeof(checksum), "%016llx",
                static_cast<unsigned long long>(
                    fnv1a64(body.data(), body.size(), fnv1a64(meta.data(), meta.size()))));
  const std::string path = tempPath("format1.pcd");
  writeFileAtomically(path, meta + "# checksum_fnv1a64 " + checksum + "\n" + body);
  MapMaintenanceParams p;
  const auto loaded = loadMap(path, p.map, p.map_filters, nullptr);
  ASSERT_EQ(loaded->size(), 2u);
  EXPECT_EQ(loaded->pDynamic()[1], 0.2f);
  EXPECT_EQ(loaded->evidence()[0].hits, 1.f);  // at least the sweep that created it
  EXPECT_EQ(loaded->evidence()[1].hits, 6.f);
  EXPECT_EQ(loaded->evidence()[1].misses, 0.f);
  EXPECT_EQ(loaded->evidence()[1].miss_run, 0.f);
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

// A user's own prior map: PCL writes x y z (often with intensity or rgb, NaN rows in organised
// clouds), ascii or binary. It is imported in the configured frame, every point unknown.
TEST(MapIo, ForeignXyzCloudsAreImportedAsUnknownPoints) {
  MapMaintenanceParams p;
  // A 10 m x 10 m wall at x = 5 sampled every 0.2 m (thinning at 0.1 m keeps every point).
  std::vector<Eigen::Vector3f> wall;
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 50; ++j) wall.emplace_back(5.f, -5.f + 0.2f * i, 0.2f * j);
  const std::string ascii = tempPath("foreign_ascii.pcd");
  {
    std::ofstream out(ascii);
    out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n"
        << "TYPE F F F\nCOUNT 1 1 1\nWIDTH " << wall.size() + 1 << "\nHEIGHT 1\n"
        << "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << wall.size() + 1 << "\nDATA ascii\n";
    for (const auto& q : wall) out << q.x() << ' ' << q.y() << ' ' << q.z() << '\n';
    out << "nan nan nan\n";
  }
  const std::string binary = tempPath("foreign_binary.pcd");
  {
    std::string body =
        "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
        "WIDTH " +
        std::to_string(wall.size()) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
        std::to_string(wall.size()) + "\nDATA binary\n";
    for (const auto& q : wall) {
      const float row[4] = {q.x(), q.y(), q.z(), 100.f};
      body.append(reinterpret_cast<const char*>(row), sizeof(row));
    }
    std::ofstream(binary, std::ios::binary) << body;
  }
  for (const std::string& path : {ascii, binary}) {
    ASSERT_TRUE(isForeignPointCloud(path));
    MapMaintainer mm(p);
    ASSERT_NO_THROW(mm.loadMap(path)) << path;
    const PointMap& map = mm.map();
    EXPECT_EQ(map.size(), wall.size()) << path;
    EXPECT_EQ(map.metadata().frame_id, p.frame.frame_id);
    EXPECT_EQ(map.metadata().sessions_seen, 1u);
    EXPECT_TRUE(mm.relocalizing());  // another session's map: the place must be found first
    for (std::size_t i = 0; i < map.size(); ++i) {
      ASSERT_FLOAT_EQ(map.pDynamic()[i], static_cast<float>(p.dynamic.prior_dynamic));
      ASSERT_NEAR(map.positions()[i].x(), 5.f, 1e-6f);
      ASSERT_NEAR(std::abs(map.normals()[i].x()), 1.f, 1e-3f);  // the wall's normal
    }
  }
  // A map written by saveMap is not foreign; compressed or xyz-less clouds are refused by name.
  const std::string own = tempPath("own.pcd");
  saveMap(randomMap(10, p), own);
  EXPECT_FALSE(isForeignPointCloud(own));
  const std::string compressed = tempPath("foreign_compressed.pcd");
  std::ofstream(compressed) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                               "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary_compressed\n";
  const std::string no_z = tempPath("foreign_no_z.pcd");
  std::ofstream(no_z) << "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\n"
                         "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n";
  const MapMetadata md;
  for (const auto& bad : {std::make_pair(compressed, std::string("binary_compressed")),
                          std::make_pair(no_z, std::string("x y z"))}) {
    try {
      importPointCloud(bad.first, p.map, p.map_filters, md, 0.5);
      ADD_FAILURE() << bad.first << " was imported";
    } catch (const MapIoError& e) {
      EXPECT_NE(std::string(e.what()).find(bad.second), std::string::npos) << e.what();
    }
  }
  for (const std::string& path : {ascii, binary, own, compressed, no_z}) std::remove(path.c_str());
}
