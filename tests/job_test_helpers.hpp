// Helpers of the tests of distributed job lists (test_cli_jobs.cpp, test_cli_mpi.cpp): run a
// shell command line, and compare two output folders file by file with the timing fields left
// out — JSON keys, CSV columns and Markdown table columns named wall*, *seconds*, started_utc,
// versions, git revision, hostname — so that "the same results" is checked byte for byte on
// everything else.
#ifndef ARMTUNE_TESTS_JOB_TEST_HELPERS_HPP
#define ARMTUNE_TESTS_JOB_TEST_HELPERS_HPP

#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "cli_helpers.hpp"

namespace armtune::test {

// The timing and build fields that may differ between two runs of the same work.
inline bool volatile_name(const std::string& name) {
  static const std::regex re("wall|seconds|started_utc|version|git_revision|hostname|compiler|elapsed",
                             std::regex::icase);
  return std::regex_search(name, re);
}

inline nlohmann::json without_volatile(const nlohmann::json& j) {
  if (j.is_object()) {
    nlohmann::json o = nlohmann::json::object();
    for (auto it = j.begin(); it != j.end(); ++it)
      if (!volatile_name(it.key())) o[it.key()] = without_volatile(it.value());
    return o;
  }
  if (j.is_array()) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& v : j) a.push_back(without_volatile(v));
    return a;
  }
  return j;
}

// Rows of a CSV (or cells of Markdown table rows) without the columns whose header is volatile.
inline std::string without_volatile_columns(const std::string& text, bool markdown) {
  std::string out;
  std::vector<bool> keep;
  for (const std::string& line : lines(text)) {
    const bool table = !markdown || (!line.empty() && line[0] == '|');
    if (!table) {
      keep.clear();
      out += line + "\n";
      continue;
    }
    std::vector<std::string> cells = markdown ? std::vector<std::string>() : split_csv(line);
    if (markdown) {
      std::string cell;
      for (std::size_t i = 1; i < line.size(); ++i) {
        if (line[i] == '|') {
          cells.push_back(cell);
          cell.clear();
        } else {
          cell += line[i];
        }
      }
    }
    if (keep.empty())
      for (const std::string& c : cells) keep.push_back(!volatile_name(c));
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (i >= keep.size() || keep[i]) out += cells[i] + ",";
    out += "\n";
  }
  return out;
}

// The file's content with the volatile parts removed (by its extension).
inline std::string comparable(const std::filesystem::path& p) {
  const std::string text = read_text(p);
  const std::string ext = p.extension().string();
  if (ext == ".json") return without_volatile(nlohmann::json::parse(text)).dump(1);
  if (ext == ".jsonl") {  // progress.jsonl: one object a line
    std::string out;
    for (const std::string& line : lines(text))
      if (!line.empty()) out += without_volatile(nlohmann::json::parse(line)).dump() + "\n";
    return out;
  }
  if (ext == ".csv") return without_volatile_columns(text, false);
  if (ext == ".md") return without_volatile_columns(text, true);
  return text;
}

// Every regular result file under `dir` (relative paths, sorted): not a lock file, and not the
// output units' bookkeeping under .armtune/ (cli/output_folder.hpp).
inline std::vector<std::string> files_under(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() != ".lock" &&
        e.path().string().find("/.armtune/") == std::string::npos)
      out.push_back(std::filesystem::relative(e.path(), dir).string());
  std::sort(out.begin(), out.end());
  return out;
}

// Expects every file of `expected` (except those in `skip`) to exist in `actual` with the same
// comparable content.
inline void expect_same_results(const std::filesystem::path& expected, const std::filesystem::path& actual,
                                const std::vector<std::string>& skip = {}) {
  const std::vector<std::string> files = files_under(expected);
  ASSERT_FALSE(files.empty()) << expected;
  for (const std::string& f : files) {
    if (std::find(skip.begin(), skip.end(), f) != skip.end()) continue;
    ASSERT_TRUE(std::filesystem::exists(actual / f)) << actual / f;
    EXPECT_EQ(comparable(expected / f), comparable(actual / f)) << f;
  }
}

// The armtune binary, quoted for a shell command line.
inline std::string armtune_bin() { return "'" + std::string(ARMTUNE_CLI) + "'"; }

// The tiny problems of these tests. A study of 2 optimisers x 2 runs of 8 evaluations of 0.5 s
// runs (4 jobs of a fraction of a second each) and a 5-point boundary sweep of 0.5 s runs.
inline std::string tiny_study() {
  return "study --config '" + std::string(ARMTUNE_SOURCE_DIR) +
         "/configs/study-quick.toml' --set tuning.aspso.swarm_size=4 --set tuning.pso.swarm_size=4 "
         "--set scenario.horizon=0.5 --set metrics.t_ss=0.2 --budget 8 --optimizers aspso,pso --runs 2 --threads 1";
}
inline std::string tiny_sweep(const std::string& param) {
  return "sweep-boundary --config '" + std::string(ARMTUNE_SOURCE_DIR) + "/configs/paper.toml' --param " + param +
         " --plant analytic --set scenario.horizon=0.5 --set metrics.t_ss=0.2 --points 5 --threads 1";
}

// A benchmark of 2 laws x 2 runs of 8 evaluations of 0.5 s runs (swarms of 4), each re-simulated
// on the training scenario and one held-out scenario (a heavier load): its config is written into
// the scratch directory on first use.
inline std::string tiny_benchmark() {
  const std::filesystem::path c = scratch_dir() / "tiny-benchmark.toml";
  if (!std::filesystem::exists(c))
    std::ofstream(c)
        << "base = \"" << ARMTUNE_SOURCE_DIR << "/configs/benchmark-quick.toml\"\n"
        << "[scenario]\nhorizon = 0.5\nimpact = []\n[metrics]\nt_ss = 0.2\n"
        << "[tuning]\nbudget = 8\niterations = 1\n[tuning.aspso]\nswarm_size = 4\n"
        << "[benchmark]\nlaws = [\"itsmc\", \"rbf-iitsmc\"]\nruns = 2\nseed_base = 3\n"
        << "[[benchmark.validation]]\nname = \"heavy\"\nset = [\"scenario.perturbation.mass_factor=1.4\"]\n";
  return "benchmark --config '" + c.string() + "' --threads 1";
}
// A weight sweep of one weight (the nominal case and ±20 %), one run of 8 evaluations each.
inline std::string tiny_sweep_weights() {
  return "sweep-weights --config '" + std::string(ARMTUNE_SOURCE_DIR) +
         "/configs/study-quick.toml' --set tuning.aspso.swarm_size=4 --set scenario.horizon=0.5 "
         "--set metrics.t_ss=0.2 --budget 8 --weights w_ss --runs 1 --threads 1";
}

// " --out '<d>'".
inline std::string out_flag(const std::filesystem::path& d) { return " --out '" + d.string() + "'"; }

}  // namespace armtune::test

#endif  // ARMTUNE_TESTS_JOB_TEST_HELPERS_HPP
