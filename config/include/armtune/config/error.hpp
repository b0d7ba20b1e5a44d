// The one error type of input validation: a bad config value, command-line flag or input file.
// Its message names the file or flag, the key, the value and what is allowed; the CLI prints it
// and exits with code 2 before anything is written.
#pragma once

#include <stdexcept>

namespace armtune {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace armtune
