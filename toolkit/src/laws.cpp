#include "armtune/toolkit/laws.hpp"

#include <stdexcept>
#include <type_traits>

#include "armtune/config/enum_names.hpp"
#include "armtune/config/format.hpp"

namespace armtune {

namespace {

// One string table for the closed set of laws (enum order), and which laws have a surface.
constexpr EnumName<Law> kLaws[] = {{Law::computed_torque, "computed-torque"},
                                   {Law::itsmc, "itsmc"},
                                   {Law::st_itsmc, "st-itsmc"},
                                   {Law::rbf_iitsmc, "rbf-iitsmc"}};

// One parameter of law struct P: its description and its member (exactly one pointer set).
template <class P>
struct Field {
  ParameterInfo info;
  Eigen::VectorXd P::*vector;
  double P::*scalar;
};

template <class P>
Field<P> per_joint(const char* name, Range range, Eigen::VectorXd P::*member) {
  return {{name, true, range}, member, nullptr};
}
template <class P>
Field<P> scalar(const char* name, Range range, double P::*member) {
  return {{name, false, range}, nullptr, member};
}

// The tables (method.md §2–3 give the ranges: α, μ in (0, 1); δ, Φ > 0; every gain >= 0).
template <class P>
const std::vector<Field<P>>& fields();

template <>
const std::vector<Field<ComputedTorqueParams>>& fields() {
  using P = ComputedTorqueParams;
  static const std::vector<Field<P>> f = {per_joint("kp", Range::non_negative(), &P::kp),
                                          per_joint("kd", Range::non_negative(), &P::kd)};
  return f;
}

template <>
const std::vector<Field<ItsmcParams>>& fields() {
  using P = ItsmcParams;
  static const std::vector<Field<P>> f = {
      per_joint("K1", Range::non_negative(), &P::K1),    per_joint("K2", Range::non_negative(), &P::K2),
      scalar("alpha", Range::open(0.0, 1.0), &P::alpha), per_joint("K", Range::non_negative(), &P::K),
      per_joint("eta", Range::non_negative(), &P::eta),  per_joint("Phi", Range::positive(), &P::Phi)};
  return f;
}

template <>
const std::vector<Field<StItsmcParams>>& fields() {
  using P = StItsmcParams;
  static const std::vector<Field<P>> f = {
      per_joint("K1", Range::non_negative(), &P::K1), per_joint("K2", Range::non_negative(), &P::K2),
      scalar("alpha", Range::open(0.0, 1.0), &P::alpha), per_joint("k1", Range::non_negative(), &P::k1),
      per_joint("k2", Range::non_negative(), &P::k2)};
  return f;
}

template <>
const std::vector<Field<RbfIitsmcParams>>& fields() {
  using P = RbfIitsmcParams;
  static const std::vector<Field<P>> f = {
      per_joint("kp", Range::non_negative(), &P::kp),       per_joint("ki", Range::non_negative(), &P::ki),
      scalar("mu", Range::open(0.0, 1.0), &P::mu),          scalar("alpha", Range::open(0.0, 1.0), &P::alpha),
      scalar("delta", Range::positive(), &P::delta),        per_joint("K", Range::non_negative(), &P::K),
      per_joint("eta", Range::non_negative(), &P::eta),     per_joint("Phi", Range::positive(), &P::Phi),
      per_joint("gamma", Range::non_negative(), &P::gamma), scalar("sigma", Range::non_negative(), &P::sigma)};
  return f;
}

template <class P>
std::vector<ParameterInfo> infos() {
  std::vector<ParameterInfo> out;
  for (const Field<P>& f : fields<P>()) out.push_back(f.info);
  return out;
}

// The slot of parameter `index` in p (Q = P or const P, Slot the matching slot type).
template <class Slot, class Q>
Slot slot_of(Q& p, std::size_t index) {
  using P = std::remove_const_t<Q>;
  const Field<P>& f = fields<P>().at(index);
  Slot s;
  if (f.vector) s.vector = &(p.*f.vector);
  if (f.scalar) s.scalar = &(p.*f.scalar);
  return s;
}

std::size_t index_of(Law law, const std::string& name) {
  const std::vector<ParameterInfo>& table = law_parameters(law);
  for (std::size_t i = 0; i < table.size(); ++i)
    if (table[i].name == name) return i;
  parameter_of(law, name);  // throws naming the allowed names
  return table.size();
}

}  // namespace

const char* law_to_string(Law law) { return enum_to_string(kLaws, law); }

bool string_to_law(const std::string& name, Law* law) { return string_to_enum(kLaws, name, law); }

const std::vector<Law>& all_laws() {
  static const std::vector<Law> laws = {Law::computed_torque, Law::itsmc, Law::st_itsmc, Law::rbf_iitsmc};
  return laws;
}

std::vector<std::string> law_names() { return enum_names(kLaws); }

bool law_has_surface(Law law) { return law != Law::computed_torque; }

FractionalSettings RbfIitsmcParams::fractional_settings() const {
  FractionalSettings s;
  static_cast<FractionalApproximation&>(s) = fractional;
  s.mu = mu;
  return s;
}

RbfSettings RbfIitsmcParams::rbf_settings() const {
  RbfSettings s;
  static_cast<RbfLayout&>(s) = rbf;
  s.gamma = gamma;
  s.sigma = sigma;
  return s;
}

ControllerSpec empty_spec(Law law) {
  switch (law) {
    case Law::computed_torque:
      return {ComputedTorqueParams{}};
    case Law::itsmc:
      return {ItsmcParams{}};
    case Law::st_itsmc:
      return {StItsmcParams{}};
    case Law::rbf_iitsmc:
      return {RbfIitsmcParams{}};
  }
  throw std::invalid_argument("empty_spec: unknown law");
}

const std::vector<ParameterInfo>& law_parameters(Law law) {
  static const std::vector<ParameterInfo> tables[] = {infos<ComputedTorqueParams>(), infos<ItsmcParams>(),
                                                      infos<StItsmcParams>(), infos<RbfIitsmcParams>()};
  return tables[static_cast<int>(law)];
}

std::vector<std::string> parameter_names(Law law) {
  std::vector<std::string> names;
  for (const ParameterInfo& p : law_parameters(law)) names.push_back(p.name);
  return names;
}

const ParameterInfo* find_parameter(Law law, const std::string& name) {
  for (const ParameterInfo& p : law_parameters(law))
    if (p.name == name) return &p;
  return nullptr;
}

const ParameterInfo& parameter_of(Law law, const std::string& name) {
  if (const ParameterInfo* p = find_parameter(law, name)) return *p;
  throw std::invalid_argument("'" + name + "' is not a parameter of " + law_to_string(law) +
                              " (allowed: " + join(parameter_names(law)) + ")");
}

ParameterSlot parameter_slot(ControllerSpec& spec, std::size_t index) {
  return std::visit([index](auto& p) { return slot_of<ParameterSlot>(p, index); }, spec.params);
}

ConstParameterSlot parameter_slot(const ControllerSpec& spec, std::size_t index) {
  return std::visit([index](const auto& p) { return slot_of<ConstParameterSlot>(p, index); }, spec.params);
}

void set_parameter(ControllerSpec& spec, const std::string& name, int joint, double value) {
  const ParameterSlot s = parameter_slot(spec, index_of(spec.law(), name));
  if (s.scalar) {
    *s.scalar = value;
  } else if (joint < 0) {
    s.vector->setConstant(value);
  } else if (joint < s.vector->size()) {
    (*s.vector)[joint] = value;
  } else {
    throw std::invalid_argument("parameter " + name + ": joint " + std::to_string(joint + 1) + " out of range");
  }
}

double get_parameter(const ControllerSpec& spec, const std::string& name, int joint) {
  const ConstParameterSlot slot = parameter_slot(spec, index_of(spec.law(), name));
  if (slot.scalar) return *slot.scalar;
  const int j = joint < 0 ? 0 : joint;
  if (j >= slot.vector->size())
    throw std::invalid_argument("parameter " + name + ": joint " + std::to_string(j + 1) + " out of range (" +
                                std::to_string(slot.vector->size()) + " values)");
  return (*slot.vector)[j];
}

void validate(const ControllerSpec& spec, int n) {
  const std::string law = law_to_string(spec.law());
  const std::vector<ParameterInfo>& table = law_parameters(spec.law());
  for (std::size_t k = 0; k < table.size(); ++k) {
    const ParameterInfo& p = table[k];
    const ConstParameterSlot slot = parameter_slot(spec, k);
    if (slot.scalar) {
      if (!p.range.contains(*slot.scalar))
        throw std::invalid_argument(law + "." + p.name + " = " + format_number(*slot.scalar) + ": must be " +
                                    p.range.describe());
      continue;
    }
    const Eigen::VectorXd& v = *slot.vector;
    if (v.size() != n)
      throw std::invalid_argument(law + "." + p.name + ": has " + std::to_string(v.size()) + " values, needs " +
                                  std::to_string(n));
    for (int i = 0; i < n; ++i)
      if (!p.range.contains(v[i]))
        throw std::invalid_argument(law + "." + p.name + "[" + std::to_string(i + 1) + "] = " + format_number(v[i]) +
                                    ": must be " + p.range.describe());
  }
}

}  // namespace armtune
