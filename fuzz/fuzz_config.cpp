// libFuzzer target: an experiment config's text through the whole load and validation path of
// every command (cli/load.cpp: the experiment, the arm it names, [tuning] with its ensemble,
// [study], [sweep_*], [benchmark], then the unknown-key check), `base` files included — read
// from the sandbox (sandbox.hpp) beside the shipped configs. A refusal is a ConfigError
// (the documented exit 2); anything else escaping — another exception, a sanitizer report, a
// hang, running out of memory — is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "armtune/config/document.hpp"
#include "armtune/config/error.hpp"
#include "fuzz_support.hpp"
#include "load.hpp"
#include "sandbox.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  armtune::fuzz::install_sandbox();
  armtune::cli::ExperimentArgs args;
  args.config = armtune::fuzz::put_input("fuzz-input.toml", std::string(reinterpret_cast<const char*>(data), size));
  try {
    const armtune::cli::Loaded l = armtune::cli::load_config(args);
    armtune::fuzz::check_record_json(*l.x.doc);
  } catch (const armtune::ConfigError&) {
  }
  return 0;
}
