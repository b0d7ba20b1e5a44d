// Hangs and resources (issue 14), tried on the built binary: a thread that cannot be created is a
// clean error (exit 1, one line, no deadlock); the caps of [limits] refuse before any allocation
// (the bad-input table has the message rows); a study cut short in a commit and resumed writes
// the same summary bytes as an uninterrupted one; tune's re-run hint keeps the --set overrides.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <filesystem>
#include <string>

#include "cli_helpers.hpp"
#include "job_test_helpers.hpp"

namespace fs = std::filesystem;
using namespace armtune::test;

namespace {
[[maybe_unused]] const auto* const kScratch = add_scratch_dir("armtune_cli_resources_");

const std::string kSrc = ARMTUNE_SOURCE_DIR;
const std::string kTinyTune = "tune --config '" + kSrc +
                              "/configs/study-quick.toml' --set tuning.aspso.swarm_size=4 --set scenario.horizon=0.5 "
                              "--set metrics.t_ss=0.2 --budget 8";

TEST(CliResources, ThreadCreationFailureIsACleanError) {
  // The second worker thread of the process fails to start (ARMTUNE_FAULT_THREAD, the hook in
  // toolkit/src/parallel.cpp). `timeout` turns a deadlock into exit 124.
  const CliOutput r = run_shell(
      "ARMTUNE_FAULT_THREAD=2 timeout 60 " + armtune_bin() + " " + kTinyTune + " --threads 3 --out threads", "threads");
  EXPECT_EQ(r.code, 1) << r.err;
  const std::vector<std::string> err = lines(r.err);
  ASSERT_FALSE(err.empty());
  EXPECT_EQ(err.back(), "armtune: error: cannot start worker thread 2 of 2: Resource temporarily unavailable") << r.err;
  EXPECT_FALSE(fs::exists(scratch_dir() / "threads/record.json"));
  // Without the fault the same command runs (the hook is the only difference).
  const CliOutput ok = run_cli(kTinyTune + " --threads 3 --out threads", "threads_ok");
  EXPECT_EQ(ok.code, 0) << ok.err;
}

TEST(CliResources, AnOverlongHorizonIsRefusedBeforeItIsAllocated) {
  // With 2 GB of address space, allocating the 92 GB trace would end in std::bad_alloc (exit 1,
  // "error: std::bad_alloc"); the estimate refuses first, with exit 2 naming the key. Under
  // AddressSanitizer, whose shadow memory needs terabytes of address space, the run goes without
  // the limit (ASan stops the process on an allocation that large, so exit 2 still shows the
  // refusal came first).
#if defined(__SANITIZE_ADDRESS__)
  const std::string limit;
#else
  const std::string limit = "ulimit -v 2000000; ";
#endif
  const CliOutput r = run_shell(limit + armtune_bin() + " simulate --config '" + kSrc +
                                    "/configs/paper.toml' --plant analytic --set scenario.horizon=1e5 --out long",
                                "long");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("scenario.horizon = 100000: needs ~92501 MB"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(scratch_dir() / "long"));
}

TEST(CliResources, AStudyCutShortInACommitResumesToTheSameSummaryBytes) {
  const std::string study = "study --config '" + kSrc +
                            "/configs/study-quick.toml' --set tuning.aspso.swarm_size=4 --set tuning.pso.swarm_size=4 "
                            "--set scenario.horizon=0.5 --set metrics.t_ss=0.2 --budget 8 --optimizers aspso,pso "
                            "--runs 2 --threads 1";
  const fs::path one = scratch_dir() / "whole", cut = scratch_dir() / "cut";
  ASSERT_EQ(run_cli(study + out_flag(one), "whole").code, 0);
  // kill -9 (the fault hook ARMTUNE_FAULT_COMMIT) after the second file of a run's commit, twice:
  // the first process dies in its first run's commit (past the commit point); the second rolls
  // that run forward when it takes its lock and dies in the next run's commit.
  const CliOutput dead =
      run_shell("ARMTUNE_FAULT_COMMIT=2 " + armtune_bin() + " " + study + out_flag(cut) +
                    " --runs 1; ARMTUNE_FAULT_COMMIT=2 " + armtune_bin() + " " + study + out_flag(cut),
                "cut");
  EXPECT_EQ(dead.code, 137) << dead.err;
  EXPECT_FALSE(fs::exists(cut / "summary.csv"));
  const CliOutput resumed = run_cli(study + out_flag(cut), "resumed");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  // The run cut short past its commit point is completed, not recomputed (4 runs, 3 to do).
  EXPECT_NE(resumed.err.find("3/4 runs done"), std::string::npos) << resumed.err;
  for (const char* f : {"summary.csv", "summary.md"})
    EXPECT_EQ(read_text(one / f), read_text(cut / f)) << f << " differs from the uninterrupted study's";
  expect_same_results(one, cut);
}

TEST(CliResources, TuneReRunHintKeepsTheSetOverrides) {
  const CliOutput r = run_cli(kTinyTune + " --threads 1 --out hint", "hint");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("--set 'scenario.horizon=0.5' --set 'metrics.t_ss=0.2' --params hint/best_params.toml"),
            std::string::npos)
      << r.out;
}

}  // namespace
