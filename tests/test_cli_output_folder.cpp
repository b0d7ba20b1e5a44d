// An output folder as a unit (issue 14, cli/output_folder.hpp), tried as users break it: a second
// writer, a folder of another run or command, a path that is a file, stale figures of an earlier
// run, a crash in the middle of a commit, orphan temporaries and a full disk.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/mount.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "cli_helpers.hpp"

namespace fs = std::filesystem;
using namespace armtune::test;

namespace {
[[maybe_unused]] const auto* const kScratch = add_scratch_dir("armtune_cli_folder_");

const std::string kSim = "simulate --config " + std::string(ARMTUNE_SOURCE_DIR) +
                         "/configs/paper.toml --plant analytic --set scenario.horizon=0.3 --set metrics.t_ss=0.1";

std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

TEST(OutputFolder, SecondWriterIsRefusedAtOnceNamingTheHolder) {
  const fs::path d = scratch_dir() / "locked";
  fs::create_directories(d / ".armtune");
  // This process holds the folder's lock as a running armtune would.
  const int fd = ::open((d / ".armtune/folder.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string holder = "pid " + std::to_string(::getpid()) + ", armtune tune\n";
  ASSERT_EQ(::write(fd, holder.data(), holder.size()), static_cast<ssize_t>(holder.size()));
  const CliOutput r = run_cli(kSim + " --out locked", "locked");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("in use by another armtune (pid " + std::to_string(::getpid()) + ", armtune tune)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(d / "record.json"));
  ::close(fd);  // released: the same command now runs
  const CliOutput ok = run_cli(kSim + " --out locked", "locked2");
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_TRUE(fs::exists(d / "record.json"));
}

TEST(OutputFolder, AnotherRunOrCommandIsRefusedUnlessForced) {
  ASSERT_EQ(run_cli(kSim + " --out mine", "mine1").code, 0);
  const std::string rec = read_text(scratch_dir() / "mine/record.json");
  // the same run again: allowed (same fingerprint)
  EXPECT_EQ(run_cli(kSim + " --out mine", "mine2").code, 0);
  // another run (another law) and another command: refused, nothing changed
  const CliOutput other = run_cli(kSim + " --controller itsmc --out mine", "mine3");
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.err.find("holds the results of another `armtune simulate` run"), std::string::npos) << other.err;
  const CliOutput cmd =
      run_cli("study --config " + std::string(ARMTUNE_SOURCE_DIR) + "/configs/study-quick.toml --out mine", "mine4");
  EXPECT_EQ(cmd.code, 2);
  EXPECT_NE(cmd.err.find("holds the results of `armtune simulate`, not of `armtune study`"), std::string::npos)
      << cmd.err;
  EXPECT_EQ(read_json(scratch_dir() / "mine/record.json")["controller"], nlohmann::json::parse(rec)["controller"]);
  // --force replaces them
  EXPECT_EQ(run_cli(kSim + " --controller itsmc --force --out mine", "mine5").code, 0);
  EXPECT_EQ(read_json(scratch_dir() / "mine/record.json")["controller"], "itsmc");
}

TEST(OutputFolder, PathThatIsAFileIsRefusedBeforeAnyWork) {
  std::ofstream(scratch_dir() / "plain") << "x";
  const CliOutput r = run_cli(kSim + " --out plain", "plain");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(first_line(r.err), "armtune: --out plain: is a file, not a folder");
  EXPECT_EQ(r.err.find("simulate rbf-iitsmc"), std::string::npos) << "work started: " << r.err;
}

TEST(OutputFolder, StaleFiguresOfAnEarlierRunAreRemoved) {
  ASSERT_EQ(run_cli(kSim + " --plots --out stale", "stale1").code, 0);
  const fs::path d = scratch_dir() / "stale";
  ASSERT_TRUE(fs::exists(d / "tracking.png"));
  ASSERT_EQ(run_cli(kSim + " --controller itsmc --force --out stale", "stale2").code, 0);
  EXPECT_EQ(read_json(d / "record.json")["controller"], "itsmc");
  for (const char* f : {"tracking.png", "errors.png", "torques.png", "tracking.gp"})
    EXPECT_FALSE(fs::exists(d / f)) << f << " of the first law left beside the second's record";
  EXPECT_TRUE(fs::exists(d / "timeseries.csv"));
}

TEST(OutputFolder, CrashInACommitIsRolledForwardAndOrphansAreCleaned) {
  ASSERT_EQ(run_cli(kSim + " --out crash", "crash1").code, 0);
  const fs::path d = scratch_dir() / "crash";
  std::ofstream(d / "record.json.tmp.999999999") << "orphan of a dead writer";
  // kill -9 after the first file of the new commit is moved
  ASSERT_EQ(::setenv("ARMTUNE_FAULT_COMMIT", "1", 1), 0);
  const CliOutput dead = run_cli(kSim + " --controller itsmc --force --out crash", "crash2");
  ::unsetenv("ARMTUNE_FAULT_COMMIT");
  EXPECT_EQ(dead.code, 137);
  EXPECT_TRUE(fs::exists(d / ".armtune/commit")) << "the commit point was passed";
  // the next armtune that opens the folder completes the new result before anything else
  const CliOutput next = run_cli(kSim + " --controller itsmc --out crash", "crash3");
  EXPECT_EQ(next.code, 0) << next.err;
  EXPECT_EQ(read_json(d / "record.json")["controller"], "itsmc");
  EXPECT_FALSE(fs::exists(d / ".armtune/commit"));
  EXPECT_FALSE(fs::exists(d / ".armtune/staging"));
  EXPECT_FALSE(fs::exists(d / "record.json.tmp.999999999"));
}

TEST(OutputFolder, FullDiskIsReportedWithThePathAndEarlierResultsStay) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to mount a small tmpfs";
  const fs::path m = scratch_dir() / "small";
  fs::create_directories(m);
  if (::mount("tmpfs", m.c_str(), "tmpfs", 0, "size=512k") != 0) GTEST_SKIP() << "cannot mount a tmpfs here";
  // a 0.3 s run fits; a 3 s one (ten times the time series) does not
  const CliOutput small = run_cli(kSim + " --out small/out", "full1");
  ASSERT_EQ(small.code, 0) << small.err;
  const std::string rec = read_text(m / "out/record.json");
  const CliOutput big = run_cli(kSim + " --set scenario.horizon=3 --force --out small/out", "full2");
  EXPECT_EQ(big.code, 1) << big.err;
  EXPECT_NE(big.err.find("No space left on device"), std::string::npos) << big.err;
  EXPECT_NE(big.err.find("small/out/.armtune/staging/timeseries.csv"), std::string::npos) << big.err;
  EXPECT_EQ(read_text(m / "out/record.json"), rec);
  EXPECT_FALSE(fs::exists(m / "out/.armtune/staging"));
  ::umount(m.c_str());
}

}  // namespace
