// One string table per closed set of names (laws, plant kinds, run status, bound handling …),
// in the manner of Ceres' types.h (StringToX / XToString): the table lists each value with the
// name used in configs, on the command line and in records, and these helpers read it both ways.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace armtune {

template <class E>
struct EnumName {
  E value;
  const char* name;
};

// The name of `value` in `table` ("?" for a value the table does not list).
template <class E, std::size_t N>
const char* enum_to_string(const EnumName<E> (&table)[N], E value) {
  for (const EnumName<E>& e : table)
    if (e.value == value) return e.name;
  return "?";
}

// The value called `name`; false (and *value untouched) for a name the table does not list.
template <class E, std::size_t N>
bool string_to_enum(const EnumName<E> (&table)[N], const std::string& name, E* value) {
  for (const EnumName<E>& e : table) {
    if (name == e.name) {
      *value = e.value;
      return true;
    }
  }
  return false;
}

// Every name of the table, in its order.
template <class E, std::size_t N>
std::vector<std::string> enum_names(const EnumName<E> (&table)[N]) {
  std::vector<std::string> names;
  for (const EnumName<E>& e : table) names.emplace_back(e.name);
  return names;
}

}  // namespace armtune
