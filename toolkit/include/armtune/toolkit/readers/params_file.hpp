// Parameter files (best_params.toml, as `armtune tune` writes them): a flat TOML table of one
// law's parameters — `name = value` for a scalar, `name = [n values]` per joint — with an
// optional `law = "<name>"` and an optional [meta] table of provenance. Read and written from
// the law's parameter table (laws.hpp), so a file round-trips exactly (17 significant digits).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "armtune/config/document.hpp"
#include "armtune/toolkit/laws.hpp"

namespace armtune {

// Writes the values of `params_file` over [controllers.<law>] of `doc` before the experiment is
// read. Names and values are checked against the law's table (errors name the params file);
// n: the arm's joints. Keys set on the command line (--set) win over the file.
void apply_params_file(ConfigDoc& doc, const std::string& params_file, Law law, int n);

// `law = "<name>"` and one line per parameter of spec's law, in table order (n joints).
std::string params_toml(const ControllerSpec& spec, int n);

// The same values as a JSON object {name: value or [n values]}.
nlohmann::json params_json(const ControllerSpec& spec, int n);

// A double as a TOML float that reads back to the same value ("%.17g", plus ".0" when the text
// would otherwise read as an integer).
std::string toml_float(double v);

}  // namespace armtune
