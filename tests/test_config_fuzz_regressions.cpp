// Inputs the fuzz targets (fuzz/, docs/testing.md) found in toml++ 3.3.0 while it was compiled into
// them, kept as tests of the behaviour armtune relies on: a one-line ConfigError, nothing else.
#include <gtest/gtest.h>

#include <string>

#include "armtune/config/config.hpp"

using namespace armtune;

namespace {

// The message of the ConfigError parsing `text` throws ("" if none).
std::string refusal(const std::string& text) {
  try {
    ConfigDoc::parse(text, "fuzz.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// toml++ 3.3.0 reaches TOML_UNREACHABLE (undefined behaviour) when a code point in U+FB26..U+FEFE
// stands where whitespace may (marzer/tomlplusplus#190, #295). Debian's compiled library makes
// it a syntax error; should an update change that, this fails (fuzz/corpus/*/toml-unreachable-*).
TEST(ConfigFuzzRegressions, PresentationFormAfterWhitespaceIsASyntaxError) {
  for (const char* text : {" \xEF\xBB\xBB", "a = 1\n  \xEF\xAD\x90 = 2\n", "\t\xEF\xB7\xBA"}) {
    const std::string message = refusal(text);
    EXPECT_NE(message.find("fuzz.toml:"), std::string::npos) << message;
    EXPECT_NE(message.find("TOML syntax error"), std::string::npos) << message;
  }
}

// toml++ 3.3.0's parse_key asserts that a table header starts with a key character; "[<" breaks
// that assertion (a debug build aborts, an NDEBUG build relies on it). Debian's library reports
// a syntax error, which is what armtune needs (fuzz/corpus/*/toml-assert-table-key.toml).
TEST(ConfigFuzzRegressions, TableHeaderWithoutAKeyIsASyntaxError) {
  for (const char* text : {"[<", "[<]\na = 1\n", "[[<]]\n"}) {
    const std::string message = refusal(text);
    EXPECT_NE(message.find("fuzz.toml:1: TOML syntax error"), std::string::npos) << message;
  }
}
