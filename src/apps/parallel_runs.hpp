#pragma once
// The campaigns' edge: a progress bar, and cases run on every core (threads and clocks live
// here, in the app, never in the pure campaign code of src/sim).
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli_support.hpp"

namespace mavoid::apps {

// How every campaign runs: its workers, its seed, where its files go, what it prints.
struct CampaignRun {
  unsigned threads = 0;     // --threads (0: every core)
  std::uint64_t seed = 1;   // --seed
  std::string out_dir;      // --out
  bool force = false;       // --force
  bool progress = true;     // --no-progress turns the bar off
  bool quiet = false;       // --quiet
};
// The options above, with what this campaign's seed decides and its default folder.
inline void add_campaign_run_options(CLI::App& app, CampaignRun& o, const char* seed_decides) {
  app.add_option("--threads", o.threads, "worker threads (default: every core)");
  app.add_option("--seed", o.seed, fmt::format("the campaign's seed: {} follow from it", seed_decides));
  app.add_option("--out", o.out_dir,
                 fmt::format("output folder (default {}): new, empty, or an earlier output of mavoid's", o.out_dir));
  app.add_flag("--force", o.force, "replace --out even when it is a folder or file that mavoid did not write");
  app.add_flag("--no-progress{false}", o.progress, "no progress bar on stderr");
  app.add_flag("--quiet", o.quiet, "print nothing on success");
}

// The bar on a terminal; a line every tenth of the way otherwise (a log stays short).
class Progress {
 public:
  Progress(std::size_t total, bool enabled) : total_(total), enabled_(enabled), tty_(isatty(STDERR_FILENO) != 0) {}
  void show(std::size_t done, double elapsed_s) {
    if (!enabled_) return;
    const double fraction = total_ > 0 ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
    const double left_s = done > 0 ? elapsed_s * (1.0 - fraction) / fraction : 0.0;
    if (tty_) {
      const int width = 40;
      const int filled = static_cast<int>(fraction * width);
      std::cerr << fmt::format("\rcampaign [{}{}] {}/{} flights, {:.0f} s, about {:.0f} s left ", std::string(filled, '#'),
                               std::string(width - filled, '.'), done, total_, elapsed_s, left_s)
                << std::flush;
    } else {
      const int tenth = static_cast<int>(fraction * 10.0);
      if (tenth > last_tenth_) {
        last_tenth_ = tenth;
        std::cerr << fmt::format("campaign: {}/{} flights ({:.0f} %), {:.0f} s\n", done, total_, 100.0 * fraction, elapsed_s);
      }
    }
  }
  void finish() {
    if (enabled_ && tty_) std::cerr << "\n";
  }

 private:
  std::size_t total_;
  bool enabled_, tty_;
  int last_tenth_ = 0;
};

// Runs task(i) for i in [0, count) on `threads` workers, showing progress; each result lands in
// its own slot, so the files do not depend on the number of threads. A task that throws is
// reported by on_error(i, what) instead of terminating.
template <class Task, class OnError>
double run_on_every_core(std::size_t count, unsigned threads, bool show_progress, Task task, OnError on_error) {
  std::atomic<std::size_t> next{0}, done{0};
  std::vector<std::thread> workers;
  const auto t0 = std::chrono::steady_clock::now();
  for (unsigned k = 0; k < std::min<std::size_t>(threads, count); ++k) {
    workers.emplace_back([&] {
      for (std::size_t i = next++; i < count; i = next++) {
        try {
          task(i);
        } catch (const std::exception& e) {
          on_error(i, e.what());
        }
        ++done;
      }
    });
  }
  Progress progress(count, show_progress);
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  while (done.load() < count) {
    progress.show(done.load(), elapsed());
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  for (std::thread& w : workers) w.join();
  progress.show(count, elapsed());
  progress.finish();
  return elapsed();
}

inline unsigned worker_threads(unsigned asked) {
  if (asked > 1024) throw BadInput{fmt::format("--threads {} is out of range [0, 1024]", asked)};
  return asked > 0 ? asked : std::max(1u, std::thread::hardware_concurrency());
}

}  // namespace mavoid::apps
