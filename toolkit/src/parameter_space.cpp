#include "armtune/toolkit/parameter_space.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "armtune/config/format.hpp"

namespace armtune {

std::string ParameterDef::label() const { return joint < 0 ? name : name + std::to_string(joint + 1); }

ParameterSpace::ParameterSpace(Law law, int n, std::vector<ParameterDef> defs)
    : law_(law), n_(n), defs_(std::move(defs)) {
  for (std::size_t i = 0; i < defs_.size(); ++i) {
    const ParameterDef& d = defs_[i];
    const std::string where =
        std::string("tuning.space.") + law_to_string(law_) + "[" + std::to_string(i) + "] (" + d.label() + ")";
    const ParameterInfo* info = nullptr;
    try {
      info = &parameter_of(law_, d.name);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + ": " + e.what());
    }
    if (d.joint >= 0 && !info->per_joint)
      throw std::invalid_argument(where + ": " + d.name + " is a scalar: joint must be 0 (all)");
    if (d.joint >= n_) throw std::invalid_argument(where + ": joint must be in 0.." + std::to_string(n_));
    const Range& r = info->range;
    if (d.tuned) {
      const std::string bounds = "[" + format_number(d.lower) + ", " + format_number(d.upper) + "]";
      if (!(d.lower < d.upper)) throw std::invalid_argument(where + ": bounds " + bounds + ": lower must be < upper");
      if (!r.contains(d.lower) || !r.contains(d.upper))
        throw std::invalid_argument(where + ": bounds " + bounds + ": must lie in the allowed range " + r.describe());
      if (d.log_scale && !(d.lower > 0.0))
        throw std::invalid_argument(where + ": bounds " + bounds + ": a log scale needs lower > 0");
      tuned_.push_back(i);
    } else if (!r.contains(d.value)) {
      throw std::invalid_argument(where + ": value = " + format_number(d.value) + ": must be " + r.describe());
    }
  }
  if (tuned_.empty()) throw std::invalid_argument("tuning: no parameter is tuned");
}

std::vector<const ParameterDef*> ParameterSpace::tuned() const {
  std::vector<const ParameterDef*> out;
  for (std::size_t i : tuned_) out.push_back(&defs_[i]);
  return out;
}

std::vector<std::string> ParameterSpace::labels() const {
  std::vector<std::string> out;
  for (std::size_t i : tuned_) out.push_back(defs_[i].label());
  return out;
}

std::vector<double> ParameterSpace::to_physical(const double* x) const {
  std::vector<double> p(tuned_.size());
  for (std::size_t k = 0; k < tuned_.size(); ++k) {
    const ParameterDef& d = defs_[tuned_[k]];
    const double u = std::clamp(x[k], 0.0, 1.0);
    p[k] = d.log_scale ? d.lower * std::pow(d.upper / d.lower, u) : d.lower + u * (d.upper - d.lower);
    p[k] = std::clamp(p[k], d.lower, d.upper);  // rounding of pow at u = 1
  }
  return p;
}

std::vector<double> ParameterSpace::to_normalised(const std::vector<double>& physical) const {
  if (physical.size() != tuned_.size()) throw std::invalid_argument("to_normalised: wrong size");
  std::vector<double> x(tuned_.size());
  for (std::size_t k = 0; k < tuned_.size(); ++k) {
    const ParameterDef& d = defs_[tuned_[k]];
    x[k] = d.log_scale ? std::log(physical[k] / d.lower) / std::log(d.upper / d.lower)
                       : (physical[k] - d.lower) / (d.upper - d.lower);
  }
  return x;
}

std::vector<std::string> ParameterSpace::on_bound(const double* x, double tolerance) const {
  std::vector<std::string> out;
  const std::vector<double> p = to_physical(x);
  for (std::size_t k = 0; k < tuned_.size(); ++k) {
    const ParameterDef& d = defs_[tuned_[k]];
    if (x[k] <= tolerance) out.push_back(d.label() + " = " + format_number(p[k]) + " (lower bound)");
    if (x[k] >= 1.0 - tolerance) out.push_back(d.label() + " = " + format_number(p[k]) + " (upper bound)");
  }
  return out;
}

void ParameterSpace::apply(const double* x, ControllerSpec& spec) const {
  for (const ParameterDef& d : defs_)
    if (!d.tuned) set_parameter(spec, d.name, d.joint, d.value);
  const std::vector<double> p = to_physical(x);
  for (std::size_t k = 0; k < tuned_.size(); ++k) {
    const ParameterDef& d = defs_[tuned_[k]];
    set_parameter(spec, d.name, d.joint, p[k]);
  }
}

}  // namespace armtune
