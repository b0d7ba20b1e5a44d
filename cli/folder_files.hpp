// File helpers shared by the two halves of the output-folder code (output_folder.cpp: locks and
// units; folder_claim.cpp: opening a folder and its marker). Private to cli/.
#pragma once

#include <string>
#include <vector>

namespace armtune::cli::detail {

// The hidden bookkeeping folder of a unit (output_folder.hpp).
inline constexpr const char* kMeta = ".armtune";

// dir/.armtune/name.
std::string meta(const std::string& dir, const std::string& name);
// The file's bytes ("" when it cannot be read).
std::string read_all(const std::string& path);
// The file's non-empty lines (none when it cannot be read).
std::vector<std::string> read_lines(const std::string& path);
// Writes path through path.tmp.<pid> and a rename, with fsync; throws std::runtime_error
// "cannot write <path>: <reason>".
void write_durable(const std::string& path, const std::string& content);

}  // namespace armtune::cli::detail
