#include "flag_values.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>

#include "armtune/config/error.hpp"
#include "armtune/config/format.hpp"

namespace armtune::cli {

namespace {

std::string shown(const std::string& text) { return text.empty() ? std::string("\"\"") : text; }

[[noreturn]] void refuse(const std::string& where, const std::string& flag, const std::string& text,
                         const std::string& what) {
  throw ConfigError(where + ": " + flag + " = " + shown(text) + ": " + what);
}

std::string trimmed(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

// The whole of `text` as a double (strtod syntax), or false.
bool whole_double(const std::string& text, double& x) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  x = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size();
}

}  // namespace

long long parse_integer_flag(const std::string& where, const std::string& flag, const std::string& raw, long long lo,
                             long long hi) {
  const std::string text = trimmed(raw);
  const std::string range = "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  const bool digits = !text.empty() &&
                      text.find_first_not_of("0123456789", text[0] == '-' || text[0] == '+') == std::string::npos &&
                      text.size() > (text[0] == '-' || text[0] == '+');
  if (digits) {
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (errno == ERANGE || v < lo || v > hi) refuse(where, flag, raw, range);
    return v;
  }
  double x = 0.0;
  if (!whole_double(text, x)) refuse(where, flag, raw, range + ", got text");
  if (!std::isfinite(x)) refuse(where, flag, raw, "must be finite: " + range);
  if (x != std::floor(x)) refuse(where, flag, raw, range + ", got a fraction");
  if (x < static_cast<double>(lo) || x > static_cast<double>(hi)) refuse(where, flag, raw, range);
  return static_cast<long long>(x);
}

double parse_number_flag(const std::string& where, const std::string& flag, const std::string& raw,
                         const Range& range) {
  double x = 0.0;
  if (!whole_double(trimmed(raw), x)) refuse(where, flag, raw, "must be a number " + range.describe());
  if (!std::isfinite(x)) refuse(where, flag, raw, "must be finite, " + range.describe());
  if (!range.contains(x)) refuse(where, flag, raw, "must be " + range.describe());
  return x;
}

std::vector<std::string> parse_list_flag(const std::string& where, const std::string& flag, const std::string& text,
                                         const std::vector<std::string>& allowed) {
  const std::vector<std::string> items = split_list(text);
  const std::string choices = allowed.empty() ? std::string() : " of " + join(allowed);
  if (items.empty()) refuse(where, flag, text, "is empty: must name at least one" + choices);
  if (!allowed.empty())
    for (const std::string& it : items)
      if (std::find(allowed.begin(), allowed.end(), it) == allowed.end())
        refuse(where, flag, text, "\"" + it + "\" must be one of " + join(allowed));
  return items;
}

std::vector<double> parse_numbers_flag(const std::string& where, const std::string& flag, const std::string& text,
                                       const Range& range) {
  std::vector<double> out;
  std::size_t start = 0;
  bool any = false;
  while (start <= text.size()) {
    std::size_t comma = text.find(',', start);
    if (comma == std::string::npos) comma = text.size();
    const std::string item = trimmed(text.substr(start, comma - start));
    start = comma + 1;
    if (item.empty() && comma == text.size() && !any) break;  // "" : no item at all
    any = true;
    double x = 0.0;
    if (!whole_double(item, x))
      refuse(where, flag, text,
             "\"" + item + "\" is not a number (expected comma-separated numbers " + range.describe() + ")");
    if (!std::isfinite(x)) refuse(where, flag, text, "\"" + item + "\" must be finite, " + range.describe());
    if (!range.contains(x)) refuse(where, flag, text, format_number(x) + " must be " + range.describe());
    out.push_back(x);
  }
  if (out.empty())
    refuse(where, flag, text,
           range.describe() == Range::any().describe() ? "is empty: must give at least one finite number"
                                                       : "is empty: must give at least one number " + range.describe());
  return out;
}

CLI::Option* add_number_flag(CLI::App* sub, const std::string& flag, double& target, const Range& range,
                             const std::string& help) {
  const std::string where = sub->get_name();
  return sub
      ->add_option_function<std::string>(
          flag,
          [&target, where, flag, range](const std::string& t) { target = parse_number_flag(where, flag, t, range); },
          help)
      ->type_name("NUMBER");
}

namespace {
// An option whose text is checked by `check(where, flag, text)` and then stored as given.
using TextCheck = std::function<void(const std::string&, const std::string&, const std::string&)>;
CLI::Option* add_text_flag(CLI::App* sub, const std::string& flag, std::string& target, TextCheck check,
                           const std::string& type, const std::string& help) {
  const std::string where = sub->get_name();
  return sub
      ->add_option_function<std::string>(
          flag,
          [&target, where, flag, check](const std::string& t) {
            check(where, flag, t);
            target = t;
          },
          help)
      ->type_name(type);
}
}  // namespace

CLI::Option* add_list_flag(CLI::App* sub, const std::string& flag, std::string& target,
                           const std::vector<std::string>& allowed, const std::string& help) {
  return add_text_flag(
      sub, flag, target,
      [allowed](const std::string& w, const std::string& f, const std::string& t) {
        parse_list_flag(w, f, t, allowed);
      },
      "LIST", help);
}

CLI::Option* add_numbers_flag(CLI::App* sub, const std::string& flag, std::string& target, const Range& range,
                              const std::string& help) {
  return add_text_flag(
      sub, flag, target,
      [range](const std::string& w, const std::string& f, const std::string& t) { parse_numbers_flag(w, f, t, range); },
      "X,Y,...", help);
}

CLI::Option* add_numbers_flag(CLI::App* sub, const std::string& flag, std::vector<double>& target, const Range& range,
                              const std::string& help) {
  const std::string where = sub->get_name();
  return sub
      ->add_option_function<std::string>(
          flag,
          [&target, where, flag, range](const std::string& t) { target = parse_numbers_flag(where, flag, t, range); },
          help)
      ->type_name("X,Y,...");
}

CLI::Option* add_choice_flag(CLI::App* sub, const std::string& flag, std::string& target,
                             const std::vector<std::string>& allowed, const std::string& help) {
  return add_text_flag(
      sub, flag, target,
      [allowed](const std::string& w, const std::string& f, const std::string& t) {
        if (std::find(allowed.begin(), allowed.end(), t) == allowed.end())
          refuse(w, f, t, "must be one of " + join(allowed));
      },
      "NAME", help);
}

}  // namespace armtune::cli
