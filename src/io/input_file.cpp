#include "mavoid/io/input_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

namespace mavoid::io {

namespace fs = std::filesystem;

std::string check_input_file(const std::string& path, bool allow_folder) {
  if (path.empty()) return "an empty file name";
  if (path.rfind("/vsi", 0) == 0) return "";
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  switch (st.type()) {
    case fs::file_type::regular: return "";
    case fs::file_type::not_found: return fmt::format("{}: no such file", path);
    case fs::file_type::directory: return allow_folder ? "" : fmt::format("{}: is a folder, not a file", path);
    case fs::file_type::none:
      return fmt::format("{}: cannot be examined: {}", path, ec ? ec.message() : "unknown error");
    default: return fmt::format("{}: is a device, pipe or socket, not a regular file", path);
  }
}

std::string on_disk_path(const std::string& path) {
  if (path.rfind("/vsi", 0) != 0) return path;
  const std::size_t slash = path.find('/', 1);
  if (slash == std::string::npos) return path;
  std::string rest = path.substr(slash + 1);
  rest.erase(std::remove(rest.begin(), rest.end(), '{'), rest.end());  // "/vsizip/{archive}/member"
  rest.erase(std::remove(rest.begin(), rest.end(), '}'), rest.end());
  if (rest.rfind("/vsi", 0) == 0) return on_disk_path(rest);
  // The longest leading part of the rest that is a file on disk.
  std::string best = rest;
  std::error_code ec;
  for (std::size_t end = rest.find('/', 1); ; end = rest.find('/', end + 1)) {
    const std::string prefix = rest.substr(0, end);
    if (fs::is_regular_file(prefix, ec)) best = prefix;
    if (end == std::string::npos) break;
  }
  return best;
}

bool read_input_file(const std::string& path, std::uintmax_t max_bytes, std::string* text, std::string* error) {
  if (std::string why = check_input_file(path); !why.empty()) {
    *error = why;
    return false;
  }
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) {
    *error = fmt::format("{}: cannot be read: {}", path, ec.message());
    return false;
  }
  auto too_large = [&] {
    *error = fmt::format("{}: is larger than the {} MiB a file of this kind may be", path, max_bytes >> 20);
    return false;
  };
  if (size > max_bytes) return too_large();
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = fmt::format("{}: cannot be read: {}", path, std::strerror(errno));
    return false;
  }
  // Read at most one byte past the limit, so that a file growing while it is read stays bounded.
  std::string out(static_cast<std::size_t>(size), '\0');
  in.read(out.data(), static_cast<std::streamsize>(out.size()));
  out.resize(static_cast<std::size_t>(in.gcount()));
  if (in.bad()) {
    *error = fmt::format("{}: read error", path);
    return false;
  }
  if (in.peek() != std::ifstream::traits_type::eof()) {
    *error = fmt::format("{}: grew while it was read; give a file that is not being written", path);
    return false;
  }
  *text = std::move(out);
  return true;
}

}  // namespace mavoid::io
