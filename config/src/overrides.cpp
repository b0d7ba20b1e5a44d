#include "armtune/config/overrides.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <sstream>

#include "armtune/config/document.hpp"

namespace armtune {

Assignment parse_assignment(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set " + text + ": must be key=value, e.g. scenario.horizon=4");
  Assignment a;
  a.key = text.substr(0, eq);
  a.value = text.substr(eq + 1);
  std::stringstream ss(a.key);
  for (std::string p; std::getline(ss, p, '.');) {
    if (p.empty()) throw ConfigError("--set " + text + ": empty component in key '" + a.key + "'");
    a.parts.push_back(p);
  }
  return a;
}

void ConfigDoc::apply_override(const std::string& assignment) {
  const Assignment a = parse_assignment(assignment);
  const std::vector<std::string>& parts = a.parts;
  const std::string& key = a.key;
  const std::string& text = a.value;
  toml::table* t = table_.get();
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    toml::node* n = t->get(parts[i]);
    if (!n) {
      t->insert(parts[i], toml::table{});
      n = t->get(parts[i]);
    }
    if (!n->is_table()) throw ConfigError(file_ + ": --set " + assignment + ": '" + parts[i] + "' is not a table");
    t = n->as_table();
  }
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", text}};  // not a TOML literal: take it as a string
  }
  t->insert_or_assign(parts.back(), *parsed.get("v"));
  overridden_.insert(key);
}

Eigen::VectorXd parse_vector(const std::string& text, const std::string& what) {
  std::vector<double> v;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    try {
      std::size_t used = 0;
      double x = std::stod(item, &used);
      while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
      if (used != item.size() || !std::isfinite(x)) throw std::invalid_argument(item);
      v.push_back(x);
    } catch (const std::exception&) {
      throw ConfigError(what + ": '" + item + "' is not a finite number (expected comma-separated numbers)");
    }
  }
  if (v.empty()) throw ConfigError(what + ": empty vector");
  return Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace armtune
