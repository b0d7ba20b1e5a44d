// Command-line numbers and lists, validated like config values (docs/configuration.md §1): a
// bad value stops the command before any work with one line naming the command, the flag, the
// value as typed and the allowed range, exit code 2 — e.g.
//   tune: --budget = -5: must be an integer in [1, 100000000]
// Each add_* registers one option (one line per option in a command's register_*); the text
// is parsed and checked while the command line is parsed, and `target` is written only when the
// flag is given, so a target's initial value stays the "not given" default.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "armtune/config/range.hpp"

namespace armtune::cli {

// The text given to `flag` as an integer in [lo, hi]. Accepts decimal digits with an optional
// sign, and integral values in exponent or decimal notation ("2e8", "10.0"); anything else, or
// a value outside [lo, hi] (overflow included), throws ConfigError. `where` prefixes the
// message (the command's name).
long long parse_integer_flag(const std::string& where, const std::string& flag, const std::string& text, long long lo,
                             long long hi);
// The text given to `flag` as a finite number in `range` ("inf"/"nan": "must be finite").
double parse_number_flag(const std::string& where, const std::string& flag, const std::string& text,
                         const Range& range);
// A comma-separated list with at least one item; every item in `allowed` unless it is empty.
std::vector<std::string> parse_list_flag(const std::string& where, const std::string& flag, const std::string& text,
                                         const std::vector<std::string>& allowed = {});
// A comma-separated list of at least one finite number, each in `range`.
std::vector<double> parse_numbers_flag(const std::string& where, const std::string& flag, const std::string& text,
                                       const Range& range);

// --flag N, an integer in [lo, hi], stored in `target` (any integer type that holds [lo, hi]).
template <class T>
CLI::Option* add_integer_flag(CLI::App* sub, const std::string& flag, T& target, long long lo, long long hi,
                              const std::string& help) {
  const std::string where = sub->get_name();
  return sub
      ->add_option_function<std::string>(
          flag,
          [&target, where, flag, lo, hi](const std::string& text) {
            target = static_cast<T>(parse_integer_flag(where, flag, text, lo, hi));
          },
          help)
      ->type_name("INT");
}

// --flag X, a finite number in `range`, stored in `target`.
CLI::Option* add_number_flag(CLI::App* sub, const std::string& flag, double& target, const Range& range,
                             const std::string& help);
// --flag a,b,c: stored as given in `target` (the commands split it), checked to name at least one
// item, each in `allowed` when that is not empty.
CLI::Option* add_list_flag(CLI::App* sub, const std::string& flag, std::string& target,
                           const std::vector<std::string>& allowed, const std::string& help);
// --flag x,y,z: at least one number, each in `range`, stored as given in `target` (text) when
// the command parses it itself (e.g. against an arm's joint count), or as numbers.
CLI::Option* add_numbers_flag(CLI::App* sub, const std::string& flag, std::string& target, const Range& range,
                              const std::string& help);
CLI::Option* add_numbers_flag(CLI::App* sub, const std::string& flag, std::vector<double>& target, const Range& range,
                              const std::string& help);
// --flag VALUE, one of `allowed`, stored in `target`.
CLI::Option* add_choice_flag(CLI::App* sub, const std::string& flag, std::string& target,
                             const std::vector<std::string>& allowed, const std::string& help);

}  // namespace armtune::cli
