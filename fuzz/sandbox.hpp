// The fuzz targets' file system: read_input_file (config/input_file.hpp) is served from memory,
// so no input can make a loader read the disk (`base = "/dev/zero"`, `arm = "/etc/shadow"`) —
// paths outside the sandbox are simply missing files. The shipped configs/ tree is copied in at
// kRoot/configs once, and each fuzz input is put beside it (input_path), so a fuzzed config can
// name `base = "paper.toml"` or `arm = "arms/ur3.urdf"` as the shipped ones do.
#pragma once

#include <string>

namespace armtune::fuzz {

// The sandbox's root; no real directory of that name is ever read.
inline constexpr const char* kRoot = "/armtune-fuzz-sandbox";

// Copies ARMTUNE_SOURCE_DIR/configs into the sandbox and installs its reader; idempotent.
void install_sandbox();

// Puts `text` at kRoot/configs/<name> (replacing what was there) and returns that path.
std::string put_input(const std::string& name, const std::string& text);

}  // namespace armtune::fuzz
