#include "armtune/config/fields.hpp"

namespace armtune {

std::string describe_value(const FieldValue& value) {
  struct Describe {
    std::string operator()(std::monostate) const { return "null"; }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(std::uint64_t u) const { return std::to_string(u); }
    std::string operator()(double x) const { return format_number(x); }
    std::string operator()(const std::string& s) const { return "\"" + s + "\""; }
    std::string operator()(const std::vector<std::string>& names) const {
      std::vector<std::string> quoted;
      for (const std::string& n : names) quoted.push_back("\"" + n + "\"");
      return "[" + join(quoted) + "]";
    }
  };
  return std::visit(Describe{}, value);
}

}  // namespace armtune
