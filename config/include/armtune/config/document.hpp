// A parsed TOML config document: owns the tree, the file name, where each value came from
// (a file and its `base` files, or --set) and the set of keys read so far, so that a key no
// reader used is reported as unknown (check_unknown). The only code that includes toml++ is
// the config module's own sources.
#pragma once

#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "armtune/config/error.hpp"
#include "armtune/config/node.hpp"

namespace armtune {

// A parsed document: owns the TOML tree, the file name and the set of keys read so far.
class ConfigDoc {
 public:
  // Parses `path`, then applies `overrides` ("dotted.key=value", the value parsed as TOML,
  // else taken as a string). A top-level `base = "other.toml"` (relative to the file) loads
  // that file first and merges this one over it, table by table. Throws ConfigError on a
  // missing file or a syntax error.
  static std::shared_ptr<ConfigDoc> load(const std::string& path, const std::vector<std::string>& overrides = {});
  static std::shared_ptr<ConfigDoc> parse(const std::string& text, const std::string& name,
                                          const std::vector<std::string>& overrides = {});
  ~ConfigDoc();

  ConfigNode root();
  const std::string& file() const { return file_; }
  // Directory of the file, for resolving relative paths named inside it.
  std::string directory() const;
  std::string resolve(const std::string& relative) const;
  // The string value at dotted `key_path` as a path, resolved against the directory of the
  // file that set it (a base file's relative paths stay relative to the base file).
  std::string resolve_key(const std::string& key_path) const;
  // Throws ConfigError naming the first key that no loader read.
  void check_unknown() const;
  // The document as TOML text (after overrides), for run records.
  std::string to_toml() const;
  // The document as JSON text, for run records.
  std::string to_json() const;

  // Merges `other` over the table at dotted `prefix` (created if missing), e.g. a parameter
  // file over controllers.rbf-iitsmc.
  void merge(const std::string& prefix, const ConfigDoc& other, const std::vector<std::string>& skip_keys = {});

  void mark(const std::string& key_path) { used_.insert(key_path); }
  // Marks a key and everything below it as read.
  void mark_subtree(const std::string& key_path) { subtrees_.insert(key_path); }
  bool overridden(const std::string& key_path) const { return overridden_.count(key_path) > 0; }

 private:
  ConfigDoc() = default;
  void apply_override(const std::string& assignment);

  std::unique_ptr<toml::table> table_;
  std::string file_;
  std::set<std::string> used_;
  std::set<std::string> subtrees_;
  std::set<std::string> overridden_;
  std::map<std::string, std::string> origin_;  // dotted key -> file that set it
};

// The toml++ version the documents are parsed with, e.g. "3.3.0" (for run records).
std::string toml_library_version();

}  // namespace armtune
