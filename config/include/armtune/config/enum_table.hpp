// One string table per closed set of names (Ceres types.h: XToString / StringToX): the enum is
// what code compares, the table is the only place its names are spelt, and the list of names in
// every "must be one of" message comes from it.
#pragma once

#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace armtune {

template <class E>
class EnumTable {
 public:
  EnumTable(std::initializer_list<std::pair<E, const char*>> entries) : entries_(entries) {}

  // The name of `value`; "?" for a value outside the table (a cast integer).
  const char* to_string(E value) const {
    for (const auto& [v, name] : entries_)
      if (v == value) return name;
    return "?";
  }
  // True, and *value set, when `text` is one of the names.
  bool from_string(const std::string& text, E* value) const {
    for (const auto& [v, name] : entries_) {
      if (text == name) {
        *value = v;
        return true;
      }
    }
    return false;
  }
  bool contains(E value) const {
    for (const auto& entry : entries_)
      if (entry.first == value) return true;
    return false;
  }
  // The names in table order.
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& entry : entries_) out.emplace_back(entry.second);
    return out;
  }

 private:
  std::vector<std::pair<E, const char*>> entries_;
};

}  // namespace armtune
