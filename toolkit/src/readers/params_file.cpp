#include "armtune/toolkit/readers/params_file.hpp"

#include <sstream>
#include <vector>

#include "armtune/config/format.hpp"

namespace armtune {

void apply_params_file(ConfigDoc& doc, const std::string& params_file, Law law, int n) {
  const std::string law_name = law_to_string(law);
  auto params = ConfigDoc::load(params_file);
  ConfigNode root = params->root();
  const std::string file_law = root.string_or("law", law_name, law_names());
  if (file_law != law_name)
    throw ConfigError(params_file + ": law = \"" + file_law + "\" but the controller run is \"" + law_name + "\"");
  root.mark_used("meta");  // provenance written by `armtune tune`, not a parameter
  for (const std::string& k : root.keys()) {
    if (k == "law" || k == "meta") continue;
    const ParameterInfo* info = find_parameter(law, k);
    if (!info) root.fail(k, "is not a parameter of " + law_name + " (allowed: " + join(parameter_names(law)) + ")");
    if (info->per_joint)
      root.vector(k, n, info->range);
    else
      root.number(k, info->range);
  }
  params->check_unknown();
  std::vector<std::string> skip = {"law", "meta"};
  for (const std::string& k : root.keys())
    if (doc.overridden("controllers." + law_name + "." + k)) skip.push_back(k);
  doc.merge("controllers." + law_name, *params, skip);
}

std::string toml_float(double v) {
  std::string s = format_exact(v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // TOML floats need a '.' or an exponent
  return s;
}

std::string params_toml(const ControllerSpec& spec, int n) {
  std::ostringstream os;
  os << "law = \"" << law_to_string(spec.law()) << "\"\n";
  const std::vector<ParameterInfo>& table = law_parameters(spec.law());
  for (std::size_t k = 0; k < table.size(); ++k) {
    const ConstParameterSlot slot = parameter_slot(spec, k);
    os << table[k].name << " = ";
    if (slot.scalar) {
      os << toml_float(*slot.scalar) << "\n";
      continue;
    }
    os << "[";
    for (int i = 0; i < n; ++i) os << (i ? ", " : "") << toml_float((*slot.vector)[i]);
    os << "]\n";
  }
  return os.str();
}

nlohmann::json params_json(const ControllerSpec& spec, int n) {
  nlohmann::json j = nlohmann::json::object();
  const std::vector<ParameterInfo>& table = law_parameters(spec.law());
  for (std::size_t k = 0; k < table.size(); ++k) {
    const ConstParameterSlot slot = parameter_slot(spec, k);
    if (slot.scalar)
      j[table[k].name] = *slot.scalar;
    else
      j[table[k].name] = std::vector<double>(slot.vector->data(), slot.vector->data() + n);
  }
  return j;
}

}  // namespace armtune
