// libFuzzer target: `--set key=value` assignments, one a line, applied to a shipped config and
// taken through the whole load and validation path (cli/load.cpp), as `armtune <command>
// --config C --set …` does. A first line "@name.toml" chooses the config C (default paper.toml);
// every other line is one --set. Each line also goes through parse_assignment and its value
// through parse_vector (the --q / --perturb style list parser). A refusal is a ConfigError;
// anything else escaping, a sanitizer report, a hang or running out of memory is a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "armtune/config/error.hpp"
#include "armtune/config/overrides.hpp"
#include "fuzz_support.hpp"
#include "load.hpp"
#include "sandbox.hpp"

namespace {

void parse_alone(const std::string& line) {
  try {
    armtune::parse_assignment(line);
  } catch (const armtune::ConfigError&) {
  }
  try {
    armtune::parse_vector(line.substr(line.find('=') + 1), "--q");
  } catch (const armtune::ConfigError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  armtune::fuzz::install_sandbox();
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  armtune::cli::ExperimentArgs args;
  args.config = std::string(armtune::fuzz::kRoot) + "/configs/paper.toml";
  bool first = true;
  for (std::string line; std::getline(in, line); first = false) {
    if (first && !line.empty() && line[0] == '@') {
      args.config = std::string(armtune::fuzz::kRoot) + "/configs/" + line.substr(1);
      continue;
    }
    parse_alone(line);
    args.sets.push_back(line);
  }
  try {
    const armtune::cli::Loaded l = armtune::cli::load_config(args);
    armtune::fuzz::check_record_json(*l.x.doc);
  } catch (const armtune::ConfigError&) {
  }
  return 0;
}
