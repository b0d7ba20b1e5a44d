// Validated reading of TOML configuration files. Every value is checked on load; the first bad
// value stops with one message naming the file, the dotted key and what is allowed, e.g.
//   configs/paper.toml: controllers.rbf-iitsmc.mu = 1.5: must be in (0, 1)
// Every key that is not read by the loader is reported as unknown (check_unknown()).
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace toml {
inline namespace v3 {
class table;
class node;
}  // namespace v3
}  // namespace toml

namespace armtune {

// A configuration or input error: the CLI prints what() and exits with code 2.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An interval of allowed values, open or closed at each end.
struct Range {
  double lo = -1e308, hi = 1e308;
  bool lo_open = false, hi_open = false;
  static Range any();
  static Range open(double lo, double hi);
  static Range closed(double lo, double hi);
  static Range positive();      // (0, inf)
  static Range non_negative();  // [0, inf)
  static Range at_least(double lo);
  bool contains(double x) const;
  std::string describe() const;  // e.g. "(0, 1)", "> 0", ">= 0"
};

class ConfigDoc;

// A view of one table of a document, with its dotted path.
class ConfigNode {
 public:
  ConfigNode(ConfigDoc* doc, const toml::table* table, std::string path);

  bool has(const std::string& key) const;
  const std::string& path() const { return path_; }
  std::string key_path(const std::string& key) const;
  const std::string& file() const;

  ConfigNode child(const std::string& key) const;  // a required sub-table
  std::optional<ConfigNode> child_optional(const std::string& key) const;
  std::vector<ConfigNode> table_array(const std::string& key) const;  // [[key]] (may be empty)
  // Marks a key (and, for a table, everything below it) as read without reading it.
  void mark_used(const std::string& key) const;
  std::vector<std::string> keys() const;

  double number(const std::string& key, const Range& range) const;
  double number_or(const std::string& key, double fallback, const Range& range) const;
  long integer(const std::string& key, long lo, long hi) const;
  long integer_or(const std::string& key, long fallback, long lo, long hi) const;
  bool boolean(const std::string& key) const;
  bool boolean_or(const std::string& key, bool fallback) const;
  std::string string(const std::string& key, const std::vector<std::string>& allowed = {}) const;
  std::string string_or(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& allowed = {}) const;
  // A per-joint vector of length n: an array of n numbers, or one number broadcast to all n.
  Eigen::VectorXd vector(const std::string& key, int n, const Range& range) const;
  // An array of numbers of any length within [min_len, max_len].
  std::vector<double> list(const std::string& key, const Range& range, std::size_t min_len = 0,
                           std::size_t max_len = static_cast<std::size_t>(-1)) const;
  // A fixed-length array of exactly n numbers (no broadcast).
  Eigen::VectorXd array(const std::string& key, int n, const Range& range) const;

  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

 private:
  const toml::node* get(const std::string& key) const;
  const toml::node* require(const std::string& key, const char* what) const;
  double to_number(const toml::node& n, const std::string& key_path, const Range& range) const;

  ConfigDoc* doc_;
  const toml::table* table_;
  std::string path_;
};

// A parsed document: owns the TOML tree, the file name and the set of keys read so far.
class ConfigDoc {
 public:
  // Parses `path`, then applies `overrides` ("dotted.key=value", the value parsed as TOML,
  // else taken as a string). A top-level `base = "other.toml"` (relative to the file) loads
  // that file first and merges this one over it, table by table. Throws ConfigError on a
  // missing file or a syntax error.
  static std::shared_ptr<ConfigDoc> load(const std::string& path,
                                         const std::vector<std::string>& overrides = {});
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

// Parses "0.1,-0.5,0.3" into a vector; throws ConfigError naming `what` on a bad number.
Eigen::VectorXd parse_vector(const std::string& text, const std::string& what);

}  // namespace armtune
