// Job lists without MPI (issue 15): `--shard k/N` slices of study and sweep-boundary run at the
// same time into one folder, then a plain re-run only summarises — with the same results as one
// process (every best_params.toml, record, convergence log and the summary's cost and statistics
// columns byte for byte; timing fields excepted, job_test_helpers.hpp); a job whose lock another
// process holds is left to it (and the run says it is not complete); bad --shard values refused
// with exit code 2 and nothing written. Shards of a benchmark (its validation.csv files too) and
// of a weight sweep, run one after the other, equal one process.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "job_test_helpers.hpp"

namespace armtune {
namespace {

namespace fs = std::filesystem;

const std::string kStudy = test::tiny_study();
const std::string kSweep = test::tiny_sweep("Phi");

[[maybe_unused]] const auto* const kScratch = test::add_scratch_dir("armtune_jobs_cli_");

// The one-process outputs, computed once per program.
const fs::path& single_study() {
  static const fs::path d = [] {
    const fs::path p = test::scratch_dir() / "study_single";
    const test::CliOutput r = test::run_cli(kStudy + test::out_flag(p), "study_single");
    EXPECT_EQ(r.code, 0) << r.err;
    return p;
  }();
  return d;
}

TEST(CliJobs, TwoShardsAtOnceThenASummaryEqualOneProcess) {
  const fs::path d = test::scratch_dir() / "study_shards";
  const std::string a = test::armtune_bin() + " " + kStudy + test::out_flag(d);
  const test::CliOutput both = test::run_shell(a + " --shard 1/2 2>shard1.err & " + a +
                                                   " --shard 2/2 2>shard2.err; s2=$?; wait $!; s1=$?; "
                                                   "exit $((s1 + s2))",
                                               "shards");
  ASSERT_EQ(both.code, 0) << test::read_text(test::scratch_dir() / "shard1.err")
                          << test::read_text(test::scratch_dir() / "shard2.err");
  // Whether the shard that finished last found every job done (and summarised) depends on timing.
  // Job j belongs to shard j mod 2 + 1: shard 1 ran aspso 1 and pso 1.
  EXPECT_NE(test::read_text(test::scratch_dir() / "shard1.err").find("aspso run 1/2"), std::string::npos);
  EXPECT_EQ(test::read_text(test::scratch_dir() / "shard1.err").find("aspso run 2/2"), std::string::npos);

  const test::CliOutput summary = test::run_cli(kStudy + test::out_flag(d), "shards_summary");
  ASSERT_EQ(summary.code, 0) << summary.err;
  EXPECT_NE(summary.err.find("skipping 4 finished runs (of 4); 0 to do"), std::string::npos) << summary.err;
  test::expect_same_results(single_study(), d);
  // Locks live in the units' bookkeeping (.armtune/), never beside the results.
  for (const auto& e : fs::recursive_directory_iterator(d))
    if (e.path().extension() == ".lock") {
      EXPECT_EQ(e.path().parent_path().filename(), ".armtune") << e.path();
    }
}

TEST(CliJobs, AJobLockedByAnotherProcessIsLeftToIt) {
  const fs::path d = test::scratch_dir() / "study_locked";
  fs::create_directories(d / "runs" / "pso" / "2" / ".armtune");
  const std::string lock = (d / "runs" / "pso" / "2" / ".armtune" / "folder.lock").string();  // the job's unit lock
  const int fd = ::open(lock.c_str(), O_CREAT | O_RDWR, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  const test::CliOutput held = test::run_cli(kStudy + test::out_flag(d), "locked");
  EXPECT_EQ(held.code, 1) << held.err;
  EXPECT_NE(held.err.find("held by another process, left to it: pso run 2/2"), std::string::npos) << held.err;
  EXPECT_FALSE(fs::exists(d / "runs" / "pso" / "2" / "record.json"));
  EXPECT_FALSE(fs::exists(d / "summary.csv"));
  ::unlink(lock.c_str());
  ::close(fd);

  const test::CliOutput rest = test::run_cli(kStudy + test::out_flag(d), "unlocked");
  ASSERT_EQ(rest.code, 0) << rest.err;
  EXPECT_NE(rest.err.find("skipping 3 finished runs (of 4); 1 to do"), std::string::npos) << rest.err;
  test::expect_same_results(single_study(), d);
}

TEST(CliJobs, SweepBoundaryShardsEqualOneProcess) {
  const fs::path one = test::scratch_dir() / "sweep_single", d = test::scratch_dir() / "sweep_shards";
  const test::CliOutput single = test::run_cli(kSweep + test::out_flag(one), "sweep_single");
  ASSERT_EQ(single.code, 0) << single.err;
  EXPECT_FALSE(fs::exists(one / "points")) << "a plain sweep writes no per-point files, as before";
  for (const char* k : {"1/3", "3/3", "2/3"}) {
    const test::CliOutput s = test::run_cli(kSweep + test::out_flag(d) + " --shard " + k, "sweep_shard");
    ASSERT_EQ(s.code, 0) << s.err;
  }
  EXPECT_TRUE(fs::exists(d / "fit.json")) << "the last shard finds every point done and summarises";
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(fs::exists(d / "points" / std::to_string(k) / "point.json")) << k;
  test::expect_same_results(one, d);
  // A plain re-run reads the points back instead of simulating them again: the same summary.
  const test::CliOutput again = test::run_cli(kSweep + test::out_flag(d), "sweep_again");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.err.find("skipping 5 finished points"), std::string::npos) << again.err;
  test::expect_same_results(one, d);
}

// Runs `cmd` as shards `slices` one after the other into `d`; the last finds every job done and
// summarises (the earlier ones do not).
void run_shards(const std::string& cmd, const fs::path& d, const std::vector<std::string>& slices) {
  for (std::size_t i = 0; i < slices.size(); ++i) {
    const test::CliOutput s = test::run_cli(cmd + test::out_flag(d) + " --shard " + slices[i], "shard");
    ASSERT_EQ(s.code, 0) << slices[i] << ": " << s.err;
    const bool last = i + 1 == slices.size();
    EXPECT_EQ(s.err.find("so no summary yet") == std::string::npos, last) << slices[i] << ": " << s.err;
  }
}

TEST(CliJobs, BenchmarkShardsEqualOneProcess) {
  const std::string cmd = test::tiny_benchmark();
  const fs::path one = test::scratch_dir() / "benchmark_single", d = test::scratch_dir() / "benchmark_shards";
  const test::CliOutput single = test::run_cli(cmd + test::out_flag(one), "benchmark_single");
  ASSERT_EQ(single.code, 0) << single.err;
  run_shards(cmd, d, {"2/2", "1/2"});
  // benchmark.csv, summary.csv/md, every best_params.toml, validation.csv, record and log.
  test::expect_same_results(one, d);
  for (const char* law : {"itsmc", "rbf-iitsmc"}) {
    for (const char* r : {"1", "2"}) {
      EXPECT_TRUE(fs::exists(d / "runs" / law / r / "validation.csv")) << law << r;
    }
  }
  EXPECT_EQ(test::read_text(one / "benchmark.csv"), test::read_text(d / "benchmark.csv"));
  EXPECT_EQ(test::read_text(one / "summary.csv"), test::read_text(d / "summary.csv"));
}

TEST(CliJobs, SweepWeightsShardsEqualOneProcess) {
  const std::string cmd = test::tiny_sweep_weights();
  const fs::path one = test::scratch_dir() / "weights_single", d = test::scratch_dir() / "weights_shards";
  const test::CliOutput single = test::run_cli(cmd + test::out_flag(one), "weights_single");
  ASSERT_EQ(single.code, 0) << single.err;
  run_shards(cmd, d, {"1/2", "2/2"});
  test::expect_same_results(one, d);
}

TEST(CliJobs, AShardOfAnotherRunIsRefusedAndForceWaitsForTheShardsToEnd) {
  const fs::path d = test::scratch_dir() / "study_other";
  ASSERT_EQ(test::run_cli(kStudy + test::out_flag(d) + " --shard 1/2", "other1").code, 0);
  const std::string other = kStudy + " --set scenario.horizon=0.6" + test::out_flag(d) + " --shard 2/2";
  const test::CliOutput refused = test::run_cli(other, "other2");
  EXPECT_EQ(refused.code, 2) << refused.err;
  EXPECT_NE(refused.err.find("holds the results of another `armtune study` run"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("config.scenario.horizon: 0.5 -> 0.6"), std::string::npos) << refused.err;
  // A shard of the first run still working (this process holds the folder as a shard does):
  // --force must not pull its folder away.
  const int fd = ::open((d / ".armtune" / "folder.lock").c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_SH | LOCK_NB), 0);
  const test::CliOutput busy = test::run_cli(other + " --force", "other3");
  EXPECT_EQ(busy.code, 2) << busy.err;
  EXPECT_NE(busy.err.find("still use; --force can replace them once they end"), std::string::npos) << busy.err;
  EXPECT_TRUE(fs::exists(d / "runs" / "aspso" / "1" / "record.json"));
  // A plain run (exclusive) is refused while the shard holds the folder, naming it.
  const test::CliOutput plain = test::run_cli(kStudy + test::out_flag(d), "other4");
  EXPECT_EQ(plain.code, 2) << plain.err;
  EXPECT_NE(plain.err.find("in use by another armtune"), std::string::npos) << plain.err;
  ::close(fd);
  // Once it ended, --force replaces the first run: its runs are gone, the new slice is there.
  const test::CliOutput forced = test::run_cli(other + " --force", "other5");
  ASSERT_EQ(forced.code, 0) << forced.err;
  EXPECT_FALSE(fs::exists(d / "runs" / "aspso" / "1")) << "a run of the replaced study";
  EXPECT_TRUE(fs::exists(d / "runs" / "aspso" / "2" / "record.json"));
  EXPECT_EQ(test::read_json(d / "runs" / "aspso" / "2" / "record.json")["config"]["scenario"]["horizon"], 0.6);
}

TEST(CliJobs, BadShardsAreRefusedBeforeAnyWork) {
  for (const char* bad : {"0/2", "3/2", "2", "1/0", "a/b", "1/2/3", "-1/2", "1/-2", ""}) {
    const fs::path d = test::scratch_dir() / "bad_shard";
    fs::remove_all(d);
    const test::CliOutput r = test::run_cli(kStudy + test::out_flag(d) + " --shard '" + bad + "'", "bad_shard");
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--shard"), std::string::npos) << bad << ": " << r.err;
    EXPECT_FALSE(fs::exists(d)) << bad;
  }
}

}  // namespace
}  // namespace armtune
