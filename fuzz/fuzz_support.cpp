#include "fuzz_support.hpp"

#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>

namespace armtune::fuzz {

void fail(const std::string& what) {
  std::fprintf(stderr, "armtune fuzz: %s\n", what.c_str());
  std::abort();
}

void check_record_json(const ConfigDoc& doc) {
  const std::string json = doc.to_json();
  try {
    (void)nlohmann::json::parse(json);
  } catch (const nlohmann::json::exception& e) {
    fail(std::string("the record JSON of an accepted config does not parse: ") + e.what() + "\n" + json);
  }
}

}  // namespace armtune::fuzz
