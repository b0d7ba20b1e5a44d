// Small text helpers shared by every module: lists of allowed names in messages, and number
// formats (a value echoed in a message; a value that must read back to the same double).
#pragma once

#include <string>
#include <vector>

namespace armtune {

// "a, b, c" (items joined by `separator`).
std::string join(const std::vector<std::string>& items, const std::string& separator = ", ");

// Splits "a, b,c" at commas, trimming blanks and tabs; empty items are dropped (" a, b ,,c " ->
// {"a", "b", "c"}). For lists given as one string: `--optimizers aspso,pso`, `--set k=a,b`.
std::vector<std::string> split_list(const std::string& text);

// A number as echoed in validation messages: 12 significant digits, e.g. 0.1, 1e+300.
std::string format_number(double x);

// printf "%.17g": reads back to the same double (run records, --set values, re-run hints).
std::string format_exact(double x);
// format_exact as a TOML float literal: ".0" appended when the text has neither a point nor an
// exponent (2 -> "2.0"), so a value written to a TOML file or --set reads back as a float.
std::string format_toml_float(double x);

// printf "%.<digits>g" (1..17 significant digits) and "%.<digits>e" (digits after the point);
// nan / inf as printf writes them.
std::string format_g(double x, int digits);
std::string format_e(double x, int digits);

}  // namespace armtune
