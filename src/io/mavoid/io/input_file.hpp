#pragma once
// Input files read whole into memory, bounded: a folder, a device or a pipe given where a file
// belongs is refused with a message, and so is a file larger than its kind may be, before any
// of it is read (`--world /dev/zero` would otherwise grow without end).
#include <cstdint>
#include <string>

namespace mavoid::io {

// Size limits per kind of file; generous for real data (a world of 100 000 buildings is about
// 30 MB of JSON), small enough that a wrong file cannot exhaust memory.
inline constexpr std::uintmax_t kMaxWorldFileBytes = 512ull << 20;
inline constexpr std::uintmax_t kMaxSmallFileBytes = 16ull << 20;  // scenarios, airframes, paths

// Empty when `path` names a readable regular file (after symlinks); else "<path>: <why>", e.g.
// "w.json: is a folder, not a file". Paths of GDAL's virtual file systems ("/vsizip/...") are
// left to GDAL, and so are folders when allow_folder (a shapefile folder, an ArcInfo grid).
std::string check_input_file(const std::string& path, bool allow_folder = false);

// The file on disk that a path reads: itself, or for a GDAL virtual path the archive or file it
// opens ("/vsizip/data/dem.zip/e.tif" reads "data/dem.zip"), so that an output folder can tell
// whether it holds an input.
std::string on_disk_path(const std::string& path);

// Reads the whole file when check_input_file accepts it and it holds at most max_bytes; else
// false with *error naming the file, what it is and the limit.
bool read_input_file(const std::string& path, std::uintmax_t max_bytes, std::string* text, std::string* error);

}  // namespace mavoid::io
