// A view of one table of a parsed config document (document.hpp), with its dotted path. Every
// read validates the value and marks the key as read; the first bad value throws ConfigError
// with one message naming the file, the dotted key, the value and what is allowed, e.g.
//   configs/paper.toml: controllers.rbf-iitsmc.mu = 1.5: must be in (0, 1)
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "armtune/config/error.hpp"
#include "armtune/config/range.hpp"

namespace toml {
inline namespace v3 {
class table;
class node;
}  // namespace v3
}  // namespace toml

namespace armtune {

class ConfigDoc;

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
  // True when the value at `key` was set with --set.
  bool overridden(const std::string& key) const;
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
  // A non-empty list of names: an array of strings, or one string of comma-separated names (the
  // form --set passes: --set study.optimizers=aspso,pso). With `allowed` given, each name must be
  // one of them.
  std::vector<std::string> strings(const std::string& key, const std::vector<std::string>& allowed = {}) const;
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

}  // namespace armtune
