#include "mavoid/io/output_folder.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>  // renameat2 (glibc 2.28), RENAME_EXCHANGE
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "mavoid/io/atomic_file.hpp"
#include "mavoid/io/input_file.hpp"

namespace mavoid::io {

namespace fs = std::filesystem;

namespace {

// The staging folders open in this process, for the interrupt thread to remove. Never
// destroyed, so that a signal during static destruction still finds them.
std::mutex& registry_mutex() {
  static auto* m = new std::mutex;
  return *m;
}
std::vector<fs::path>& registry() {
  static auto* r = new std::vector<fs::path>;
  return *r;
}

void unregister_locked(const fs::path& p) {
  auto& r = registry();
  r.erase(std::remove(r.begin(), r.end(), p), r.end());
}

std::string hex64(std::uint64_t v) { return fmt::format("{:016x}", v); }

fs::file_type type_of(const fs::path& p) {
  std::error_code ec;
  return fs::symlink_status(p, ec).type();
}

bool folder_is_empty(const fs::path& p) {
  std::error_code ec;
  return fs::directory_iterator(p, ec) == fs::directory_iterator() && !ec;
}

bool read_whole(const fs::path& p, std::string* out) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  *out = std::move(ss).str();
  return !in.bad();
}

// True when `inner` is `outer` or lies inside it; both absolute and without symlinks.
bool is_within(const fs::path& inner, const fs::path& outer) {
  const fs::path rel = inner.lexically_relative(outer);
  if (rel.empty()) return false;
  const std::string first = rel.begin()->string();
  return first != "..";
}

// Absolute, symlinks resolved as far as the path exists, ".." folded, no trailing slash.
fs::path resolved(const std::string& text, std::error_code& ec) {
  std::string t = text;
  while (t.size() > 1 && t.back() == '/') t.pop_back();
  fs::path p = fs::weakly_canonical(fs::absolute(t, ec), ec);
  if (ec) return {};
  std::string s = p.lexically_normal().string();
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return fs::path(s);
}

bool process_alive(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

// A folder "<name>.tmp-<pid>" that this program made as a staging folder: it holds the marker
// with that pid (or, killed while writing it, the start of that pid), or it is empty (killed
// between making the folder and writing the marker). Nothing else is ever removed as stale (a
// user's "out.old-2024", or a complete output renamed by hand, stays).
bool is_marked_staging(const fs::path& folder) {
  const std::string entry = folder.filename().string();
  const std::size_t dash = entry.rfind(".tmp-");
  if (dash == std::string::npos) return false;
  const std::string digits = entry.substr(dash + 5);
  if (digits.empty() || digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return false;
  if (type_of(folder) != fs::file_type::directory) return false;
  if (folder_is_empty(folder)) return true;
  if (type_of(folder / kStagingMarkerName) != fs::file_type::regular) return false;
  std::string marker;
  if (!read_whole(folder / kStagingMarkerName, &marker)) return false;
  if (!marker.empty() && marker.back() == '\n') marker.pop_back();
  return digits.compare(0, marker.size(), marker) == 0;
}

// The staging folders of earlier runs for this target whose process is gone (killed with -9).
void remove_stale_staging(const fs::path& target) {
  std::error_code ec;
  const std::string prefix = target.filename().string() + ".tmp-";
  for (fs::directory_iterator it(target.parent_path(), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string entry = it->path().filename().string();
    if (entry.size() <= prefix.size() || entry.compare(0, prefix.size(), prefix) != 0) continue;
    if (!is_marked_staging(it->path())) continue;
    const std::string digits = entry.substr(prefix.size());
    if (process_alive(std::stol(digits))) continue;
    std::error_code e2;
    fs::remove_all(it->path(), e2);
  }
}



// Whether the target may be replaced by this run; empty when it may, else why not. Sets
// *had_something when the target exists.
std::string may_replace(const fs::path& target, bool force, bool* had_something) {
  *had_something = false;
  switch (type_of(target)) {
    case fs::file_type::not_found: return "";
    case fs::file_type::directory: {
      if (folder_is_empty(target)) return "";
      *had_something = true;
      const OwnershipCheck own = check_owned_output(target);
      if (own.owned || force) return "";
      return fmt::format("it is a folder that mavoid did not write ({}); give a new folder, an earlier output folder "
                         "of mavoid's, or --force to replace it",
                         own.reason);
    }
    case fs::file_type::regular:
      *had_something = true;
      if (force) return "";
      return "it is a file, not a folder; give a folder, or --force to replace the file";
    default:
      return "it is a device, pipe, socket or other special file, which mavoid never replaces";
  }
}

}  // namespace

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

OwnershipCheck check_owned_output(const fs::path& folder) {
  OwnershipCheck out;
  const fs::path manifest_path = folder / kManifestName;
  if (type_of(manifest_path) != fs::file_type::regular) {
    out.reason = fmt::format("it has no {}", kManifestName);
    return out;
  }
  std::string text;
  if (!read_whole(manifest_path, &text) || text.size() > (1u << 20)) {
    out.reason = fmt::format("its {} cannot be read", kManifestName);
    return out;
  }
  const nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
  if (!doc.is_object() || !doc.contains("written_by") || doc["written_by"] != "mavoid" || !doc.contains("files") ||
      !doc["files"].is_array()) {
    out.reason = fmt::format("its {} is not one of mavoid's", kManifestName);
    return out;
  }
  struct Listed {
    std::uintmax_t bytes;
    std::string hash;
  };
  std::vector<std::pair<std::string, Listed>> listed;
  for (const nlohmann::json& f : doc["files"]) {
    if (!f.is_object() || !f.contains("name") || !f["name"].is_string() || !f.contains("bytes") ||
        !f["bytes"].is_number_unsigned() || !f.contains("fnv1a64") || !f["fnv1a64"].is_string()) {
      out.reason = fmt::format("its {} is not one of mavoid's", kManifestName);
      return out;
    }
    listed.push_back({f["name"].get<std::string>(), {f["bytes"].get<std::uintmax_t>(), f["fnv1a64"].get<std::string>()}});
  }
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name == kManifestName) continue;
    const auto found = std::find_if(listed.begin(), listed.end(), [&](const auto& l) { return l.first == name; });
    if (found == listed.end()) {
      out.reason = fmt::format("it holds {}, which mavoid did not write", name);
      return out;
    }
    if (type_of(it->path()) != fs::file_type::regular) {
      out.reason = fmt::format("{} in it is no longer the file mavoid wrote", name);
      return out;
    }
    std::string content;
    if (!read_whole(it->path(), &content) || content.size() != found->second.bytes ||
        hex64(fnv1a64(content)) != found->second.hash) {
      out.reason = fmt::format("{} in it was changed after mavoid wrote it", name);
      return out;
    }
  }
  if (ec) {
    out.reason = fmt::format("it cannot be listed: {}", ec.message());
    return out;
  }
  out.owned = true;
  return out;
}

std::unique_ptr<OutputFolder> OutputFolder::open(const std::string& target, const OutputFolderOptions& options,
                                                 std::string* error) {
  install_interrupt_cleanup();
  const std::string& opt = options.option_name;
  auto refuse = [&](const std::string& why) {
    *error = fmt::format("{} '{}': {}", opt, target, why);
    return std::unique_ptr<OutputFolder>();
  };
  if (target.empty()) return refuse("expected the name of a folder to write the output to");
  std::error_code ec;
  {
    // A link to a folder names that folder; a link to anything else is refused, even forced
    // (replacing it would replace a file somewhere else).
    std::string given = target;
    while (given.size() > 1 && given.back() == '/') given.pop_back();
    if (type_of(given) == fs::file_type::symlink) {
      const fs::file_type pointed = fs::status(given, ec).type();
      if (pointed == fs::file_type::not_found) return refuse("it is a symbolic link to nothing");
      if (pointed != fs::file_type::directory) return refuse("it is a symbolic link to a file, not to a folder");
    }
  }
  const fs::path resolved_target = resolved(target, ec);
  if (ec) return refuse(fmt::format("cannot resolve the path: {}", ec.message()));
  if (resolved_target == resolved_target.root_path()) return refuse("the root folder is never an output folder");
  const fs::path cwd = resolved(".", ec);
  if (!ec && is_within(cwd, resolved_target))
    return refuse(resolved_target == cwd
                      ? "it is the current folder; mavoid replaces its output folder whole, so give a folder below or beside it"
                      : "it holds the current folder; give a folder below or beside the current one");
  for (const std::string& input : options.inputs) {
    if (input.empty()) continue;
    std::error_code e2;
    const fs::path in = resolved(on_disk_path(input), e2);
    if (!e2 && is_within(in, resolved_target))
      return refuse(fmt::format("it holds {}, an input of this run; write the output elsewhere", input));
  }
  std::unique_ptr<OutputFolder> out(new OutputFolder());
  out->target_ = resolved_target;
  out->options_ = options;
  if (std::string why = may_replace(resolved_target, options.force, &out->had_earlier_output_); !why.empty())
    return refuse(why);
  const fs::path parent = resolved_target.parent_path();
  fs::create_directories(parent, ec);
  if (ec || !fs::is_directory(parent)) return refuse(fmt::format("cannot create the folder {}: {}", parent.string(),
                                                                 ec ? ec.message() : "a file is in the way"));
  remove_stale_staging(resolved_target);
  fs::path staging = resolved_target;
  staging += fmt::format(".tmp-{}", static_cast<long>(::getpid()));
  // Left by an earlier process with this same id (ids are reused): removed only if it is a
  // staging folder of mavoid's; anything else there is refused, and kept.
  if (type_of(staging) != fs::file_type::not_found && is_marked_staging(staging)) fs::remove_all(staging, ec);
  if (type_of(staging) != fs::file_type::not_found)
    return refuse(fmt::format("{} is in the way and is not a staging folder of mavoid's; move it away", staging.string()));
  {
    std::lock_guard<std::mutex> lock(registry_mutex());
    if (!fs::create_directory(staging, ec) || ec)
      return refuse(fmt::format("cannot create {}: {}", staging.string(), ec ? ec.message() : "it appeared meanwhile"));
    out->staging_ = staging;  // from here on the folder is this run's, to remove when abandoned
    registry().push_back(out->staging_);
  }
  // Written in place, not through a temporary name: a run killed while writing it leaves a marker
  // that a later run still recognises (see is_marked_staging).
  std::ofstream marker(out->staging_ / kStagingMarkerName, std::ios::binary);
  marker << ::getpid() << "\n";
  marker.close();
  if (!marker) return refuse(fmt::format("cannot write {}", (out->staging_ / kStagingMarkerName).string()));
  return out;
}

OutputFolder::~OutputFolder() {
  if (committed_ || staging_.empty()) return;
  std::lock_guard<std::mutex> lock(registry_mutex());
  std::error_code ec;
  fs::remove_all(staging_, ec);
  unregister_locked(staging_);
}

bool OutputFolder::write(const std::string& name, std::string_view content, std::string* error) {
  if (name.empty() || name.find('/') != std::string::npos || name == "." || name == ".." || name == kManifestName ||
      name == kStagingMarkerName) {
    *error = fmt::format("'{}' is not a file name an output may use", name);
    return false;
  }
  if (committed_) {
    *error = fmt::format("{}: the output was already put in place", name);
    return false;
  }
  std::lock_guard<std::mutex> lock(registry_mutex());
  if (std::find(registry().begin(), registry().end(), staging_) == registry().end()) {
    *error = "the run was interrupted";
    return false;
  }
  if (!write_file_atomically((staging_ / name).string(), content, error)) return false;
  const Written w{name, content.size(), fnv1a64(content)};
  const auto same = std::find_if(written_.begin(), written_.end(), [&](const Written& x) { return x.name == name; });
  if (same != written_.end()) *same = w;
  else written_.push_back(w);
  return true;
}

// The target changed while the run went on (why): it is left as it is, and the new output is
// renamed to "<target>.kept-<pid>", out of the way of the stale-staging clean-up.
bool OutputFolder::keep_beside(const std::string& why, std::string* error) {
  std::error_code ec;
  fs::path kept = target_;
  kept += fmt::format(".kept-{}", static_cast<long>(::getpid()));
  fs::rename(staging_, kept, ec);
  unregister_locked(staging_);
  committed_ = true;
  *error = fmt::format("{} '{}' changed while the run went on ({}), and was left as it is; the new output is in {}",
                       options_.option_name, target_.string(), why, ec ? staging_.string() : kept.string());
  return false;
}

bool OutputFolder::commit(RunOutcome outcome, CommitOutcome* what, std::string* error) {
  std::lock_guard<std::mutex> lock(registry_mutex());
  std::error_code ec;
  if (committed_) {
    *error = "the output was already put in place";
    return false;
  }
  if (outcome == RunOutcome::kFailed && had_earlier_output_) {
    fs::remove_all(staging_, ec);
    unregister_locked(staging_);
    committed_ = true;
    *what = CommitOutcome::kKeptEarlier;
    return true;
  }
  nlohmann::ordered_json manifest;
  manifest["written_by"] = "mavoid";
  manifest["format"] = 1;
  manifest["run"] = outcome == RunOutcome::kSucceeded ? "succeeded" : "failed";
  manifest["command_line"] = options_.command_line;
  manifest["working_folder"] = fs::current_path(ec).string();  // where the command line's relative paths start
  nlohmann::ordered_json files = nlohmann::ordered_json::array();
  for (const Written& w : written_)
    files.push_back({{"name", w.name}, {"bytes", w.bytes}, {"fnv1a64", hex64(w.hash)}});
  manifest["files"] = files;
  if (!write_file_atomically((staging_ / kManifestName).string(), manifest.dump(2) + "\n", error)) return false;
  fs::remove(staging_ / kStagingMarkerName, ec);

  // The target may have changed while the run went on: the same test as when it was opened.
  bool has_now = false;
  if (std::string why = may_replace(target_, options_.force, &has_now); !why.empty()) return keep_beside(why, error);
  if (!has_now) {
    if (::rename(staging_.c_str(), target_.c_str()) != 0) {
      *error = fmt::format("{} '{}': cannot move the output into place: {}", options_.option_name, target_.string(),
                           std::strerror(errno));
      return false;
    }
  } else if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) == 0) {
    // staging_ now holds what was the target. A file added to it between the check above and
    // the exchange would be lost with it: check again, and swap back if it is not mavoid's now.
    bool had = false;
    if (std::string why = may_replace(staging_, options_.force, &had); !why.empty()) {
      ::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE);
      return keep_beside(why, error);
    }
    fs::remove_all(staging_, ec);  // the earlier output
  } else {
    // A file system without the atomic exchange: move the earlier output aside first.
    fs::path old = target_;
    old += fmt::format(".old-{}", static_cast<long>(::getpid()));
    if (::rename(target_.c_str(), old.c_str()) != 0) {
      *error = fmt::format("{} '{}': cannot move the earlier output aside: {}", options_.option_name, target_.string(),
                           std::strerror(errno));
      return false;
    }
    if (::rename(staging_.c_str(), target_.c_str()) != 0) {
      const int saved = errno;
      ::rename(old.c_str(), target_.c_str());
      *error = fmt::format("{} '{}': cannot move the output into place: {}", options_.option_name, target_.string(),
                           std::strerror(saved));
      return false;
    }
    fs::remove_all(old, ec);
  }
  if (const int dfd = ::open(target_.parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  unregister_locked(staging_);
  committed_ = true;
  *what = CommitOutcome::kWritten;
  return true;
}

namespace {
// The flag a live command gave, under a mutex: the signal thread sets it while holding the
// lock, so a command that takes the hand-off back (and then lets its flag go) never has it
// written after. The signal thread is an ordinary thread (sigwait), so a mutex is allowed.
struct StopRequest {
  std::mutex mutex;
  std::atomic<bool>* flag = nullptr;
};
StopRequest& stop_request() {
  static StopRequest request;
  return request;
}
}  // namespace

void stop_on_first_interrupt(std::atomic<bool>* flag) {
  install_interrupt_cleanup();
  StopRequest& r = stop_request();
  const std::lock_guard<std::mutex> lock(r.mutex);
  r.flag = flag;
}

InterruptHandOff::InterruptHandOff(std::atomic<bool>& flag) { stop_on_first_interrupt(&flag); }
InterruptHandOff::~InterruptHandOff() { stop_on_first_interrupt(nullptr); }

void install_interrupt_cleanup() {
  static std::once_flag once;
  std::call_once(once, [] {
    sigset_t set;
    sigemptyset(&set);
    // A signal the parent set to be ignored (nohup, a script's background job) stays ignored.
    for (const int s : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction now {};
      if (::sigaction(s, nullptr, &now) == 0 && now.sa_handler == SIG_IGN) continue;
      sigaddset(&set, s);
    }
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    std::thread([set] {
      int sig = 0;
      for (;;) {
        if (sigwait(&set, &sig) != 0) continue;
        StopRequest& r = stop_request();
        const std::lock_guard<std::mutex> lock(r.mutex);
        if (r.flag == nullptr) break;
        r.flag->store(true);  // the command stops on its own; the next signal ends the process
        r.flag = nullptr;
      }
      // Held until the process ends: no write or commit starts after the folders are gone.
      registry_mutex().lock();
      std::error_code ec;
      for (const fs::path& p : registry()) fs::remove_all(p, ec);
      registry().clear();
      ::signal(sig, SIG_DFL);
      sigset_t one;
      sigemptyset(&one);
      sigaddset(&one, sig);
      pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
      ::raise(sig);
      ::_exit(128 + sig);
    }).detach();
  });
}

}  // namespace mavoid::io
