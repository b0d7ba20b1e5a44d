// `armtune benchmark` (issue 11) on a tiny problem (2 laws, 2 runs, 0.5 s on the analytic plant,
// swarms of 4, 8 evaluations per run, four validation scenarios): the files and the exact
// benchmark.csv header; a validation run that diverges is a row with its penalty; each run's training row reproduces
// the tuned J bit for bit (the θ is read back from best_params.toml); the CSVs are byte-identical at 1 and 2 threads
// and after one run's files are deleted and the benchmark re-run (only that run is recomputed); a bad --laws or --law
// is refused with exit 2, one line and nothing written. Also `tune --law`.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_helpers.hpp"

namespace armtune {
namespace {

namespace fs = std::filesystem;

const std::string kSource = ARMTUNE_SOURCE_DIR;

[[maybe_unused]] const auto* const kScratch = test::add_scratch_dir("armtune_bm_cli_");

// The tiny benchmark's config (and its multisine scenario file) in the scratch directory.
std::string tiny_config() {
  const fs::path c = test::scratch_dir() / "tiny.toml";
  if (fs::exists(c)) return c.string();
  std::ofstream(c)
      << "base = \"" << kSource << "/configs/benchmark-quick.toml\"\n"
      << "[scenario]\nhorizon = 0.5\nimpact = []\n[metrics]\nt_ss = 0.2\n"
      << "[tuning]\nbudget = 8\niterations = 1\n[tuning.aspso]\nswarm_size = 4\n"
      << "[benchmark]\nlaws = [\"itsmc\", \"rbf-iitsmc\"]\nruns = 2\nseed_base = 3\n"
      << "[[benchmark.validation]]\nname = \"multisine\"\nconfig = \"tiny-multisine.toml\"\n"
      << "[[benchmark.validation]]\nname = \"ode\"\nset = [\"plant.kind=\\\"ode\\\"\"]\n"
      << "[[benchmark.validation]]\nname = \"heavy\"\n"
      << "set = [\"scenario.perturbation.mass_factor=1.4\", \"scenario.perturbation.inertia_factor=1.4\"]\n"
      // an error bound just above e(0): every law's run there diverges at once
      << "[[benchmark.validation]]\nname = \"tight\"\nset = [\"scenario.max_abs_error=0.0501\"]\n";
  std::ofstream(test::scratch_dir() / "tiny-multisine.toml")
      << "base = \"tiny.toml\"\n[scenario.reference]\noffset = 0.0\n"
      << "[[scenario.reference.component]]\namplitude = 0.3\nomega = 1.5\nphase = 0.0\n"
      << "[[scenario.reference.component]]\namplitude = 0.1\nomega = 6.0\nphase = 0.0\n";
  return c.string();
}

std::string benchmark_cmd(const fs::path& out, int threads) {
  return "benchmark --config '" + tiny_config() + "' --threads " + std::to_string(threads) + " --out '" + out.string() +
         "'";
}

TEST(CliBenchmark, RunsReproducesTheTunedJResumesAndIsThreadIndependent) {
  const fs::path d1 = test::scratch_dir() / "b1", d2 = test::scratch_dir() / "b2";
  const test::CliOutput one = test::run_cli(benchmark_cmd(d1, 1), "b1");
  ASSERT_EQ(one.code, 0) << one.err;
  const test::CliOutput two = test::run_cli(benchmark_cmd(d2, 2), "b2");
  ASSERT_EQ(two.code, 0) << two.err;

  const std::vector<std::string> rows = test::lines(test::read_text(d1 / "benchmark.csv"));
  ASSERT_EQ(rows.size(), 1u + 2 * 2 * 5);  // header + laws x runs x (training + 4 validation)
  EXPECT_EQ(rows[0], "law,run,seed,scenario,J,mae_ss_mean,mae_ss_max,chatter_pp_mean,max_tau_ratio,status");
  for (const char* law : {"itsmc", "rbf-iitsmc"})
    for (const char* r : {"1", "2"}) {
      const fs::path run = d1 / "runs" / law / r;
      for (const char* f : {"best_params.toml", "record.json", "validation.csv"}) EXPECT_TRUE(fs::exists(run / f));
      // the training row is the tuned θ re-simulated: the optimiser's best J, to the last bit
      const double best = test::read_json(run / "record.json")["best_J"].get<double>();
      bool found = false;
      for (const std::string& l : rows) {
        const std::vector<std::string> f = test::split_csv(l);
        if (f[0] == law && f[1] == r && f[3] == "training") {
          found = true;
          EXPECT_EQ(std::strtod(f[4].c_str(), nullptr), best) << law << " " << r;
          EXPECT_EQ(f[9], "ok");
        }
      }
      EXPECT_TRUE(found) << law << " " << r;
    }
  // a diverged validation run is a row with its status and the (finite) penalty, not a failure
  for (const std::string& l : rows) {
    const std::vector<std::string> f = test::split_csv(l);
    if (f[3] != "tight") continue;
    EXPECT_EQ(f[9], "diverged") << l;
    EXPECT_GT(std::strtod(f[4].c_str(), nullptr), 1e6) << l;  // above cost.ceiling
  }
  const std::vector<std::string> summary = test::lines(test::read_text(d1 / "summary.csv"));
  ASSERT_EQ(summary.size(), 1u + 2 * 5);
  const std::vector<std::string> itsmc = test::split_csv(summary[1]);
  EXPECT_EQ(itsmc[0] + "/" + itsmc[1], "itsmc/training");
  EXPECT_FALSE(itsmc[12].empty());  // mwu_p against rbf-iitsmc
  EXPECT_EQ(test::split_csv(summary[6])[0], "rbf-iitsmc");
  EXPECT_EQ(test::split_csv(summary[6])[12], "");  // rbf-iitsmc is not tested against itself

  for (const char* f : {"benchmark.csv", "summary.csv", "summary.md"})
    EXPECT_EQ(test::read_text(d1 / f), test::read_text(d2 / f)) << f << " differs between 1 and 2 threads";

  // Resume: delete one run's files; only that run is recomputed, to the same bytes.
  const std::string csv = test::read_text(d2 / "benchmark.csv");
  fs::remove_all(d2 / "runs" / "itsmc" / "2");
  fs::remove(d2 / "benchmark.csv");
  const test::CliOutput again = test::run_cli(benchmark_cmd(d2, 2), "b3");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.err.find("skipping 3 finished runs (of 4); 1 to do"), std::string::npos) << again.err;
  EXPECT_EQ(test::read_text(d2 / "benchmark.csv"), csv);
  EXPECT_EQ(test::read_text(d2 / "summary.csv"), test::read_text(d1 / "summary.csv"));
}

TEST(CliBenchmark, BadLawsAreRefusedWithOneLineAndNothingWritten) {
  const fs::path d = test::scratch_dir() / "bad";
  for (const std::string& opt : {std::string("--laws itsmc,pid"), std::string("--laws itsmc,itsmc"),
                                 std::string("--laws ''"), std::string("--law pid")}) {
    const test::CliOutput o = test::run_cli(benchmark_cmd(d, 1) + " " + opt, "bad");
    EXPECT_EQ(o.code, 2) << opt;
    EXPECT_EQ(test::lines(o.err).size(), 1u) << opt << ": " << o.err;
    EXPECT_NE(o.err.find(opt.substr(0, opt.find(' '))), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(d)) << opt;
  }
  const test::CliOutput t =
      test::run_cli("tune --config '" + tiny_config() + "' --law pid --out '" + d.string() + "'", "badtune");
  EXPECT_EQ(t.code, 2);
  EXPECT_EQ(t.err, "armtune: --law pid: must be one of computed-torque, itsmc, st-itsmc, rbf-iitsmc\n");
  EXPECT_FALSE(fs::exists(d));
}

TEST(CliBenchmark, TuneLawTunesThatLawsSpace) {
  const fs::path d = test::scratch_dir() / "tune_st";
  const test::CliOutput o =
      test::run_cli("tune --config '" + tiny_config() + "' --law st-itsmc --out '" + d.string() + "'", "tune_st");
  ASSERT_EQ(o.code, 0) << o.err;
  const nlohmann::json rec = test::read_json(d / "record.json");
  EXPECT_EQ(rec["controller"], "st-itsmc");
  EXPECT_EQ(rec["best_theta"].size(), 14u);
  EXPECT_TRUE(rec["best_theta"].contains("k26"));
  EXPECT_TRUE(rec["on_bound"].is_array());
  EXPECT_NE(o.out.find("--controller st-itsmc"), std::string::npos) << o.out;
}

}  // namespace
}  // namespace armtune
