#pragma once
// Whole-file writes that a crash or a full disk cannot leave half done: readers see either
// the old file or the new one, never a mixture.
#include <string>
#include <string_view>

namespace mavoid::io {

// Writes content to "<path>.tmp-<pid>" in the same folder (rename is atomic only within one
// file system), flushes it to disk with fsync, renames it over path and syncs the folder so
// that the rename itself survives a power cut (POSIX rename(2), fsync(2)). On failure the
// temporary file is removed, path is left as it was, false is returned and *error (when not
// null) says which step failed and why. Never throws.
bool write_file_atomically(const std::string& path, std::string_view content, std::string* error);

}  // namespace mavoid::io
