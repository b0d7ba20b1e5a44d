// `--mpi` (issue 15), built only with ARMTUNE_MPI: `mpirun --oversubscribe -np 3` and `-np 2`
// give the same results as one process (study, benchmark and sweep-boundary; timing fields excepted,
// job_test_helpers.hpp); resume works across modes (a shard first, MPI for the rest); a worker
// rank that aborts after its first job takes the run down with a non-zero exit, rank 0 names
// the jobs not finished, and a plain re-run completes them to the same results.
// Open MPI refuses to run as root without the two OMPI_ALLOW_* variables: they are set here, on
// these command lines only.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>

#include "job_test_helpers.hpp"

namespace armtune {
namespace {

namespace fs = std::filesystem;

const std::string kStudy = test::tiny_study();
const std::string kSweep = test::tiny_sweep("delta");

[[maybe_unused]] const auto* const kScratch = test::add_scratch_dir("armtune_mpi_cli_");

std::string mpirun(int ranks, const std::string& env = "") {
  return "env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 " + env +
         " '" + std::string(ARMTUNE_MPIEXEC) + "' --oversubscribe -np " + std::to_string(ranks) + " " +
         test::armtune_bin() + " ";
}

const fs::path& single(const std::string& cmd, const std::string& name) {
  static std::map<std::string, fs::path> done;
  auto it = done.find(name);
  if (it != done.end()) return it->second;
  const fs::path p = test::scratch_dir() / name;
  const test::CliOutput r = test::run_cli(cmd + test::out_flag(p), name);
  EXPECT_EQ(r.code, 0) << r.err;
  return done.emplace(name, p).first->second;
}

TEST(CliMpi, StudyOnThreeAndTwoRanksEqualsOneProcess) {
  const fs::path& one = single(kStudy, "study_single");
  for (int ranks : {3, 2}) {
    const fs::path d = test::scratch_dir() / ("study_np" + std::to_string(ranks));
    const test::CliOutput r = test::run_shell(mpirun(ranks) + kStudy + test::out_flag(d) + " --mpi", "study_mpi");
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_NE(r.err.find("on rank 1"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("on rank 0"), std::string::npos) << "rank 0 only coordinates";
    EXPECT_NE(r.out.find("wrote"), std::string::npos) << r.out;
    test::expect_same_results(one, d);
  }
}

TEST(CliMpi, SweepBoundaryOnThreeRanksEqualsOneProcess) {
  const fs::path& one = single(kSweep, "sweep_single");
  const fs::path d = test::scratch_dir() / "sweep_np3";
  const test::CliOutput r = test::run_shell(mpirun(3) + kSweep + test::out_flag(d) + " --mpi", "sweep_mpi");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  test::expect_same_results(one, d);
}

TEST(CliMpi, BenchmarkOnThreeRanksEqualsOneProcess) {
  const std::string cmd = test::tiny_benchmark();
  const fs::path& one = single(cmd, "benchmark_single");
  const fs::path d = test::scratch_dir() / "benchmark_np3";
  const test::CliOutput r = test::run_shell(mpirun(3) + cmd + test::out_flag(d) + " --mpi", "benchmark_mpi");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.err.find("on rank 2"), std::string::npos) << r.err;
  // Every validation.csv travels back to rank 0 with its run's other files.
  test::expect_same_results(one, d);
  EXPECT_EQ(test::read_text(one / "benchmark.csv"), test::read_text(d / "benchmark.csv"));
}

TEST(CliMpi, ResumesAShardedRun) {
  const fs::path& one = single(kStudy, "study_single");
  const fs::path d = test::scratch_dir() / "study_shard_then_mpi";
  const test::CliOutput s = test::run_cli(kStudy + test::out_flag(d) + " --shard 2/3", "shard");
  ASSERT_EQ(s.code, 0) << s.err;
  const test::CliOutput r = test::run_shell(mpirun(2) + kStudy + test::out_flag(d) + " --mpi", "after_shard");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("skipping 1 finished runs (of 4); 3 to do"), std::string::npos) << r.err;
  test::expect_same_results(one, d);
}

TEST(CliMpi, AKilledWorkerLeavesJobsThatAPlainRerunCompletes) {
  const fs::path& one = single(kStudy, "study_single");
  const fs::path d = test::scratch_dir() / "study_killed";
  const test::CliOutput r =
      test::run_shell(mpirun(3, "ARMTUNE_TEST_MPI_ABORT_RANK=2") + kStudy + test::out_flag(d) + " --mpi", "killed");
  EXPECT_NE(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("not finished"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "summary.csv"));
  int finished = 0;
  for (const char* o : {"aspso", "pso"})
    for (const char* k : {"1", "2"}) finished += fs::exists(d / "runs" / o / k / "record.json") ? 1 : 0;
  EXPECT_LT(finished, 4) << "rank 2's first job was never sent";

  const test::CliOutput again = test::run_cli(kStudy + test::out_flag(d), "after_kill");
  ASSERT_EQ(again.code, 0) << again.err;
  test::expect_same_results(one, d);
}

// The MPI calls are a module the binary opens only under --mpi: a plain run does not load Open
// MPI, and a binary whose module is missing refuses --mpi with one line, exit 2, nothing written.
TEST(CliMpi, TheModuleIsLoadedOnlyUnderMpi) {
  const test::CliOutput deps = test::run_shell("readelf -d " + test::armtune_bin(), "readelf");
  ASSERT_EQ(deps.code, 0) << deps.err;
  EXPECT_EQ(deps.out.find("libmpi"), std::string::npos) << "the binary must not need Open MPI";
  const fs::path d = test::scratch_dir() / "study_no_module";
  const test::CliOutput r =
      test::run_shell(test::armtune_without_modules() + " " + kStudy + test::out_flag(d) + " --mpi", "no_module");
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("--mpi: cannot load the module armtune_mpi.so"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d));
}

}  // namespace
}  // namespace armtune
