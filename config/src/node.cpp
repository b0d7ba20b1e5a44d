#include "armtune/config/node.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "armtune/config/document.hpp"
#include "armtune/config/format.hpp"

namespace armtune {

namespace {

std::string describe_node(const toml::node& n) {
  std::ostringstream os;
  if (n.is_string()) {
    os << '"' << n.value_or(std::string()) << '"';
  } else if (n.is_table()) {
    os << "a table";
  } else if (n.is_array()) {
    os << "an array of " << n.as_array()->size();
  } else if (n.is_boolean()) {
    os << (n.value_or(false) ? "true" : "false");
  } else if (n.is_number()) {
    os << format_number(n.value_or(0.0));
  } else {
    os << "a date/time";
  }
  return os.str();
}

}  // namespace

ConfigNode::ConfigNode(ConfigDoc* doc, const toml::table* table, std::string path)
    : doc_(doc), table_(table), path_(std::move(path)) {}

const std::string& ConfigNode::file() const { return doc_->file(); }

std::string ConfigNode::key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void ConfigNode::fail(const std::string& key, const std::string& message) const {
  std::string where = key.empty() ? path_ : key_path(key);
  std::string origin = doc_->overridden(where) ? " (set with --set)" : "";
  // "key = value: must be ..." when the message echoes the value, else "key: message".
  const char* separator = message.rfind("= ", 0) == 0 ? " " : ": ";
  throw ConfigError(file() + ": " + where + origin + separator + message);
}

const toml::node* ConfigNode::get(const std::string& key) const {
  const toml::node* n = table_ ? table_->get(key) : nullptr;
  if (n) doc_->mark(key_path(key));
  return n;
}

const toml::node* ConfigNode::require(const std::string& key, const char* what) const {
  const toml::node* n = get(key);
  if (!n) fail(key, std::string("missing (required: ") + what + ")");
  return n;
}

bool ConfigNode::has(const std::string& key) const { return table_ && table_->contains(key); }

bool ConfigNode::overridden(const std::string& key) const { return doc_->overridden(key_path(key)); }

void ConfigNode::mark_used(const std::string& key) const {
  if (has(key)) doc_->mark_subtree(key_path(key));
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> k;
  if (table_)
    for (auto&& [name, node] : *table_) k.emplace_back(name.str());
  return k;
}

ConfigNode ConfigNode::child(const std::string& key) const {
  const toml::node* n = require(key, "a table");
  if (!n->is_table()) fail(key, "must be a table, got " + describe_node(*n));
  return ConfigNode(doc_, n->as_table(), key_path(key));
}

std::optional<ConfigNode> ConfigNode::child_optional(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return child(key);
}

std::vector<ConfigNode> ConfigNode::table_array(const std::string& key) const {
  std::vector<ConfigNode> out;
  const toml::node* n = get(key);
  if (!n) return out;
  const toml::array* arr = n->as_array();
  if (!arr) fail(key, "must be an array of tables ([[" + key_path(key) + "]])");
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node& el = (*arr)[i];
    if (!el.is_table()) fail(key, "element " + std::to_string(i) + " must be a table");
    std::string p = key_path(key) + "[" + std::to_string(i) + "]";
    doc_->mark(p);
    out.emplace_back(doc_, el.as_table(), p);
  }
  return out;
}

double ConfigNode::to_number(const toml::node& n, const std::string& kp, const Range& range) const {
  std::string origin = doc_->overridden(kp) ? " (set with --set)" : "";
  if (!n.is_number())
    throw ConfigError(file() + ": " + kp + origin + ": must be a number " + range.describe() + ", got " +
                      describe_node(n));
  const double x = n.value<double>().value_or(std::nan(""));
  if (!range.contains(x))
    throw ConfigError(file() + ": " + kp + origin + " = " + format_number(x) + ": must be " + range.describe());
  return x;
}

double ConfigNode::number(const std::string& key, const Range& range) const {
  return to_number(*require(key, "a number"), key_path(key), range);
}

double ConfigNode::number_or(const std::string& key, double fallback, const Range& range) const {
  const toml::node* n = get(key);
  return n ? to_number(*n, key_path(key), range) : fallback;
}

long ConfigNode::integer(const std::string& key, long lo, long hi) const {
  const toml::node* n = require(key, "an integer");
  if (!n->is_integer())
    fail(key,
         "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + describe_node(*n));
  const long v = static_cast<long>(n->value<int64_t>().value_or(0));
  if (v < lo || v > hi)
    fail(key,
         "= " + std::to_string(v) + ": must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

long ConfigNode::integer_or(const std::string& key, long fallback, long lo, long hi) const {
  return has(key) ? integer(key, lo, hi) : fallback;
}

bool ConfigNode::boolean(const std::string& key) const {
  const toml::node* n = require(key, "true or false");
  if (!n->is_boolean()) fail(key, "must be true or false, got " + describe_node(*n));
  return n->value<bool>().value_or(false);
}

bool ConfigNode::boolean_or(const std::string& key, bool fallback) const { return has(key) ? boolean(key) : fallback; }

std::string ConfigNode::string(const std::string& key, const std::vector<std::string>& allowed) const {
  const toml::node* n = require(key, allowed.empty() ? "a string" : ("one of " + join(allowed)).c_str());
  if (!n->is_string()) fail(key, "must be a string, got " + describe_node(*n));
  std::string s = n->value<std::string>().value_or("");
  if (!allowed.empty()) {
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == s;
    if (!ok) fail(key, "= \"" + s + "\": must be one of " + join(allowed));
  }
  return s;
}

std::string ConfigNode::string_or(const std::string& key, const std::string& fallback,
                                  const std::vector<std::string>& allowed) const {
  return has(key) ? string(key, allowed) : fallback;
}

std::vector<std::string> ConfigNode::strings(const std::string& key, const std::vector<std::string>& allowed) const {
  const toml::node* node = require(key, "an array of strings or a comma-separated string");
  std::vector<std::string> out;
  auto check = [&](const std::string& name, const std::string& where, const std::string& shown) {
    if (allowed.empty() || std::find(allowed.begin(), allowed.end(), name) != allowed.end()) return;
    fail(where, shown + "must be one of " + join(allowed));
  };
  if (node->is_string()) {
    const std::string text = node->value_or(std::string());
    out = split_list(text);
    for (const std::string& name : out) check(name, key, "= \"" + text + "\": \"" + name + "\" ");
  } else if (node->is_array()) {
    const toml::array& arr = *node->as_array();
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const std::string where = key + "[" + std::to_string(i) + "]";
      if (!arr[i].is_string()) fail(where, "must be a string, got " + describe_node(arr[i]));
      out.push_back(arr[i].value_or(std::string()));
      check(out.back(), where, "= \"" + out.back() + "\": ");
    }
  } else {
    fail(key, "must be an array of strings or a comma-separated string, got " + describe_node(*node));
  }
  if (out.empty()) fail(key, "is empty: must name at least one");
  return out;
}

Eigen::VectorXd ConfigNode::vector(const std::string& key, int n, const Range& range) const {
  const toml::node* node = require(key, "a number or an array of numbers");
  Eigen::VectorXd v(n);
  if (node->is_number()) {
    v.setConstant(to_number(*node, key_path(key), range));
    return v;
  }
  if (!node->is_array())
    fail(key, "must be a number or an array of " + std::to_string(n) + " numbers, got " + describe_node(*node));
  const toml::array& arr = *node->as_array();
  if (static_cast<int>(arr.size()) != n)
    fail(key, "has " + std::to_string(arr.size()) + " values: must have " + std::to_string(n) +
                  " (one per joint) or be a single number");
  for (int i = 0; i < n; ++i)
    v[i] = to_number(arr[static_cast<std::size_t>(i)], key_path(key) + "[" + std::to_string(i) + "]", range);
  return v;
}

Eigen::VectorXd ConfigNode::array(const std::string& key, int n, const Range& range) const {
  const toml::node* node = require(key, "an array of numbers");
  if (!node->is_array())
    fail(key, "must be an array of " + std::to_string(n) + " numbers, got " + describe_node(*node));
  const toml::array& arr = *node->as_array();
  if (static_cast<int>(arr.size()) != n)
    fail(key, "has " + std::to_string(arr.size()) + " values: must have " + std::to_string(n));
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i)
    v[i] = to_number(arr[static_cast<std::size_t>(i)], key_path(key) + "[" + std::to_string(i) + "]", range);
  return v;
}

std::vector<double> ConfigNode::list(const std::string& key, const Range& range, std::size_t min_len,
                                     std::size_t max_len) const {
  const toml::node* node = require(key, "an array of numbers");
  std::vector<double> out;
  if (node->is_number()) {
    out.push_back(to_number(*node, key_path(key), range));
  } else if (node->is_array()) {
    const toml::array& arr = *node->as_array();
    for (std::size_t i = 0; i < arr.size(); ++i)
      out.push_back(to_number(arr[i], key_path(key) + "[" + std::to_string(i) + "]", range));
  } else {
    fail(key, "must be an array of numbers, got " + describe_node(*node));
  }
  if (out.size() < min_len || out.size() > max_len)
    fail(key, "has " + std::to_string(out.size()) + " values: must have between " + std::to_string(min_len) + " and " +
                  (max_len == static_cast<std::size_t>(-1) ? std::string("any number") : std::to_string(max_len)));
  return out;
}

}  // namespace armtune
