// Reading an input file (a config, its `base` files, an arm file, a URDF): every loader reads
// through read_input_file, so what may be read is decided in one place.
#pragma once

#include <string>

namespace armtune {

// The whole content of the input file `path`. Refuses, with ConfigError "<named>: …" (`named`
// defaults to `path`): a missing path, a directory, and anything that is not a regular file —
// a FIFO or a terminal would block the loader, /dev/zero or /dev/urandom would never end.
std::string read_input_file(const std::string& path, const std::string& named = "");

// Replaces the file system for read_input_file in the whole process (nullptr restores it). Only
// for sandboxes that must not read the disk, such as the fuzz targets (fuzz/sandbox.hpp); set it
// before any loader runs, never while one does. The reader gets the path as the loader built it
// (relative paths are relative to the working directory) and throws ConfigError like the default.
using InputFileReader = std::string (*)(const std::string& path, const std::string& named);
void set_input_file_reader(InputFileReader reader);

}  // namespace armtune
