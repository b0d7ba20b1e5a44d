#include "armtune/config/document.hpp"

#include <toml++/toml.h>

#include <filesystem>
#include <sstream>

#include "armtune/config/input_file.hpp"

namespace armtune {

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

// includer: the file whose `base` names `path` ("" for the file given on the command line).
toml::table parse_with_base(const std::string& path, const std::string& includer, int depth,
                            std::map<std::string, std::string>& origin) {
  if (depth > 8) throw ConfigError(path + ": base: more than 8 nested base files (a cycle?)");
  const std::string named = includer.empty() ? path : includer + ": base = \"" + path + "\"";
  const std::string text = read_input_file(path, named);
  toml::table t;
  try {
    t = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw ConfigError(path + ":" + std::to_string(e.source().begin.line) +
                      ": TOML syntax error: " + std::string(e.description()));
  }
  const toml::node* base = t.get("base");
  if (!base) {
    record_origin(t, "", path, origin);
    return t;
  }
  if (!base->is_string()) throw ConfigError(path + ": base: must be the path of a config file (a string)");
  std::filesystem::path bp(base->value_or(std::string()));
  if (bp.is_relative()) bp = std::filesystem::path(path).parent_path() / bp;
  toml::table merged = parse_with_base(bp.lexically_normal().string(), path, depth + 1, origin);
  t.erase("base");
  record_origin(t, "", path, origin);
  merge_into(merged, t);
  return merged;
}
}  // namespace

std::shared_ptr<ConfigDoc> ConfigDoc::load(const std::string& path, const std::vector<std::string>& overrides) {
  std::shared_ptr<ConfigDoc> doc(new ConfigDoc());
  doc->file_ = path;
  doc->table_ = std::make_unique<toml::table>(parse_with_base(path, "", 0, doc->origin_));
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
    throw ConfigError(name + ":" + std::to_string(e.source().begin.line) +
                      ": TOML syntax error: " + std::string(e.description()));
  }
  for (const auto& o : overrides) doc->apply_override(o);
  return doc;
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
  // a value set with --set is relative to the working directory
  if (overridden(key_path)) return p.lexically_normal().string();
  // a key inside an array of tables ("a.b[1].c") takes the origin of the array, the leaf recorded
  std::string owner = key_path;
  auto it = origin_.find(owner);
  while (it == origin_.end() && owner.find_last_of(".[") != std::string::npos) {
    owner.erase(owner.find_last_of(".["));
    it = origin_.find(owner);
  }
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

std::string toml_library_version() {
  return std::to_string(TOML_LIB_MAJOR) + "." + std::to_string(TOML_LIB_MINOR) + "." + std::to_string(TOML_LIB_PATCH);
}

}  // namespace armtune
