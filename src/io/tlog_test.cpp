// .tlog files: what is written reads back (times big-endian before each frame, as
// QGroundControl writes them), a recording is a .part until closed, and a damaged or cut file
// gives its whole records and counts the rest.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mavoid/io/tlog.hpp"

namespace mavoid::io {
namespace {

namespace fs = std::filesystem;

// A MAVLink 2 frame's bytes: the header, `payload` bytes, a two-byte checksum (not checked here).
std::vector<std::uint8_t> frame_of(std::uint8_t payload, std::uint8_t fill) {
  std::vector<std::uint8_t> f{0xFD, payload, 0, 0, 1, 1, 1, 0, 0, 0};
  for (int i = 0; i < payload; ++i) f.push_back(fill);
  f.push_back(0xAB);
  f.push_back(0xCD);
  return f;
}

fs::path temp_dir(const char* name) {
  const fs::path d = fs::temp_directory_path() / (std::string("mavoid-tlog-") + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(Tlog, WhatIsWrittenReadsBackAndIsAPartUntilClosed) {
  const fs::path d = temp_dir("round");
  const std::string path = (d / "flight.tlog").string();
  std::string error;
  TlogWriter w(path, &error);
  ASSERT_EQ(error, "");
  const std::uint64_t t0 = 1766390400000000ull;  // 2025-12-22 08:00 UTC
  for (std::uint8_t i = 0; i < 20; ++i) w.write(t0 + i * 100000ull, frame_of(static_cast<std::uint8_t>(i * 7), i));
  EXPECT_TRUE(fs::exists(path + ".part"));
  EXPECT_FALSE(fs::exists(path)) << "not whole until closed";
  ASSERT_TRUE(w.close(&error)) << error;
  EXPECT_FALSE(fs::exists(path + ".part"));
  // The first 8 bytes are t0, big-endian.
  std::ifstream raw(path, std::ios::binary);
  std::uint8_t stamp[8];
  raw.read(reinterpret_cast<char*>(stamp), 8);
  std::uint64_t t = 0;
  for (std::uint8_t b : stamp) t = (t << 8) | b;
  EXPECT_EQ(t, t0);
  const TlogRead r = read_tlog(path);
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(r.records.size(), 20u);
  for (std::uint8_t i = 0; i < 20; ++i) {
    EXPECT_EQ(r.records[i].time_us, t0 + i * 100000ull);
    EXPECT_EQ(r.records[i].frame, frame_of(static_cast<std::uint8_t>(i * 7), i));
  }
  EXPECT_EQ(r.skipped_bytes, 0u);
  fs::remove_all(d);
}

TEST(Tlog, DamagedAndCutLogsGiveTheirWholeRecords) {
  std::vector<std::uint8_t> bytes{1, 2, 3};  // junk before the first record
  auto record = [&](std::uint64_t t, const std::vector<std::uint8_t>& f) {
    for (int i = 7; i >= 0; --i) bytes.push_back(static_cast<std::uint8_t>(t >> (8 * i)));
    bytes.insert(bytes.end(), f.begin(), f.end());
  };
  record(10, frame_of(5, 1));
  record(20, frame_of(9, 2));
  record(30, frame_of(40, 3));
  bytes.resize(bytes.size() - 10);  // the last record cut short
  const TlogRead r = parse_tlog(bytes);
  ASSERT_EQ(r.records.size(), 2u);
  EXPECT_EQ(r.records[1].time_us, 20u);
  EXPECT_GE(r.skipped_bytes, 3u);
  // Nothing but junk: no record, everything counted, no crash.
  const std::vector<std::uint8_t> junk(1000, 0x55);
  const TlogRead j = parse_tlog(junk);
  EXPECT_TRUE(j.records.empty());
  EXPECT_EQ(j.skipped_bytes, 1000u);
}

TEST(Tlog, AMissingFileOrFolderIsAnErrorNamingIt) {
  const TlogRead r = read_tlog("/nonexistent/flight.tlog");
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error.find("/nonexistent/flight.tlog"), std::string::npos);
  std::string error;
  TlogWriter w("/nonexistent/out.tlog", &error);
  EXPECT_NE(error.find("out.tlog.part"), std::string::npos);
  w.write(1, frame_of(1, 1));  // harmless
  EXPECT_FALSE(w.close());
}

}  // namespace
}  // namespace mavoid::io
