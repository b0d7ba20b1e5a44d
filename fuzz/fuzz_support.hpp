// What the fuzz targets check beyond "no crash" on an accepted input.
#pragma once

#include <string>

#include "armtune/config/document.hpp"

namespace armtune::fuzz {

// Every command's run record embeds the document that ran as JSON, parsed with nlohmann::json
// (toolkit/src/run_record.cpp, cli/study_common.cpp …): an accepted config must give valid JSON,
// or the run would end, after all its work, in an uncaught parse error. Aborts otherwise.
void check_record_json(const ConfigDoc& doc);

// Prints `what` and aborts, so libFuzzer keeps the input as a crash.
[[noreturn]] void fail(const std::string& what);

}  // namespace armtune::fuzz
