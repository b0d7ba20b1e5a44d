// Every command-line number, list and path a hostile but realistic user types wrong (issue 14):
// refused before any work with exit code 2 and one line naming the flag (or file and key), the
// value and what is allowed — and nothing written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_helpers.hpp"

namespace fs = std::filesystem;
using namespace armtune::test;

namespace {
[[maybe_unused]] const auto* const kScratch = add_scratch_dir("armtune_cli_bad_input_");

const std::string kSrc = ARMTUNE_SOURCE_DIR;
const std::string kPaper = kSrc + "/configs/paper.toml";
const std::string kQuick = kSrc + "/configs/study-quick.toml";
const std::string kArm = kSrc + "/configs/arms/ur3.toml";

struct BadInput {
  std::string args;      // after `armtune`; every command writes to --out bad (when it has one)
  std::string expected;  // a part of the one-line message
};

const BadInput kCases[] = {
    {"tune --config " + kPaper + " --budget -5", "tune: --budget = -5: must be an integer in [1, 100000000]"},
    {"tune --config " + kPaper + " --budget 2e8", "--budget = 2e8: must be an integer in [1, 100000000]"},
    {"tune --config " + kPaper + " --budget 0", "--budget = 0: must be an integer in [1, 100000000]"},
    {"tune --config " + kPaper + " --budget 12.5",
     "--budget = 12.5: must be an integer in [1, 100000000], got a fraction"},
    {"tune --config " + kPaper + " --budget many", "--budget = many: must be an integer"},
    {"tune --config " + kPaper + " --seed -1", "--seed = -1: must be an integer in [0, 9223372036854775807]"},
    {"tune --config " + kPaper + " --seed 18446744073709551615", "--seed = 18446744073709551615: must be an integer"},
    {"tune --config " + kPaper + " --threads -1", "--threads = -1: must be an integer in [0, 1024]"},
    {"tune --config " + kPaper + " --threads 100000", "--threads = 100000: must be an integer in [0, 1024]"},
    {"tune --config " + kPaper + " --optimizer sgd", "--optimizer = sgd: must be one of aspso, pso"},
    {"tune --config " + kPaper + " --plant mujoco", "--plant = mujoco: must be one of analytic, ode"},
    {"compare --config " + kPaper + " --threads -1", "compare: --threads = -1: must be an integer in [0, 1024]"},
    {"simulate --config " + kPaper + " --controller pid", "simulate: --controller = pid: must be one of"},
    {"study --config " + kQuick + " --runs 0", "study: --runs = 0: must be an integer in [1, 100000]"},
    {"study --config " + kQuick + " --optimizers ''", "study: --optimizers = \"\": is empty: must name at least one"},
    {"study --config " + kQuick + " --optimizers aspso,sgd", "--optimizers = aspso,sgd: \"sgd\" must be one of"},
    {"study --config " + kQuick + " --seed-base -3", "--seed-base = -3: must be an integer in [0, "},
    {"sweep-weights --config " + kQuick + " --weights ''", "--weights = \"\": is empty: must name at least one"},
    {"sweep-weights --config " + kQuick + " --perturb 0", "sweep-weights: --perturb = 0: must be in (0, 1)"},
    {"sweep-weights --config " + kQuick + " --perturb inf", "--perturb = inf: must be finite"},
    {"sweep-boundary --config " + kPaper + " --param delta --points 1",
     "--points = 1: must be an integer in [3, 10000]"},
    {"sweep-boundary --config " + kPaper + " --param delta --span 0.5", "--span = 0.5: must be > 1"},
    {"verify-bounds --alpha 1.5 --delta 0.01", "verify-bounds: --alpha = 1.5: must be in (0, 1)"},
    {"verify-bounds --alpha 0.5 --delta inf", "--delta = inf: must be finite, > 0"},
    {"verify-bounds --alpha 0.5 --delta -1", "--delta = -1: must be > 0"},
    {"verify-bounds --table --alphas ''", "--alphas = \"\": is empty"},
    {"verify-bounds --table --alphas 0.5 --deltas 0.1,x", "--deltas = 0.1,x: \"x\" is not a number"},
    {"dynamics --arm " + kArm + " --q ''", "dynamics: --q = \"\": is empty: must give at least one finite number"},
    {"dynamics --arm " + kArm + " --q 0,nan,0,0,0,0", "--q = 0,nan,0,0,0,0: \"nan\" must be finite"},
    {"export-mjcf --arm " + kArm + " --timestep 0", "export-mjcf: --timestep = 0: must be in (0, 1]"},
    // config values and paths
    {"tune --config " + kSrc + "/configs", "configs: is a directory, not an input file"},
    {"tune --config " + kPaper + " --set seed=-1", "seed (set with --set) = -1: must be an integer in [0, "},
    {"tune --config " + kPaper + " --set seed=10.0",
     "seed (set with --set): must be an integer in [0, 9223372036854775807], got 10.0"},
    {"tune --config " + kPaper + " --set scenario.horizon=inf",
     "scenario.horizon (set with --set) = inf: must be finite, > 0"},
    {"tune --config includes-missing.toml", "includes-missing.toml: base = \"nope.toml\": no such file"},
    {"dynamics --arm " + kSrc + "/configs --q 0", "configs: is a directory, not an input file"},
    // lanes, evaluate, and the caps of [limits] (configs/paper.toml: max_threads 256, memory_mb 4000)
    {"tune --config " + kPaper + " --lanes 999", "tune: --lanes = 999: must be an integer in [0, 256]"},
    {"study --config " + kQuick + " --lanes -2", "study: --lanes = -2: must be an integer in [0, 256]"},
    {"tune --config " + kPaper + " --threads 300",
     "--threads = 300: must be in [0, 256] (limits.max_threads of " + kPaper},
    {"study --config " + kQuick + " --threads 300", "--threads = 300: must be in [0, 256] (limits.max_threads"},
    {"sweep-boundary --config " + kPaper + " --param delta --threads 300",
     "--threads = 300: must be in [0, 256] (limits.max_threads"},
    {"tune --config " + kPaper + " --set tuning.threads=300",
     "tuning.threads = 300: must be in [0, 256] (limits.max_threads"},
    {"evaluate --config " + kQuick + " --points " + kSrc + "/configs --threads -1",
     "evaluate: --threads = -1: must be an integer in [0, 1024]"},
    {"evaluate --config " + kQuick + " --points " + kSrc + "/configs --lanes x",
     "evaluate: --lanes = x: must be an integer"},
    {"evaluate --config " + kQuick + " --points " + kSrc + "/configs", "--points " + kSrc + "/configs: is a folder"},
    {"evaluate --config " + kQuick + " --points nope.csv", "--points nope.csv: cannot be read"},
    {"tune --config " + kPaper + " --set limits.max_threads=0", "limits.max_threads (set with --set) = 0: must be"},
    {"tune --config " + kPaper + " --set limits.memory_mb=inf",
     "limits.memory_mb (set with --set) = inf: must be finite"},
    {"simulate --config " + kPaper + " --set scenario.horizon=1e5",
     "scenario.horizon = 100000: needs ~92501 MB (1 recorded run(s) of 1e+09 control ticks x 6 joints"},
    {"study --config " + kQuick + " --set scenario.horizon=1e5", "above limits.memory_mb = 4000"},
    {"compare --config " + kPaper + " --set scenario.horizon=2000",
     "scenario.horizon = 2000: needs ~5551 MB (3 recorded run(s)"},
    {"tune --config " + kPaper +
         " --set 'controllers.rbf-iitsmc.fractional.method=\"grunwald_letnikov\"' --set scenario.horizon=1000 --threads 8",
     "controllers.rbf-iitsmc.fractional (grunwald_letnikov, memory 0 = full): needs ~4481 MB (8 thread(s), each with "
     "a Grünwald–Letnikov history of ~561 MB), above limits.memory_mb = 4000"},
    {"study --config " + kQuick + " --runs 1000000", "study: --runs = 1000000: must be an integer in [1, 100000]"},
};

void PrintTo(const BadInput& c, std::ostream* os) { *os << c.args; }

class BadInputTable : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputTable, RefusedWithOneLineExit2AndNothingWritten) {
  static int n = 0;
  const std::string out = "bad" + std::to_string(++n);
  {
    std::ofstream f(scratch_dir() / "includes-missing.toml");
    f << "base = \"nope.toml\"\n";
  }
  const BadInput& c = GetParam();
  const bool has_out = c.args.rfind("dynamics", 0) != 0 && c.args.rfind("verify-bounds --alpha", 0) != 0;
  const std::string args = c.args + (c.args.rfind("export-mjcf", 0) == 0 ? " --out " + out + ".xml"
                                     : has_out                           ? " --out " + out
                                                                         : "");
  const CliOutput r = run_cli(args, "bad" + std::to_string(n));
  EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
  const std::vector<std::string> err = lines(r.err);
  ASSERT_EQ(err.size(), 1u) << args << "\n" << r.err;
  EXPECT_NE(err[0].find(c.expected), std::string::npos)
      << args << "\ngot:      " << err[0] << "\nexpected: " << c.expected;
  EXPECT_EQ(err[0].rfind("armtune: ", 0), 0u) << err[0];
  EXPECT_FALSE(fs::exists(scratch_dir() / out)) << args;
  EXPECT_FALSE(fs::exists(scratch_dir() / (out + ".xml"))) << args;
}

// Test names: the command and the case's index, e.g. EveryCommand/BadInputTable.Refused.../tune_3.
std::string case_name(const ::testing::TestParamInfo<BadInput>& info) {
  std::string cmd = info.param.args.substr(0, info.param.args.find(' '));
  for (char& ch : cmd)
    if (ch == '-') ch = '_';
  return cmd + "_" + std::to_string(info.index);
}

INSTANTIATE_TEST_SUITE_P(EveryCommand, BadInputTable, ::testing::ValuesIn(kCases), case_name);

}  // namespace
