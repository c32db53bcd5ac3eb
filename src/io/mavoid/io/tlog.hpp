#pragma once
// QGroundControl's telemetry log (.tlog), which MAVProxy and pymavlink read too: each MAVLink
// frame after its time of arrival, microseconds since the Unix epoch as an 8-byte big-endian
// integer. The cockpit records every frame of a link in one and replays one.
#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

namespace mavoid::io {

inline constexpr std::uintmax_t kMaxTlogBytes = 1ull << 30;

struct TlogRecord {
  std::uint64_t time_us = 0;
  std::vector<std::uint8_t> frame;
};

// Writes a log as it is recorded to "<path>.part", renamed to path when closed, so that a
// recording cut short (a crash, a kill) never passes for a whole one.
class TlogWriter {
 public:
  // Empty error when open; else why (the writer then writes nothing).
  TlogWriter(std::string path, std::string* error);
  ~TlogWriter();
  TlogWriter(const TlogWriter&) = delete;
  TlogWriter& operator=(const TlogWriter&) = delete;
  void write(std::uint64_t time_us, std::span<const std::uint8_t> frame);
  // Flushes, syncs and renames into place; false (and *error) when any step fails.
  bool close(std::string* error = nullptr);
  [[nodiscard]] std::uint64_t frames() const { return frames_; }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::uint64_t frames_ = 0;
  bool failed_ = false;
};

struct TlogRead {
  std::vector<TlogRecord> records;
  std::uint64_t skipped_bytes = 0;  // bytes that began no record (a damaged or foreign file)
  std::string error;                // the file could not be read at all
  [[nodiscard]] bool ok() const { return error.empty(); }
};

// Reads a whole log (at most kMaxTlogBytes). A record is a timestamp followed by a MAVLink 1 or
// 2 frame whose length its header gives; anything else is skipped byte by byte and counted, and
// a record cut short at the end is dropped. Frames are not checked here: the parser does that.
TlogRead read_tlog(const std::string& path);
TlogRead parse_tlog(std::span<const std::uint8_t> bytes);

}  // namespace mavoid::io
