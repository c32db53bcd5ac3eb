// The output folder never loses a user's files: what it replaces, what it refuses, what a failed
// or abandoned run leaves, and the left-overs of runs that were killed.
#include "mavoid/io/output_folder.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_temp_dir.hpp"

namespace mavoid::io {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

std::vector<std::string> names_in(const fs::path& folder) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(folder)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// One run: open, write the files, commit. Returns the error, empty when the run got through.
std::string run(const std::string& target, const std::vector<std::pair<std::string, std::string>>& files,
                OutputFolderOptions options = {}, RunOutcome outcome = RunOutcome::kSucceeded,
                CommitOutcome* what = nullptr) {
  std::string error;
  auto folder = OutputFolder::open(target, options, &error);
  if (!folder) return error;
  for (const auto& [name, content] : files)
    if (!folder->write(name, content, &error)) return error;
  CommitOutcome local = CommitOutcome::kWritten;
  if (!folder->commit(outcome, what ? what : &local, &error)) return error;
  return "";
}

TEST(OutputFolder, NewFolderGetsTheFilesAndAManifestNamingThem) {
  TempDir dir;
  const fs::path out = dir.path() / "run";
  OutputFolderOptions o;
  o.command_line = {"mavoid", "plan", "--out", out.string()};
  ASSERT_EQ(run(out.string(), {{"a.txt", "alpha"}, {"b.txt", "beta"}}, o), "");
  EXPECT_EQ(names_in(out), (std::vector<std::string>{"a.txt", "b.txt", "manifest.json"}));
  EXPECT_EQ(read(out / "a.txt"), "alpha");
  const nlohmann::json m = nlohmann::json::parse(read(out / "manifest.json"));
  EXPECT_EQ(m["written_by"], "mavoid");
  EXPECT_EQ(m["run"], "succeeded");
  EXPECT_EQ(m["command_line"][1], "plan");
  ASSERT_EQ(m["files"].size(), 2u);
  EXPECT_EQ(m["files"][1]["name"], "b.txt");
  EXPECT_EQ(m["files"][1]["bytes"], 4);
  EXPECT_TRUE(check_owned_output(out).owned);
  EXPECT_EQ(names_in(dir.path()), (std::vector<std::string>{"run"}));  // no staging left beside it
}

TEST(OutputFolder, ReplacesAnEarlierOutputOfItsOwnWhole) {
  TempDir dir;
  const std::string out = dir.file("run");
  ASSERT_EQ(run(out, {{"a.txt", "first"}, {"only-first.txt", "x"}}), "");
  ASSERT_EQ(run(out, {{"a.txt", "second"}}), "");
  EXPECT_EQ(names_in(out), (std::vector<std::string>{"a.txt", "manifest.json"}));
  EXPECT_EQ(read(fs::path(out) / "a.txt"), "second");
  // A user may delete a file of an output; the folder is still mavoid's.
  fs::remove(fs::path(out) / "a.txt");
  EXPECT_EQ(run(out, {{"a.txt", "third"}}), "");
}

TEST(OutputFolder, RefusesAFolderWithAUsersFilesUnlessForced) {
  TempDir dir;
  const fs::path precious = dir.path() / "precious";
  fs::create_directory(precious);
  write_text(precious / "thesis.txt", "t");
  const std::string error = run(precious.string(), {{"a.txt", "x"}});
  EXPECT_NE(error.find("--out"), std::string::npos) << error;
  EXPECT_NE(error.find("precious"), std::string::npos) << error;
  EXPECT_NE(error.find("--force"), std::string::npos) << error;
  EXPECT_EQ(read(precious / "thesis.txt"), "t");
  EXPECT_EQ(names_in(dir.path()), (std::vector<std::string>{"precious"}));
  OutputFolderOptions force;
  force.force = true;
  ASSERT_EQ(run(precious.string(), {{"a.txt", "x"}}, force), "");
  EXPECT_EQ(names_in(precious), (std::vector<std::string>{"a.txt", "manifest.json"}));
}

TEST(OutputFolder, AnOutputWhereAUserAddedOrEditedAFileIsNotMavoidsAnyMore) {
  TempDir dir;
  const fs::path out = dir.path() / "run";
  ASSERT_EQ(run(out.string(), {{"a.txt", "alpha"}}), "");
  write_text(out / "notes.txt", "my notes");
  std::string error = run(out.string(), {{"a.txt", "new"}});
  EXPECT_NE(error.find("notes.txt"), std::string::npos) << error;
  EXPECT_EQ(read(out / "notes.txt"), "my notes");
  fs::remove(out / "notes.txt");
  write_text(out / "a.txt", "alphA");  // same size, other bytes
  error = run(out.string(), {{"a.txt", "new"}});
  EXPECT_NE(error.find("a.txt"), std::string::npos) << error;
  EXPECT_NE(error.find("changed"), std::string::npos) << error;
  EXPECT_EQ(read(out / "a.txt"), "alphA");
  // A forged or foreign manifest is not enough either.
  write_text(out / "manifest.json", "{\"written_by\": \"someone\", \"files\": []}");
  EXPECT_FALSE(check_owned_output(out).owned);
}

TEST(OutputFolder, RefusesAFileAndNeverTakesADevice) {
  TempDir dir;
  const fs::path file = dir.path() / "file.txt";
  write_text(file, "keep");
  std::string error = run(file.string(), {{"a.txt", "x"}});
  EXPECT_NE(error.find("is a file"), std::string::npos) << error;
  EXPECT_EQ(read(file), "keep");
  OutputFolderOptions force;
  force.force = true;
  EXPECT_EQ(run(file.string(), {{"a.txt", "x"}}, force), "");
  EXPECT_TRUE(fs::is_directory(file));

  error = run("/dev/null", {{"a.txt", "x"}}, force);
  EXPECT_NE(error.find("special file"), std::string::npos) << error;
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  EXPECT_NE(run("/", {{"a.txt", "x"}}, force).find("root"), std::string::npos);
  EXPECT_NE(run("", {{"a.txt", "x"}}).find("expected the name of a folder"), std::string::npos);
}

TEST(OutputFolder, NeverTakesAFolderHoldingThisRunsInputsEvenForced) {
  TempDir dir;
  const fs::path myrun = dir.path() / "myrun";
  fs::create_directories(myrun / "deep");
  write_text(myrun / "deep" / "scenario.yaml", "s");
  OutputFolderOptions o;
  o.force = true;
  o.inputs = {"", (myrun / "deep" / ".." / "deep" / "scenario.yaml").string()};
  const std::string error = run(myrun.string(), {{"a.txt", "x"}}, o);
  EXPECT_NE(error.find("an input of this run"), std::string::npos) << error;
  EXPECT_EQ(read(myrun / "deep" / "scenario.yaml"), "s");
  // An input beside the folder is fine.
  write_text(dir.path() / "path.json", "p");
  o.inputs = {(dir.path() / "path.json").string()};
  EXPECT_EQ(run((dir.path() / "out").string(), {{"a.txt", "x"}}, o), "");
}

TEST(OutputFolder, NeverTakesTheCurrentFolderOrOneHoldingIt) {
  TempDir dir;
  const fs::path inner = dir.path() / "s3" / "s4";
  fs::create_directories(inner);
  const fs::path before = fs::current_path();
  fs::current_path(inner);
  const std::string here = run(".", {{"a.txt", "x"}});
  const std::string up = run("../../s3", {{"a.txt", "x"}});
  const std::string sibling = run("../s5/", {{"a.txt", "x"}});  // through "..", trailing slash
  fs::current_path(before);
  EXPECT_NE(here.find("current folder"), std::string::npos) << here;
  EXPECT_NE(up.find("holds the current folder"), std::string::npos) << up;
  EXPECT_EQ(sibling, "");
  EXPECT_TRUE(fs::exists(dir.path() / "s3" / "s5" / "a.txt"));
  EXPECT_TRUE(fs::is_directory(inner));
}

TEST(OutputFolder, TrailingSlashesDotDotAndSymlinksNameTheFolderItself) {
  TempDir dir;
  ASSERT_EQ(run(dir.file("newdir") + "//", {{"a.txt", "x"}}), "");
  EXPECT_EQ(names_in(dir.path() / "newdir"), (std::vector<std::string>{"a.txt", "manifest.json"}));
  ASSERT_EQ(run(dir.file("newdir/../other"), {{"b.txt", "y"}}), "");
  EXPECT_TRUE(fs::exists(dir.path() / "other" / "b.txt"));
  // Through a symlink: the folder it points at is replaced, the link stays a link.
  fs::create_directory_symlink(dir.path() / "other", dir.path() / "link");
  ASSERT_EQ(run(dir.file("link") + "/", {{"c.txt", "z"}}), "");
  EXPECT_TRUE(fs::is_symlink(dir.path() / "link"));
  EXPECT_EQ(names_in(dir.path() / "other"), (std::vector<std::string>{"c.txt", "manifest.json"}));
  // Parents are made as needed.
  EXPECT_EQ(run(dir.file("a/b/c"), {{"d.txt", "w"}}), "");
  EXPECT_TRUE(fs::exists(dir.path() / "a" / "b" / "c" / "d.txt"));
}

TEST(OutputFolder, AFailedRunLeavesAnEarlierOutputAsItWas) {
  TempDir dir;
  const fs::path out = dir.path() / "g";
  ASSERT_EQ(run(out.string(), {{"telemetry.csv", "full flight"}, {"summary.json", "{}"}}), "");
  CommitOutcome what = CommitOutcome::kWritten;
  ASSERT_EQ(run(out.string(), {{"path.json", "no path"}}, {}, RunOutcome::kFailed, &what), "");
  EXPECT_EQ(what, CommitOutcome::kKeptEarlier);
  EXPECT_EQ(names_in(out), (std::vector<std::string>{"manifest.json", "summary.json", "telemetry.csv"}));
  EXPECT_EQ(read(out / "telemetry.csv"), "full flight");
  EXPECT_EQ(names_in(dir.path()), (std::vector<std::string>{"g"}));
  // Where nothing was before, a failed run's files are written, and the manifest says it failed.
  const fs::path fresh = dir.path() / "fresh";
  ASSERT_EQ(run(fresh.string(), {{"path.json", "no path"}}, {}, RunOutcome::kFailed, &what), "");
  EXPECT_EQ(what, CommitOutcome::kWritten);
  EXPECT_EQ(nlohmann::json::parse(read(fresh / "manifest.json"))["run"], "failed");
}

TEST(OutputFolder, ARunAbandonedBeforeCommitLeavesNothing) {
  TempDir dir;
  const fs::path out = dir.path() / "run";
  ASSERT_EQ(run(out.string(), {{"a.txt", "earlier"}}), "");
  {
    std::string error;
    auto folder = OutputFolder::open(out.string(), {}, &error);
    ASSERT_TRUE(folder) << error;
    EXPECT_TRUE(fs::exists(folder->staging()));
    ASSERT_TRUE(folder->write("a.txt", "half", &error));
  }  // a BadInput thrown mid-run ends here
  EXPECT_EQ(names_in(dir.path()), (std::vector<std::string>{"run"}));
  EXPECT_EQ(read(out / "a.txt"), "earlier");
}

TEST(OutputFolder, RefusesFileNamesThatLeaveTheFolderOrShadowTheManifest) {
  TempDir dir;
  std::string error;
  auto folder = OutputFolder::open(dir.file("run"), {}, &error);
  ASSERT_TRUE(folder);
  for (const char* bad : {"", "../x", "sub/x", ".", "..", "manifest.json", ".mavoid-staging"})
    EXPECT_FALSE(folder->write(bad, "x", &error)) << bad;
}

TEST(OutputFolder, ATargetThatChangedDuringTheRunIsLeftAndTheNewOutputKeptBeside) {
  TempDir dir;
  const fs::path out = dir.path() / "run";
  std::string error;
  auto folder = OutputFolder::open(out.string(), {}, &error);
  ASSERT_TRUE(folder);
  ASSERT_TRUE(folder->write("a.txt", "new", &error));
  fs::create_directory(out);
  write_text(out / "mine.txt", "user");  // made while the run went on
  CommitOutcome what{};
  EXPECT_FALSE(folder->commit(RunOutcome::kSucceeded, &what, &error));
  EXPECT_NE(error.find("changed while the run went on"), std::string::npos) << error;
  EXPECT_EQ(read(out / "mine.txt"), "user");
  const fs::path kept = dir.path() / ("run.kept-" + std::to_string(::getpid()));
  EXPECT_EQ(read(kept / "a.txt"), "new");
}

// A process id that no process has: a child that has ended and been reaped.
long dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return static_cast<long>(child);
}

TEST(OutputFolder, ALaterRunRemovesTheStagingLeftByAKilledRunAndNothingElse) {
  TempDir dir;
  const fs::path out = dir.path() / "run";
  const long pid = dead_pid();
  const fs::path staged = dir.path() / ("run.tmp-" + std::to_string(pid));
  fs::create_directory(staged);
  write_text(staged / kStagingMarkerName, std::to_string(pid) + "\n");
  write_text(staged / "telemetry.csv", "half");
  // Named alike but not mavoid's: kept.
  const fs::path foreign = dir.path() / ("run.tmp-" + std::to_string(pid + 1000000));
  fs::create_directory(foreign);
  write_text(foreign / "data.txt", "user");
  const fs::path other_name = dir.path() / ("runs.tmp-" + std::to_string(pid));
  fs::create_directory(other_name);
  write_text(other_name / kStagingMarkerName, std::to_string(pid) + "\n");
  // Killed before the marker was written, or while writing it.
  const long pid2 = dead_pid(), pid3 = dead_pid();
  const fs::path empty = dir.path() / ("run.tmp-" + std::to_string(pid2));
  fs::create_directory(empty);
  const fs::path partial = dir.path() / ("run.tmp-" + std::to_string(pid3));
  fs::create_directory(partial);
  write_text(partial / kStagingMarkerName, std::to_string(pid3).substr(0, 2));
  ASSERT_EQ(run(out.string(), {{"a.txt", "x"}}), "");
  EXPECT_FALSE(fs::exists(staged));
  EXPECT_FALSE(fs::exists(empty));
  EXPECT_FALSE(fs::exists(partial));
  EXPECT_TRUE(fs::exists(foreign / "data.txt"));
  EXPECT_TRUE(fs::exists(other_name));  // another target's
  // A live process's staging is never touched.
  const fs::path live = dir.path() / ("run.tmp-" + std::to_string(::getppid()));
  fs::create_directory(live);
  write_text(live / kStagingMarkerName, std::to_string(::getppid()) + "\n");
  ASSERT_EQ(run(out.string(), {{"a.txt", "y"}}), "");
  EXPECT_TRUE(fs::exists(live));
}

TEST(OutputFolder, OnlyMarkedStagingFoldersAreEverRemovedAsLeftOvers) {
  TempDir dir;
  const fs::path out = dir.path() / "res";
  ASSERT_EQ(run(out.string(), {{"a.txt", "kept by hand"}}), "");
  // A complete output renamed by hand to a staging-like or old-style name, and a folder of the
  // user's at this process's own staging name: none is removed, and the last is refused.
  const long pid = dead_pid();
  fs::rename(out, dir.path() / ("res.tmp-" + std::to_string(pid)));
  ASSERT_EQ(run(out.string(), {{"a.txt", "x"}}), "");
  fs::rename(out, dir.path() / ("res.old-" + std::to_string(pid)));
  const fs::path mine = dir.path() / ("res.tmp-" + std::to_string(::getpid()));
  fs::create_directories(mine / "sub");
  write_text(mine / "sub" / "f.txt", "precious");
  const std::string error = run(out.string(), {{"a.txt", "y"}});
  EXPECT_NE(error.find("is in the way"), std::string::npos) << error;
  EXPECT_EQ(read(mine / "sub" / "f.txt"), "precious");
  EXPECT_EQ(read(dir.path() / ("res.tmp-" + std::to_string(pid)) / "a.txt"), "kept by hand");
  EXPECT_EQ(read(dir.path() / ("res.old-" + std::to_string(pid)) / "a.txt"), "x");
  // A marker whose pid is not the folder's is not this program's marker either.
  const fs::path odd = dir.path() / ("res.tmp-" + std::to_string(pid + 1));
  fs::create_directory(odd);
  write_text(odd / kStagingMarkerName, "12345\n");
  fs::remove_all(mine);
  ASSERT_EQ(run(out.string(), {{"a.txt", "z"}}), "");
  EXPECT_TRUE(fs::exists(odd));
}

TEST(OutputFolder, AManifestOfTheWrongShapeIsNotMavoidsAndDoesNotThrow) {
  TempDir dir;
  const fs::path out = dir.path() / "run";
  fs::create_directory(out);
  for (const char* manifest : {R"({"written_by": 1, "files": []})", R"({"written_by": "mavoid", "files": {}})",
                               R"({"written_by": "mavoid", "files": [{"name": 3, "bytes": 1, "fnv1a64": "x"}]})",
                               R"({"written_by": "mavoid", "files": [{"name": "a", "bytes": -1, "fnv1a64": "x"}]})",
                               "[]", "not json", ""}) {
    write_text(out / "manifest.json", manifest);
    EXPECT_FALSE(check_owned_output(out).owned) << manifest;
    const std::string error = run(out.string(), {{"a.txt", "x"}});
    EXPECT_NE(error.find("did not write"), std::string::npos) << manifest << ": " << error;
  }
}

TEST(OutputFolder, ALinkToAFileOrToNothingIsRefusedEvenForced) {
  TempDir dir;
  write_text(dir.path() / "notes.txt", "mine");
  fs::create_symlink(dir.path() / "notes.txt", dir.path() / "to-file");
  fs::create_symlink(dir.path() / "missing", dir.path() / "to-nothing");
  OutputFolderOptions force;
  force.force = true;
  EXPECT_NE(run(dir.file("to-file"), {{"a.txt", "x"}}, force).find("symbolic link to a file"), std::string::npos);
  EXPECT_NE(run(dir.file("to-nothing"), {{"a.txt", "x"}}, force).find("symbolic link to nothing"), std::string::npos);
  EXPECT_EQ(read(dir.path() / "notes.txt"), "mine");
}

TEST(OutputFolder, AnInputReadThroughAGdalVirtualPathCountsAsAnInput) {
  TempDir dir;
  const fs::path precious = dir.path() / "precious";
  fs::create_directory(precious);
  write_text(precious / "dem.zip", "zip bytes");
  OutputFolderOptions o;
  o.force = true;
  o.inputs = {"/vsizip/" + (precious / "dem.zip").string() + "/e.tif"};
  EXPECT_NE(run(precious.string(), {{"a.txt", "x"}}, o).find("an input of this run"), std::string::npos);
  o.inputs = {"/vsizip/{" + (precious / "dem.zip").string() + "}/e.tif"};
  EXPECT_NE(run(precious.string(), {{"a.txt", "x"}}, o).find("an input of this run"), std::string::npos);
  EXPECT_TRUE(fs::exists(precious / "dem.zip"));
}

TEST(OutputFolder, Fnv1a64MatchesThePublishedTestVectors) {
  // From the FNV reference test suite (Landon Curt Noll, test_fnv.c).
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

}  // namespace
}  // namespace mavoid::io

namespace mavoid::io {
namespace {

// A live command (the cockpit, mavoid sim on a link) is handed the first Ctrl-C and stops on
// its own, closing its records; the second still ends the process by the signal, as for every
// other command. In a child started afresh ("threadsafe"), with its own signal thread.
TEST(InterruptDeathTest, TheFirstSignalIsHandedToTheCommandAndTheSecondEndsTheProcess) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
    EXPECT_EXIT(
        {
          // At its default, as for a user's foreground run (a script's background job, which
          // may run these tests, starts with SIGINT ignored, and an ignored signal stays so).
          ::signal(sig, SIG_DFL);
          std::atomic<bool> stop{false};
          stop_on_first_interrupt(&stop);
          ::kill(::getpid(), sig);
          for (int i = 0; i < 400 && !stop; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
          if (!stop) ::_exit(3);  // the flag was never set
          std::fputs("handed over\n", stderr);
          ::kill(::getpid(), sig);
          std::this_thread::sleep_for(std::chrono::seconds(5));
          ::_exit(4);  // the second signal did not end the process
        },
        ::testing::KilledBySignal(sig), "handed over")
        << "signal " << sig;
  }
}

// Taken back (the scope of the hand-off left), the first signal ends the process again.
TEST(InterruptDeathTest, AHandOffTakenBackLeavesTheSignalToEndTheProcess) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        ::signal(SIGINT, SIG_DFL);
        std::atomic<bool> stop{false};
        { const InterruptHandOff hand_off(stop); }
        std::fputs("taken back\n", stderr);
        ::kill(::getpid(), SIGINT);
        std::this_thread::sleep_for(std::chrono::seconds(5));
        ::_exit(stop ? 5 : 4);  // handed over after all, or not ended
      },
      ::testing::KilledBySignal(SIGINT), "taken back");
}

}  // namespace
}  // namespace mavoid::io
