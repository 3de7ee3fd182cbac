// StagedOutput (all-or-nothing output sets) and the temporary registry behind it (cleanup on
// signals, stale temporaries of dead processes).
#include "common/staged_output.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "common/atomic_file.h"
#include "common/temporary_registry.h"
#include "tests/common/scratch_directory.h"

namespace slung {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class StagedOutputTest : public slung::test::ScratchDirectoryTest {
 protected:
  std::string Read(const fs::path& p) const {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  // Everything below `root`, as relative paths, including hidden entries.
  std::set<std::string> Tree(const fs::path& root) const {
    std::set<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(root)) {
      names.insert(fs::relative(e.path(), root).string());
    }
    return names;
  }
  // The PID of a process that has exited (reaped), for stale-temporary names.
  static pid_t DeadPid() {
    const pid_t pid = ::fork();
    if (pid == 0) ::_exit(0);
    ::waitpid(pid, nullptr, 0);
    return pid;
  }
};

TEST_F(StagedOutputTest, CommitIntoAMissingDirectoryCreatesItWithTheWholeSet) {
  const fs::path target = dir_ / "a" / "b" / "out";
  {
    StagedOutput out(target.string());
    EXPECT_FALSE(fs::exists(target));
    WriteFileAtomically(out.Staged("x.csv"), "x");
    fs::create_directories(out.Staged("plots"));
    WriteFileAtomically(out.Staged("plots/p.png"), "p");
    EXPECT_EQ(out.Final(out.Staged("plots/p.png")), (target / "plots" / "p.png").string());
    EXPECT_FALSE(fs::exists(target)) << "nothing visible before the commit";
    out.Commit();
  }
  EXPECT_EQ(Tree(target), (std::set<std::string>{"x.csv", "plots", "plots/p.png"}));
  EXPECT_EQ(Tree(dir_), (std::set<std::string>{"a", "a/b", "a/b/out", "a/b/out/x.csv",
                                               "a/b/out/plots", "a/b/out/plots/p.png"}));
}

TEST_F(StagedOutputTest, CommitReplacesFilesAndWholeDirectoriesAndKeepsOthers) {
  const fs::path target = dir_ / "out";
  fs::create_directories(target / "plots");
  WriteFileAtomically((target / "x.csv").string(), "old x");
  WriteFileAtomically((target / "mine.txt").string(), "user file");
  WriteFileAtomically((target / "plots" / "old.png").string(), "old plot");
  StagedOutput out(target.string());
  WriteFileAtomically(out.Staged("x.csv"), "new x");
  fs::create_directories(out.Staged("plots"));
  WriteFileAtomically(out.Staged("plots/new.png"), "new plot");
  out.Commit();
  EXPECT_EQ(Read(target / "x.csv"), "new x");
  EXPECT_EQ(Read(target / "mine.txt"), "user file");
  // No mix of old and new figures: plots/ is the new one.
  EXPECT_EQ(Tree(target), (std::set<std::string>{"x.csv", "mine.txt", "plots", "plots/new.png"}));
}

TEST_F(StagedOutputTest, WithoutCommitTheTargetIsUntouched) {
  const fs::path target = dir_ / "out";
  fs::create_directories(target);
  WriteFileAtomically((target / "summary.json").string(), "old");
  {
    StagedOutput out(target.string());
    WriteFileAtomically(out.Staged("trajectory.csv"), "new");
    WriteFileAtomically(out.Staged("summary.json"), "new");
  }  // e.g. an exception between the writes and the commit
  EXPECT_EQ(Tree(target), (std::set<std::string>{"summary.json"}));
  EXPECT_EQ(Read(target / "summary.json"), "old");
  { StagedOutput missing((dir_ / "never" / "out").string()); }
  EXPECT_FALSE(fs::exists(dir_ / "never")) << "a failed run leaves no empty directory";
}

// An error about a staged file names the path the user asked for, also after the StagedOutput
// is gone (the error is reported after unwinding), for every set of the process.
TEST_F(StagedOutputTest, ErrorMessagesNameTheFinalPaths) {
  std::string message;
  {
    StagedOutput a((dir_ / "a").string());
    StagedOutput b((dir_ / "b" / "out").string());
    message = "cannot write " + a.Staged("x.csv") + ": No space left; then " +
              a.Staged("plots/p.png") + ", " + b.Staged("s.json") + " and " + a.Staged("x.csv");
    EXPECT_EQ(WithFinalPaths(message), "cannot write " + (dir_ / "a" / "x.csv").string() +
                                           ": No space left; then " +
                                           (dir_ / "a" / "plots" / "p.png").string() + ", " +
                                           (dir_ / "b" / "out" / "s.json").string() + " and " +
                                           (dir_ / "a" / "x.csv").string());
  }
  EXPECT_EQ(WithFinalPaths(message).find(".slung-stage"), std::string::npos) << message;
  EXPECT_NE(WithFinalPaths(message).find((dir_ / "a" / "plots" / "p.png").string()),
            std::string::npos);
  EXPECT_EQ(WithFinalPaths("nothing staged here: /tmp/x.csv"), "nothing staged here: /tmp/x.csv");
  EXPECT_FALSE(fs::exists(dir_ / "b")) << "nothing committed, nothing left";
}

TEST_F(StagedOutputTest, RejectsBadTargetsBeforeAnyWork) {
  EXPECT_THAT([] { StagedOutput out(""); },
              ::testing::ThrowsMessage<FileError>(HasSubstr("the output path is empty")));
  std::string long_name(4060, 'a');
  long_name[200] = '/';  // components stay short: the length alone is refused
  const std::string long_path = (dir_ / long_name).string();
  EXPECT_THAT([&] { StagedOutput out(long_path); },
              ::testing::ThrowsMessage<FileError>(HasSubstr("characters long")));
  EXPECT_THAT([&] { StagedOutput out((dir_ / std::string(300, 'n')).string()); },
              ::testing::ThrowsMessage<FileError>(HasSubstr("longer than 255")));
  WriteFileAtomically((dir_ / "file").string(), "x");
  EXPECT_THAT([&] { StagedOutput out((dir_ / "file").string()); },
              ::testing::ThrowsMessage<FileError>(HasSubstr("exists and is not a directory")));
  EXPECT_THAT([&] { StagedOutput out((dir_ / "file" / "sub").string()); },
              ::testing::ThrowsMessage<FileError>(HasSubstr("exists and is not a directory")));
  EXPECT_EQ(Listing(), (std::set<std::string>{"file"}));
}

TEST_F(StagedOutputTest, StaleTemporariesOfDeadProcessesAreRemoved) {
  const std::string dead = std::to_string(DeadPid());
  const std::string alive = TemporaryPidTag();
  fs::create_directories(dir_ / (".slung-stage-" + dead + "-0-1") / "figures");
  WriteFileAtomically((dir_ / ("summary.json.tmp-" + dead + "-3-ab")).string(), "stale");
  fs::create_directories(dir_ / ("slung_plot_" + dead + "_Xy12ab"));
  fs::create_directories(dir_ / (".slung-stage-" + alive + "-0-1"));  // ours: in use
  WriteFileAtomically((dir_ / "keep.tmp-notapid").string(), "user");
  EXPECT_EQ(RemoveStaleTemporaries(dir_.string()), 3);
  EXPECT_EQ(Listing(),
            (std::set<std::string>{".slung-stage-" + alive + "-0-1", "keep.tmp-notapid"}));
  {
    StagedOutput out((dir_ / "out").string());  // also sweeps its directory
  }
  EXPECT_EQ(Listing(),
            (std::set<std::string>{".slung-stage-" + alive + "-0-1", "keep.tmp-notapid"}));
}

TEST_F(StagedOutputTest, SignalSafeRemovalTakesAWholeTree) {
  fs::create_directories(dir_ / "t" / "a" / "b" / "c");
  for (int i = 0; i < 300; ++i) {  // more entries than one getdents64 buffer holds
    // A stream: GCC 12 at -O3 misreports string concatenation in loops (-Wstringop-overflow).
    std::ostringstream name;
    name << "f" << i;
    WriteFileAtomically((dir_ / "t" / "a" / name.str()).string(), "x");
  }
  WriteFileAtomically((dir_ / "t" / "a" / "b" / "c" / "deep").string(), "x");
  fs::create_symlink(dir_, dir_ / "t" / "link");  // removed as a link, not followed
  EXPECT_TRUE(RemoveTreeSignalSafe((dir_ / "t").c_str()));
  EXPECT_EQ(Listing(), std::set<std::string>{});
  EXPECT_TRUE(RemoveTreeSignalSafe((dir_ / "absent").c_str()));
}

// A child process stages a file, then is sent `sig`; returns its wait status.
int StageAndSignal(const fs::path& target, int sig, bool defer, std::string* staging) {
  int fds[2];
  if (::pipe(fds) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    InstallTemporaryCleanup();
    StagedOutput out(target.string());
    WriteFileAtomically(out.Staged("trajectory.csv"), std::string(1 << 20, 'x'));
    std::optional<SignalCleanupDeferral> hold;
    if (defer) hold.emplace();
    const std::string path = out.staging() + "\n";
    if (::write(fds[1], path.data(), path.size()) < 0) ::_exit(10);
    if (defer) {
      ::raise(sig);  // held back: the commit runs, then the signal ends the process
      out.Commit();
      hold.reset();
      ::_exit(11);  // not reached
    }
    for (;;) ::pause();
  }
  ::close(fds[1]);
  char buffer[4096];
  std::string line;
  ssize_t n;
  while (line.find('\n') == std::string::npos && (n = ::read(fds[0], buffer, sizeof(buffer))) > 0) {
    line.append(buffer, static_cast<size_t>(n));
  }
  ::close(fds[0]);
  *staging = line.substr(0, line.find('\n'));
  if (!defer) ::kill(pid, sig);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

TEST_F(StagedOutputTest, SigtermAndSigintRemoveTheStagingDirectory) {
  for (int sig : {SIGTERM, SIGINT}) {
    std::string staging;
    const int status = StageAndSignal(dir_ / "out", sig, /*defer=*/false, &staging);
    ASSERT_TRUE(WIFSIGNALED(status)) << status;
    EXPECT_EQ(WTERMSIG(status), sig);
    EXPECT_FALSE(staging.empty());
    EXPECT_FALSE(fs::exists(staging)) << staging;
    EXPECT_EQ(Listing(), std::set<std::string>{}) << "signal " << sig;
  }
}

TEST_F(StagedOutputTest, ASignalDuringTheCommitWaitsForIt) {
  std::string staging;
  const int status = StageAndSignal(dir_ / "out", SIGTERM, /*defer=*/true, &staging);
  ASSERT_TRUE(WIFSIGNALED(status)) << status;
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  EXPECT_EQ(Tree(dir_ / "out"), std::set<std::string>{"trajectory.csv"});
  EXPECT_EQ(fs::file_size(dir_ / "out" / "trajectory.csv"), 1u << 20);
}

}  // namespace
}  // namespace slung
