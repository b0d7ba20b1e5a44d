// A settings struct as JSON for a run record, written from its FieldTable (config/fields.hpp):
// one member per recorded setting, named as the record knows it, null for a setting that is off.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <variant>

#include "armtune/config/fields.hpp"

namespace armtune::cli {

inline nlohmann::json field_json(const FieldValue& value) {
  return std::visit(
      [](const auto& v) -> nlohmann::json {
        if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::monostate>)
          return nullptr;
        else
          return v;
      },
      value);
}

template <class S>
nlohmann::json fields_json(const FieldTable<S>& table, const S& settings) {
  nlohmann::json j = nlohmann::json::object();
  table.for_each_value(settings, [&](const std::string& key, const FieldValue& v) { j[key] = field_json(v); });
  return j;
}

}  // namespace armtune::cli
