// Values given on the command line: `--set dotted.key=value` assignments (applied to a document
// by ConfigDoc::load / parse) and comma-separated vectors such as `--q 0.1,-0.5,0.3`.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace armtune {

// One `--set` assignment split at its first '=': the dotted key's components and the value
// text (parsed as a TOML literal, else taken as a string). Throws ConfigError for a missing
// '=', an empty key or an empty key component.
struct Assignment {
  std::string key;                 // "scenario.horizon"
  std::vector<std::string> parts;  // {"scenario", "horizon"}
  std::string value;               // "4"
};
Assignment parse_assignment(const std::string& text);

// Parses "0.1,-0.5,0.3" into a vector; throws ConfigError naming `what` on a bad number.
Eigen::VectorXd parse_vector(const std::string& text, const std::string& what);

}  // namespace armtune
