#include "armtune/config/input_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "armtune/config/error.hpp"

namespace armtune {

namespace {
InputFileReader g_reader = nullptr;
}  // namespace

void set_input_file_reader(InputFileReader reader) { g_reader = reader; }

std::string read_input_file(const std::string& path, const std::string& named) {
  const std::string who = named.empty() ? path : named;
  if (g_reader) return g_reader(path, who);
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) throw ConfigError(who + ": no such file");
  if (std::filesystem::is_directory(status)) throw ConfigError(who + ": is a directory, not an input file");
  // Checked before opening: opening a FIFO blocks until a writer comes.
  if (!std::filesystem::is_regular_file(status))
    throw ConfigError(who + ": is not a regular file (a device, FIFO or socket cannot be an input file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(who + ": cannot be read (" + std::strerror(errno) + ")");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(who + ": cannot be read (" + std::strerror(errno) + ")");
  return text.str();
}

}  // namespace armtune
