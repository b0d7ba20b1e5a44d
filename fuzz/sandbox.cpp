#include "sandbox.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "armtune/config/error.hpp"
#include "armtune/config/input_file.hpp"

namespace armtune::fuzz {

namespace {

namespace fs = std::filesystem;

// Sandbox path -> content; a path that is a prefix directory of a file reads as a directory.
std::map<std::string, std::string>& files() {
  static std::map<std::string, std::string> f;
  return f;
}

bool is_directory(const std::string& path) {
  const std::string prefix = path.back() == '/' ? path : path + "/";
  const auto it = files().lower_bound(prefix);
  return it != files().end() && it->first.compare(0, prefix.size(), prefix) == 0;
}

// The same refusals, in the same words, as the file-system reader of config/src/input_file.cpp.
std::string read_sandboxed(const std::string& path, const std::string& named) {
  if (path.empty()) throw ConfigError(named + ": no such file");
  const std::string key = fs::path(path).lexically_normal().string();
  const auto it = files().find(key);
  if (it != files().end()) return it->second;
  if (is_directory(key)) throw ConfigError(named + ": is a directory, not an input file");
  throw ConfigError(named + ": no such file");
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("fuzz sandbox: cannot read " + p.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

void install_sandbox() {
  static const bool installed = [] {
    const fs::path configs = fs::path(ARMTUNE_SOURCE_DIR) / "configs";
    for (const auto& e : fs::recursive_directory_iterator(configs))
      if (e.is_regular_file())
        files()[std::string(kRoot) + "/configs/" + fs::relative(e.path(), configs).string()] = slurp(e.path());
    set_input_file_reader(&read_sandboxed);
    return true;
  }();
  (void)installed;
}

std::string put_input(const std::string& name, const std::string& text) {
  const std::string path = std::string(kRoot) + "/configs/" + name;
  files()[path] = text;
  return path;
}

}  // namespace armtune::fuzz
