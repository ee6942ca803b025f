// process_bag's read-ahead and writer threads (src/async_bag_io.h): the bag's order, the same
// bytes as rosbag's own writes, the reader's exceptions after the messages before them, a
// consumer that stops early, and a write that fails on the writer's thread.
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <sys/resource.h>

#include <boost/make_shared.hpp>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "async_bag_io.h"

namespace {

using asv_headless::AsyncBagWriter;
using asv_headless::BagReadAhead;
using asv_headless::ReadMessage;

const std::string kDir = ::testing::TempDir();

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

nav_msgs::Odometry odometry(int i) {
  nav_msgs::Odometry odom;
  odom.header.seq = static_cast<std::uint32_t>(i);
  odom.header.stamp = ros::Time(100.0 + 0.01 * i);
  odom.header.frame_id = "map";
  odom.child_frame_id = "base_link";
  odom.pose.pose.position.x = i;
  return odom;
}

sensor_msgs::LaserScan scan(int i) {
  sensor_msgs::LaserScan s;
  s.header.seq = static_cast<std::uint32_t>(i);
  s.header.stamp = ros::Time(100.0 + 0.01 * i);
  s.ranges.assign(1081, static_cast<float>(i));
  return s;
}

// Odometry and scans interleaved, in the order written.
void writeMixedBag(rosbag::Bag* bag, int n) {
  for (int i = 0; i < n; ++i) {
    if (i % 3 == 0)
      bag->write("/scan", ros::Time(100.0 + 0.01 * i), scan(i));
    else
      bag->write("/odom", ros::Time(100.0 + 0.01 * i), odometry(i));
  }
}

const std::string& mixedBag() {
  static const std::string path = [] {
    const std::string p = kDir + "async_bag_io_mixed.bag";
    rosbag::Bag bag(p, rosbag::bagmode::Write);
    writeMixedBag(&bag, 3000);
    return p;
  }();
  return path;
}

// Scans as kind 1, odometry as kind 2; `throw_at`: the decoder throws at that message.
BagReadAhead::Decoder decoder(int throw_at = -1) {
  auto count = std::make_shared<int>(0);
  return [count, throw_at](const rosbag::MessageInstance& m) {
    if ((*count)++ == throw_at) throw std::runtime_error("message " + std::to_string(throw_at));
    ReadMessage r;
    r.time = m.getTime();
    if (m.getTopic() == "/scan") {
      r.kind = 1;
      r.message = m.instantiate<sensor_msgs::LaserScan>();
    } else {
      r.kind = 2;
      r.message = m.instantiate<nav_msgs::Odometry>();
    }
    r.bytes = m.size();
    return r;
  };
}

std::uint32_t seqOf(const ReadMessage& m) {
  if (m.kind == 1)
    return boost::static_pointer_cast<const sensor_msgs::LaserScan>(m.message)->header.seq;
  return boost::static_pointer_cast<const nav_msgs::Odometry>(m.message)->header.seq;
}

TEST(BagReadAhead, GivesEveryMessageInTheViewsOrder) {
  rosbag::Bag bag(mixedBag(), rosbag::bagmode::Read);
  rosbag::View view(bag);
  // A bound of a few scans: the reader waits for the consumer many times.
  BagReadAhead input(&view, decoder(), 40000);
  ReadMessage m;
  std::uint32_t expected = 0;
  while (input.next(&m)) {
    ASSERT_EQ(m.kind, expected % 3 == 0 ? 1 : 2);
    ASSERT_EQ(seqOf(m), expected);
    EXPECT_EQ(m.time, ros::Time(100.0 + 0.01 * expected));
    ++expected;
  }
  EXPECT_EQ(expected, 3000u);
  EXPECT_FALSE(input.next(&m));
}

TEST(BagReadAhead, RethrowsTheReadersErrorAfterTheMessagesBeforeIt) {
  rosbag::Bag bag(mixedBag(), rosbag::bagmode::Read);
  rosbag::View view(bag);
  BagReadAhead input(&view, decoder(1234), 40000);
  ReadMessage m;
  std::uint32_t taken = 0;
  try {
    while (input.next(&m)) ASSERT_EQ(seqOf(m), taken++);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "message 1234");
  }
  EXPECT_EQ(taken, 1234u);
}

TEST(BagReadAhead, AConsumerThatStopsEarlyStopsTheReader) {
  rosbag::Bag bag(mixedBag(), rosbag::bagmode::Read);
  rosbag::View view(bag);
  for (int stop_after : {0, 1, 500}) {
    BagReadAhead input(&view, decoder(), 20000);
    ReadMessage m;
    for (int i = 0; i < stop_after; ++i) ASSERT_TRUE(input.next(&m));
  }  // each destructor joins a reader waiting for room (a hang fails the test by its timeout)
  SUCCEED();
}

TEST(AsyncBagWriter, WritesTheBytesOfDirectWrites) {
  const std::string direct = kDir + "async_bag_io_direct.bag";
  const std::string queued = kDir + "async_bag_io_queued.bag";
  {
    rosbag::Bag bag(direct, rosbag::bagmode::Write);
    writeMixedBag(&bag, 3000);
  }
  std::unique_ptr<rosbag::Bag> bag(new rosbag::Bag(queued, rosbag::bagmode::Write));
  AsyncBagWriter writer(std::move(bag), 50000);
  for (int i = 0; i < 3000; ++i) {
    const ros::Time t(100.0 + 0.01 * i);
    if (i % 3 == 0)
      writer.write("/scan", t, boost::make_shared<const sensor_msgs::LaserScan>(scan(i)));
    else
      writer.write("/odom", t, boost::make_shared<const nav_msgs::Odometry>(odometry(i)));
  }
  writer.close();
  const std::string a = readFile(direct), b = readFile(queued);
  EXPECT_GT(a.size(), 3000u * 700u);
  EXPECT_TRUE(a == b) << "the queued bag differs (" << a.size() << " vs " << b.size() << " B)";
}

// The disk fills (as a file-size limit, SIGXFSZ ignored: EFBIG as ENOSPC would be): the failure
// and errno's text read on the writer's thread come out of a later write() or close().
TEST(AsyncBagWriter, AFailedWriteComesOutOfALaterCall) {
  struct rlimit before;
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &before), 0);
  auto* const old_handler = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit limited = before;
  limited.rlim_cur = 256 * 1024;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limited), 0);
  const std::string path = kDir + "async_bag_io_full.bag";
  std::string error;
  {
    std::unique_ptr<rosbag::Bag> bag(new rosbag::Bag(path, rosbag::bagmode::Write));
    AsyncBagWriter writer(std::move(bag), 50000);
    try {
      for (int i = 0; i < 3000; ++i)
        writer.write("/scan", ros::Time(100.0 + i),
                     boost::make_shared<const sensor_msgs::LaserScan>(scan(i)));
      writer.close();
    } catch (const AsyncBagWriter::WriteFailed& e) {
      error = e.what();
    }
    writer.abandon();  // joined, the bag released unclosed (its destructor would throw again)
    writer.abandon();  // twice is harmless, as the destructor after it
  }
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &before), 0);
  std::signal(SIGXFSZ, old_handler);
  std::remove(path.c_str());
  EXPECT_NE(error.find("File too large"), std::string::npos) << error;
}

}  // namespace
