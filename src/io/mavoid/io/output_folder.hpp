#pragma once
// The output folder of a run: a user's files are never lost to it.
//
// A run writes every file into a staging folder beside the target ("<target>.tmp-<pid>", marked
// as mavoid's), then swaps it into place in one step (Linux renameat2 RENAME_EXCHANGE) and
// records what it wrote in "manifest.json". What a run may replace is decided before any work,
// when the folder is opened:
//   - a target that does not exist, or an empty folder: taken;
//   - an earlier output folder of mavoid's own: its manifest names every file in it, each with
//     the size and hash it was written with, so a folder where a user added or edited a file is
//     not mavoid's any more;
//   - anything else (a folder with other files, a regular file): refused, unless forced;
//   - never, even forced: a device, pipe or socket; the root folder; the current folder or one
//     that holds it (the shell would be left in a deleted folder); a folder that holds one of
//     this run's input files.
// A run that fails (commit with kFailed) does not replace an earlier output: the earlier output
// stays as it was. SIGINT, SIGTERM and SIGHUP remove the staging folders of the process before
// it ends by the signal; a later run removes the staging folders of processes that are gone.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace mavoid::io {

struct OutputFolderOptions {
  std::string option_name = "--out";     // how messages name the folder's option
  std::vector<std::string> inputs;       // the files this run reads; none may be inside the folder
  bool force = false;                    // take a folder or file that is not mavoid's (--force)
  std::vector<std::string> command_line; // recorded in the manifest, so the run can be repeated
};

// The manifest's file name, and the marker that makes a staging folder mavoid's.
inline constexpr const char* kManifestName = "manifest.json";
inline constexpr const char* kStagingMarkerName = ".mavoid-staging";

// 64-bit FNV-1a of a file's bytes (Fowler, Noll, Vo): enough to tell an edited file from the
// one written; not a defence against someone forging a manifest.
std::uint64_t fnv1a64(std::string_view bytes);

// Why a folder is, or is not, an earlier output of mavoid's own; empty reason when it is.
struct OwnershipCheck {
  bool owned = false;
  std::string reason;  // e.g. "it holds notes.txt, which mavoid did not write"
};
OwnershipCheck check_owned_output(const std::filesystem::path& folder);

// What commit did with an earlier output.
enum class CommitOutcome {
  kWritten,        // the new output is in place
  kKeptEarlier,    // a failed run: the earlier output was left as it was, nothing written
};

enum class RunOutcome { kSucceeded, kFailed };

class OutputFolder {
 public:
  // Checks the target and creates the staging folder. On refusal returns null and sets *error
  // to one line naming the option, the folder and why, with what would be allowed.
  static std::unique_ptr<OutputFolder> open(const std::string& target, const OutputFolderOptions& options,
                                            std::string* error);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  // Writes one file of the output (a plain name, no folders). False with *error on failure.
  bool write(const std::string& name, std::string_view content, std::string* error);
  // Puts the output in place (see the header comment for a failed run). False with *error when
  // it cannot: then nothing that was there before is lost, and *error says where the new
  // files are, if they were kept.
  bool commit(RunOutcome outcome, CommitOutcome* what, std::string* error);

  [[nodiscard]] const std::filesystem::path& target() const { return target_; }
  [[nodiscard]] const std::filesystem::path& staging() const { return staging_; }

 private:
  OutputFolder() = default;
  bool keep_beside(const std::string& why, std::string* error);  // called with the registry locked
  std::filesystem::path target_;   // resolved: absolute, no symlinks, no trailing slash
  std::filesystem::path staging_;
  OutputFolderOptions options_;
  bool had_earlier_output_ = false;  // the target held something when opened
  bool committed_ = false;
  struct Written {
    std::string name;
    std::uintmax_t bytes = 0;
    std::uint64_t hash = 0;
  };
  std::vector<Written> written_;
};

// Blocks SIGINT, SIGTERM and SIGHUP in the calling thread and starts a thread that waits for
// them, removes every open staging folder, and ends the process by the same signal. Call it
// first thing in main, before any thread starts, so that every thread inherits the mask.
// Idempotent; OutputFolder::open calls it too.
void install_interrupt_cleanup();

// Hands the first SIGINT, SIGTERM or SIGHUP to a command that stops cleanly on its own (the
// cockpit's server, a live simulation: they end their loop, close their records and write
// what they have): *flag is set and the process goes on. A second signal cleans up and ends
// the process as above. nullptr takes the hand-off back: once it returns, the flag is not
// written again. Prefer InterruptHandOff, which takes it back on every way out of a scope.
void stop_on_first_interrupt(std::atomic<bool>* flag);

// stop_on_first_interrupt(&flag) for the life of the object.
class InterruptHandOff {
 public:
  explicit InterruptHandOff(std::atomic<bool>& flag);
  ~InterruptHandOff();
  InterruptHandOff(const InterruptHandOff&) = delete;
  InterruptHandOff& operator=(const InterruptHandOff&) = delete;
};

}  // namespace mavoid::io
