// Input files are read bounded: no folder, device or pipe, nothing larger than its kind may be.
#include "mavoid/io/input_file.hpp"

#include <sys/stat.h>

#include <filesystem>

#include <gtest/gtest.h>

#include "mavoid/io/path_export.hpp"
#include "mavoid/io/scenario.hpp"
#include "mavoid/io/world_json.hpp"
#include "test_temp_dir.hpp"

namespace mavoid::io {
namespace {

using testing::TempDir;

TEST(InputFile, ReadsARegularFileWhole) {
  TempDir dir;
  dir.write("a.txt", std::string("abc\0def", 7));
  std::string text, error;
  ASSERT_TRUE(read_input_file(dir.file("a.txt"), 100, &text, &error)) << error;
  EXPECT_EQ(text, std::string("abc\0def", 7));
}

TEST(InputFile, RefusesFoldersDevicesPipesMissingAndOversizedFiles) {
  TempDir dir;
  ASSERT_EQ(::mkfifo(dir.file("pipe").c_str(), 0600), 0);
  dir.write("big.txt", std::string(101, 'x'));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {dir.path().string(), "is a folder"},      {"/dev/zero", "is a device"},
      {"/dev/urandom", "is a device"},           {dir.file("pipe"), "is a device, pipe"},
      {dir.file("missing"), "no such file"},     {dir.file("big.txt"), "larger than"},
      {"", "empty file name"}};
  for (const auto& [path, expected] : cases) {
    std::string text, error;
    EXPECT_FALSE(read_input_file(path, 100, &text, &error)) << path;
    EXPECT_NE(error.find(expected), std::string::npos) << path << ": " << error;
    if (!path.empty()) {
      EXPECT_NE(error.find(path), std::string::npos) << error;
    }
  }
  EXPECT_EQ(check_input_file(dir.path().string(), /*allow_folder=*/true), "");
}

TEST(InputFile, EveryTextReaderRefusesADeviceWithItsName) {
  EXPECT_NE(load_world_file("/dev/zero").error.find("/dev/zero: is a device"), std::string::npos);
  EXPECT_NE(load_scenario("/dev/urandom").error.find("/dev/urandom: is a device"), std::string::npos);
  EXPECT_NE(load_airframe("/dev/zero").error.find("/dev/zero: is a device"), std::string::npos);
  EXPECT_NE(read_path_json("/dev/zero").error.find("/dev/zero: is a device"), std::string::npos);
  TempDir dir;
  EXPECT_NE(load_scenario(dir.path().string()).error.find("is a folder"), std::string::npos);
  EXPECT_NE(load_world_file(dir.path().string()).error.find("is a folder"), std::string::npos);
}

}  // namespace
}  // namespace mavoid::io
