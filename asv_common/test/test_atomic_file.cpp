// The one atomic writer: content in place, overwrites whole, a clear error naming the file for an
// unusable folder, and a dead writer's temporary removed by the next save (a live one's kept).
#include "asv_common/atomic_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool exists(const std::string& path) {
  return ::access(path.c_str(), F_OK) == 0;
}

}  // namespace

TEST(AtomicFile, WritesOverwritesAndCleansUpAfterDeadWriters) {
  const std::string path =
      ::testing::TempDir() + "asv_atomic_file_" + std::to_string(::getpid()) + ".txt";
  asv_common::writeFileAtomically(path, std::string("first\0binary", 12));
  EXPECT_EQ(readFile(path), std::string("first\0binary", 12));
  asv_common::writeFileAtomically(path, "second");
  EXPECT_EQ(readFile(path), "second");
  // A writer SIGKILLed mid-save left its temporary (pid 999999999 does not exist); one of this
  // live process stays.
  const std::string dead = path + ".tmp.999999999.abcdef";
  const std::string live = path + ".tmp." + std::to_string(::getpid()) + ".ghijkl";
  std::ofstream(dead) << "partial";
  std::ofstream(live) << "in progress";
  asv_common::writeFileAtomically(path, "third");
  EXPECT_EQ(readFile(path), "third");
  EXPECT_FALSE(exists(dead));
  EXPECT_TRUE(exists(live));
  std::remove(live.c_str());
  std::remove(path.c_str());
}

TEST(AtomicFile, AnUnusableFolderIsAClearErrorNamingTheFile) {
  const std::string path = "/nonexistent_asv_folder/map.pcd";
  try {
    asv_common::writeFileAtomically(path, "x");
    FAIL() << "no error for " << path;
  } catch (const asv_common::AtomicWriteError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

// Streamed content (metrics.csv of a long bag): larger than the 1 MB buffer arrives whole; a
// writer that throws part way leaves the previous file and no temporary; a full disk is an error
// naming the temporary (the write error path is the one the string writer takes, tested by
// process_bag's full-disk test).
TEST(AtomicFile, StreamedContentArrivesWholeAndAFailureKeepsThePreviousFile) {
  const std::string dir = ::testing::TempDir() + "asv_atomic_stream_" + std::to_string(::getpid());
  ASSERT_EQ(::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str()), 0);
  const std::string path = dir + "/metrics.csv";
  std::string expected;
  for (int i = 0; i < 300000; ++i) expected += "e_pos,mbcf," + std::to_string(i) + ",0.5\n";
  ASSERT_GT(expected.size(), 3u << 20);
  asv_common::writeFileAtomically(path, [&](std::ostream& os) {
    for (int i = 0; i < 300000; ++i) os << "e_pos,mbcf," << i << ",0.5\n";
  });
  EXPECT_EQ(readFile(path), expected);
  EXPECT_THROW(asv_common::writeFileAtomically(path,
                                               [](std::ostream& os) {
                                                 os << "half a file";
                                                 throw std::runtime_error("evaluation failed");
                                               }),
               std::runtime_error);
  EXPECT_EQ(readFile(path), expected);
  EXPECT_EQ(::system(("test $(ls " + dir + " | wc -l) -eq 1").c_str()), 0) << "a temporary left";
}
