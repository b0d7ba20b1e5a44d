#include "armtune/plants/config_reader.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include <toml++/toml.h>

namespace armtune {

namespace {

std::string format_number(double x) {
  std::ostringstream os;
  os.precision(12);
  os << x;
  return os.str();
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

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

Range Range::any() { return Range{}; }
Range Range::open(double lo, double hi) { return Range{lo, hi, true, true}; }
Range Range::closed(double lo, double hi) { return Range{lo, hi, false, false}; }
Range Range::positive() { return Range{0.0, 1e308, true, false}; }
Range Range::non_negative() { return Range{0.0, 1e308, false, false}; }
Range Range::at_least(double lo) { return Range{lo, 1e308, false, false}; }

bool Range::contains(double x) const {
  if (!std::isfinite(x)) return false;
  const bool lo_ok = lo_open ? x > lo : x >= lo;
  const bool hi_ok = hi_open ? x < hi : x <= hi;
  return lo_ok && hi_ok;
}

std::string Range::describe() const {
  const bool no_lo = lo <= -1e307, no_hi = hi >= 1e307;
  if (no_lo && no_hi) return "a finite number";
  if (no_hi) return std::string(lo_open ? "> " : ">= ") + format_number(lo);
  if (no_lo) return std::string(hi_open ? "< " : "<= ") + format_number(hi);
  return std::string("in ") + (lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
         (hi_open ? ")" : "]");
}

// ---------------------------------------------------------------------------------------------
ConfigNode::ConfigNode(ConfigDoc* doc, const toml::table* table, std::string path)
    : doc_(doc), table_(table), path_(std::move(path)) {}

const std::string& ConfigNode::file() const { return doc_->file(); }

std::string ConfigNode::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void ConfigNode::fail(const std::string& key, const std::string& message) const {
  std::string where = key.empty() ? path_ : key_path(key);
  std::string origin = doc_->overridden(where) ? " (set with --set)" : "";
  throw ConfigError(file() + ": " + where + origin + ": " + message);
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
    throw ConfigError(file() + ": " + kp + origin + ": must be a number " + range.describe() +
                      ", got " + describe_node(n));
  const double x = n.value<double>().value_or(std::nan(""));
  if (!range.contains(x))
    throw ConfigError(file() + ": " + kp + origin + " = " + format_number(x) + ": must be " +
                      range.describe());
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
    fail(key, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                  "], got " + describe_node(*n));
  const long v = static_cast<long>(n->value<int64_t>().value_or(0));
  if (v < lo || v > hi)
    fail(key, "= " + std::to_string(v) + ": must be an integer in [" + std::to_string(lo) + ", " +
                  std::to_string(hi) + "]");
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

bool ConfigNode::boolean_or(const std::string& key, bool fallback) const {
  return has(key) ? boolean(key) : fallback;
}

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

Eigen::VectorXd ConfigNode::vector(const std::string& key, int n, const Range& range) const {
  const toml::node* node = require(key, "a number or an array of numbers");
  Eigen::VectorXd v(n);
  if (node->is_number()) {
    v.setConstant(to_number(*node, key_path(key), range));
    return v;
  }
  if (!node->is_array())
    fail(key, "must be a number or an array of " + std::to_string(n) + " numbers, got " +
                  describe_node(*node));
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
    fail(key, "has " + std::to_string(out.size()) + " values: must have between " +
                  std::to_string(min_len) + " and " +
                  (max_len == static_cast<std::size_t>(-1) ? std::string("any number") : std::to_string(max_len)));
  return out;
}

// ---------------------------------------------------------------------------------------------
ConfigDoc::~ConfigDoc() = default;

namespace {
// Deep merge: values of `top` replace those of `base`; tables merge key by key.
void merge_into(toml::table& base, const toml::table& top) {
  for (auto&& [k, node] : top) {
    toml::node* existing = base.get(k.str());
    if (existing && existing->is_table() && node.is_table())
      merge_into(*existing->as_table(), *node.as_table());
    else
      base.insert_or_assign(k.str(), node);
  }
}

// Records, for every leaf of `t`, the file it comes from.
void record_origin(const toml::table& t, const std::string& prefix, const std::string& file,
                   std::map<std::string, std::string>& origin) {
  for (auto&& [k, node] : t) {
    const std::string p = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (node.is_table())
      record_origin(*node.as_table(), p, file, origin);
    else
      origin[p] = file;
  }
}

toml::table parse_with_base(const std::string& path, int depth, std::map<std::string, std::string>& origin) {
  if (depth > 8) throw ConfigError(path + ": base: more than 8 nested base files (a cycle?)");
  if (!std::filesystem::exists(path)) throw ConfigError(path + ": no such file");
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw ConfigError(path + ":" + std::to_string(e.source().begin.line) + ": TOML syntax error: " +
                      std::string(e.description()));
  }
  const toml::node* base = t.get("base");
  if (!base) {
    record_origin(t, "", path, origin);
    return t;
  }
  if (!base->is_string()) throw ConfigError(path + ": base: must be the path of a config file (a string)");
  std::filesystem::path bp(base->value_or(std::string()));
  if (bp.is_relative()) bp = std::filesystem::path(path).parent_path() / bp;
  toml::table merged = parse_with_base(bp.lexically_normal().string(), depth + 1, origin);
  t.erase("base");
  record_origin(t, "", path, origin);
  merge_into(merged, t);
  return merged;
}
}  // namespace

std::shared_ptr<ConfigDoc> ConfigDoc::load(const std::string& path, const std::vector<std::string>& overrides) {
  std::shared_ptr<ConfigDoc> doc(new ConfigDoc());
  doc->file_ = path;
  doc->table_ = std::make_unique<toml::table>(parse_with_base(path, 0, doc->origin_));
  for (const auto& o : overrides) doc->apply_override(o);
  return doc;
}

void ConfigDoc::merge(const std::string& prefix, const ConfigDoc& other, const std::vector<std::string>& skip_keys) {
  toml::table* t = table_.get();
  std::stringstream ss(prefix);
  for (std::string p; std::getline(ss, p, '.');) {
    if (!t->get(p)) t->insert(p, toml::table{});
    toml::node* n = t->get(p);
    if (!n->is_table()) throw ConfigError(file_ + ": " + prefix + ": is not a table");
    t = n->as_table();
  }
  toml::table top = *other.table_;
  for (const auto& k : skip_keys) top.erase(k);
  merge_into(*t, top);
}

std::shared_ptr<ConfigDoc> ConfigDoc::parse(const std::string& text, const std::string& name,
                                            const std::vector<std::string>& overrides) {
  std::shared_ptr<ConfigDoc> doc(new ConfigDoc());
  doc->file_ = name;
  try {
    doc->table_ = std::make_unique<toml::table>(toml::parse(text, name));
  } catch (const toml::parse_error& e) {
    throw ConfigError(name + ":" + std::to_string(e.source().begin.line) + ": TOML syntax error: " +
                      std::string(e.description()));
  }
  for (const auto& o : overrides) doc->apply_override(o);
  return doc;
}

void ConfigDoc::apply_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set " + assignment + ": must be key=value, e.g. scenario.horizon=4");
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) {
    if (p.empty()) throw ConfigError("--set " + assignment + ": empty component in key '" + key + "'");
    parts.push_back(p);
  }
  toml::table* t = table_.get();
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    toml::node* n = t->get(parts[i]);
    if (!n) {
      t->insert(parts[i], toml::table{});
      n = t->get(parts[i]);
    }
    if (!n->is_table())
      throw ConfigError(file_ + ": --set " + assignment + ": '" + parts[i] + "' is not a table");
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

ConfigNode ConfigDoc::root() { return ConfigNode(this, table_.get(), ""); }

std::string ConfigDoc::directory() const {
  auto p = std::filesystem::path(file_).parent_path();
  return p.empty() ? std::string(".") : p.string();
}

std::string ConfigDoc::resolve_key(const std::string& key_path) const {
  const toml::node* n = table_->at_path(key_path).node();
  if (!n || !n->is_string()) throw ConfigError(file_ + ": " + key_path + ": must be a path (a string)");
  const std::string value = n->value_or(std::string());
  std::filesystem::path p(value);
  if (p.is_absolute()) return p.string();
  const auto it = origin_.find(key_path);
  // a value set with --set is relative to the working directory
  if (overridden(key_path)) return p.lexically_normal().string();
  const std::string from = it != origin_.end() ? it->second : file_;
  auto dir = std::filesystem::path(from).parent_path();
  return (dir / p).lexically_normal().string();
}

std::string ConfigDoc::resolve(const std::string& relative) const {
  std::filesystem::path p(relative);
  if (p.is_absolute()) return p.string();
  return (std::filesystem::path(directory()) / p).lexically_normal().string();
}

namespace {
void find_unknown(const toml::table& t, const std::string& prefix, const std::set<std::string>& used,
                  const std::set<std::string>& subtrees, std::vector<std::string>& out) {
  for (auto&& [k, node] : t) {
    const std::string path = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (subtrees.count(path)) continue;
    if (node.is_table()) {
      if (!used.count(path))
        out.push_back(path);
      else
        find_unknown(*node.as_table(), path, used, subtrees, out);
    } else if (node.is_array_of_tables()) {
      if (!used.count(path)) {
        out.push_back(path);
        continue;
      }
      const toml::array& arr = *node.as_array();
      for (std::size_t i = 0; i < arr.size(); ++i)
        find_unknown(*arr[i].as_table(), path + "[" + std::to_string(i) + "]", used, subtrees, out);
    } else if (!used.count(path)) {
      out.push_back(path);
    }
  }
}
}  // namespace

void ConfigDoc::check_unknown() const {
  std::vector<std::string> unknown;
  find_unknown(*table_, "", used_, subtrees_, unknown);
  if (!unknown.empty()) {
    std::string origin = overridden(unknown.front()) ? " (set with --set)" : "";
    throw ConfigError(file_ + ": " + unknown.front() + origin + ": unknown key" +
                      (unknown.size() > 1 ? " (and " + std::to_string(unknown.size() - 1) + " more)" : ""));
  }
}

std::string ConfigDoc::to_toml() const {
  std::ostringstream os;
  os << *table_;
  return os.str();
}

std::string ConfigDoc::to_json() const {
  std::ostringstream os;
  os << toml::json_formatter{*table_};
  return os.str();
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
