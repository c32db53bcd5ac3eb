#include "mavoid/io/tlog.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "mavoid/io/input_file.hpp"

namespace mavoid::io {

TlogWriter::TlogWriter(std::string path, std::string* error) : path_(std::move(path)) {
  const std::string part = path_ + ".part";
  file_ = std::fopen(part.c_str(), "wb");
  if (file_ == nullptr) {
    failed_ = true;
    if (error) *error = part + ": cannot write: " + std::strerror(errno);
  } else if (error) {
    error->clear();
  }
}

TlogWriter::~TlogWriter() {
  if (file_ != nullptr) close();
}

void TlogWriter::write(std::uint64_t time_us, std::span<const std::uint8_t> frame) {
  if (file_ == nullptr || failed_) return;
  std::uint8_t stamp[8];
  for (int i = 0; i < 8; ++i) stamp[i] = static_cast<std::uint8_t>(time_us >> (56 - 8 * i));
  if (std::fwrite(stamp, 1, 8, file_) != 8 || std::fwrite(frame.data(), 1, frame.size(), file_) != frame.size()) {
    failed_ = true;
    return;
  }
  ++frames_;
}

bool TlogWriter::close(std::string* error) {
  if (file_ == nullptr) {
    if (error) *error = path_ + ": not open";
    return false;
  }
  const std::string part = path_ + ".part";
  bool ok = !failed_ && std::fflush(file_) == 0 && ::fsync(::fileno(file_)) == 0;
  ok = std::fclose(file_) == 0 && ok;
  file_ = nullptr;
  if (!ok) {
    if (error) *error = part + ": writing failed (" + std::strerror(errno) + "); left as it is";
    return false;
  }
  std::error_code ec;
  std::filesystem::rename(part, path_, ec);
  if (ec) {
    if (error) *error = path_ + ": cannot rename " + part + " into place: " + ec.message();
    return false;
  }
  return true;
}

TlogRead parse_tlog(std::span<const std::uint8_t> bytes) {
  TlogRead out;
  std::size_t at = 0;
  while (at + 8 < bytes.size()) {
    const std::uint8_t magic = bytes[at + 8];
    std::size_t frame_bytes = 0;
    if ((magic == 0xFD || magic == 0xFE) && at + 10 <= bytes.size()) {
      const std::size_t payload = bytes[at + 9];
      if (magic == 0xFD) {
        const bool is_signed = at + 11 <= bytes.size() && (bytes[at + 10] & 0x01) != 0;
        frame_bytes = 10 + payload + 2 + (is_signed ? 13 : 0);
      } else {
        frame_bytes = 6 + payload + 2;
      }
    }
    if (frame_bytes == 0) {
      ++out.skipped_bytes;
      ++at;
      continue;
    }
    if (at + 8 + frame_bytes > bytes.size()) break;  // cut short at the end
    TlogRecord r;
    for (int i = 0; i < 8; ++i) r.time_us = (r.time_us << 8) | bytes[at + static_cast<std::size_t>(i)];
    r.frame.assign(bytes.begin() + static_cast<std::ptrdiff_t>(at + 8),
                   bytes.begin() + static_cast<std::ptrdiff_t>(at + 8 + frame_bytes));
    out.records.push_back(std::move(r));
    at += 8 + frame_bytes;
  }
  out.skipped_bytes += bytes.size() - std::min(bytes.size(), at);
  return out;
}

TlogRead read_tlog(const std::string& path) {
  std::string text, error;
  if (!read_input_file(path, kMaxTlogBytes, &text, &error)) {
    TlogRead out;
    out.error = error;
    return out;
  }
  return parse_tlog({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
}

}  // namespace mavoid::io
