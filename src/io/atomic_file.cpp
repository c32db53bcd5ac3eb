#include "mavoid/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fmt/format.h>

namespace mavoid::io {

namespace {

void set_error(std::string* error, const std::string& what) {
  if (error != nullptr) *error = what;
}

// Writes everything, resuming after short writes and signal interruptions.
bool write_all(int fd, std::string_view content) {
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

bool write_file_atomically(const std::string& path, std::string_view content, std::string* error) {
  try {
    if (path.empty()) {
      set_error(error, "cannot write a file with an empty name");
      return false;
    }
    const std::string tmp = fmt::format("{}.tmp-{}", path, static_cast<long>(::getpid()));
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) {
      set_error(error, fmt::format("{}: cannot create {}: {}", path, tmp, std::strerror(errno)));
      return false;
    }
    auto abandon = [&](const char* step) {
      const int saved = errno;
      if (fd >= 0) ::close(fd);
      ::unlink(tmp.c_str());
      set_error(error, fmt::format("{}: {} failed: {}", path, step, std::strerror(saved)));
      return false;
    };
    if (!write_all(fd, content)) return abandon("write");
    if (::fsync(fd) != 0) return abandon("fsync");
    if (::close(fd) != 0) {
      const int saved = errno;
      ::unlink(tmp.c_str());
      set_error(error, fmt::format("{}: close failed: {}", path, std::strerror(saved)));
      return false;
    }
    if (::rename(tmp.c_str(), path.c_str()) != 0) {
      const int saved = errno;
      ::unlink(tmp.c_str());
      set_error(error, fmt::format("{}: rename from {} failed: {}", path, tmp, std::strerror(saved)));
      return false;
    }
    // The new directory entry is durable only once the folder itself is synced; a failure here
    // does not undo the write, so it is not reported.
    std::string folder = std::filesystem::path(path).parent_path().string();
    if (folder.empty()) folder = ".";
    if (const int dfd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dfd >= 0) {
      ::fsync(dfd);
      ::close(dfd);
    }
    return true;
  } catch (const std::exception& e) {
    set_error(error, fmt::format("{}: {}", path, e.what()));
    return false;
  }
}

}  // namespace mavoid::io
