// Helpers of the tests that run the armtune binary as a user does (ARMTUNE_CLI) and read what it
// wrote: run it and capture its exit code and output, scratch directories, text / CSV / JSON
// readers. Header-only (inline), for tests/test_cli_*.cpp and the table tests of analysis.
#ifndef ARMTUNE_TESTS_CLI_HELPERS_HPP
#define ARMTUNE_TESTS_CLI_HELPERS_HPP

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

namespace armtune::test {

// ---- reading files and text --------------------------------------------------------------------

// The whole file p ("" when it cannot be read).
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The file p parsed as JSON (throws nlohmann::json::parse_error when it is not JSON).
inline nlohmann::json read_json(const std::filesystem::path& p) { return nlohmann::json::parse(read_text(p)); }

// Every line of text, empty ones included (a final newline does not add an empty line).
inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

// The non-empty lines of the file p.
inline std::vector<std::string> nonempty_lines(const std::filesystem::path& p) {
  std::vector<std::string> out;
  std::ifstream in(p);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

// Every comma-separated field of one CSV line, empty ones included: "a,,b," → {"a", "", "b", ""};
// "" → {""}. No quoting (armtune's CSV files have none).
inline std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t c = line.find(',', start);
    out.push_back(line.substr(start, c == std::string::npos ? std::string::npos : c - start));
    if (c == std::string::npos) return out;
    start = c + 1;
  }
}

// ---- scratch directories -----------------------------------------------------------------------

namespace detail {
inline std::filesystem::path& scratch_slot() {
  static std::filesystem::path p;
  return p;
}
}  // namespace detail

// The program's scratch directory (set by add_scratch_dir; empty before).
inline const std::filesystem::path& scratch_dir() { return detail::scratch_slot(); }

// <temp>/<prefix><pid>, created before the first test and removed after the last.
class ScratchEnvironment : public ::testing::Environment {
 public:
  explicit ScratchEnvironment(const std::string& prefix) {
    detail::scratch_slot() = std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()));
  }
  void SetUp() override { std::filesystem::create_directories(scratch_dir()); }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(scratch_dir(), ec);
  }
};

// Registers the scratch directory <temp>/<prefix><pid> with GoogleTest (call once, at namespace
// scope: `[[maybe_unused]] const auto* const kScratch = test::add_scratch_dir("armtune_x_");`).
inline ::testing::Environment* add_scratch_dir(const std::string& prefix) {
  return ::testing::AddGlobalTestEnvironment(new ScratchEnvironment(prefix));
}

// A path <temp>/<prefix><pid>_<name> that does not exist (removed if it did); not created.
inline std::string fresh_temp_dir(const std::string& prefix, const std::string& name) {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(p);
  return p.string();
}

// ---- running the binary ------------------------------------------------------------------------

// Exit code (-1: did not exit normally) and what the command printed.
struct CliOutput {
  int code = -1;
  std::string out, err;
};

// Runs the shell command line `command_line` with scratch_dir() as working directory and stdin
// from /dev/null, capturing stdout and stderr through the files <scratch>/<tag>.stdout and
// <tag>.stderr.
inline CliOutput run_shell(const std::string& command_line, const std::string& tag) {
  const std::filesystem::path out = scratch_dir() / (tag + ".stdout"), err = scratch_dir() / (tag + ".stderr");
  const std::string cmd = "cd '" + scratch_dir().string() + "' && (" + command_line + ") >'" + out.string() + "' 2>'" +
                          err.string() + "' </dev/null";
  const int status = std::system(cmd.c_str());
  CliOutput o;
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.out = read_text(out);
  o.err = read_text(err);
  return o;
}

// A copy of the armtune binary in a folder of its own (under scratch_dir()), without the modules
// that sit beside it (cli/module_loader.hpp): what a broken installation runs. Quoted for a shell.
inline std::string armtune_without_modules() {
  const std::filesystem::path alone = scratch_dir() / "alone";
  std::filesystem::create_directories(alone);
  std::filesystem::copy_file(ARMTUNE_CLI, alone / "armtune", std::filesystem::copy_options::overwrite_existing);
  return "'" + (alone / "armtune").string() + "'";
}

// Runs `armtune <args>` as run_shell does.
inline CliOutput run_cli(const std::string& args, const std::string& tag) {
  return run_shell("'" + std::string(ARMTUNE_CLI) + "' " + args, tag);
}

// Runs `armtune <args>` in the current directory through popen, stderr discarded; `err` stays
// empty.
inline CliOutput run_cli_stdout(const std::string& args) {
  const std::string cmd = std::string(ARMTUNE_CLI) + " " + args + " 2>/dev/null";
  CliOutput r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t k;
  while ((k = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, k);
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

}  // namespace armtune::test

#endif  // ARMTUNE_TESTS_CLI_HELPERS_HPP
