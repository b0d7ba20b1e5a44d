// The curve models of the sensitivity fits: names, values and parameter gradients
// (SPEC §8). See curve_fit.hpp.
#include <cmath>
#include <limits>
#include <stdexcept>

#include "armtune/analysis/curve_fit.hpp"

namespace armtune {

CurveModel curve_model_from_name(const std::string& name) {
  if (name == "power") return CurveModel::power;
  if (name == "loglinear") return CurveModel::loglinear;
  if (name == "powerlaw") return CurveModel::powerlaw;
  throw std::invalid_argument("curve model: unknown name '" + name +
                              "' (allowed: power, loglinear, powerlaw)");
}

std::string curve_model_name(CurveModel model) {
  switch (model) {
    case CurveModel::power:
      return "power";
    case CurveModel::loglinear:
      return "loglinear";
    case CurveModel::powerlaw:
      return "powerlaw";
  }
  return "unknown";
}

std::vector<std::string> curve_model_parameters(CurveModel model) {
  switch (model) {
    case CurveModel::power:
      return {"a", "b", "c"};
    case CurveModel::loglinear:
      return {"a", "b"};
    case CurveModel::powerlaw:
      return {"b", "c"};
  }
  return {};
}

double curve_model_value(CurveModel model, const std::vector<double>& t, double x) {
  switch (model) {
    case CurveModel::power:
      return t[0] + t[1] * std::pow(x, t[2]);
    case CurveModel::loglinear:
      return t[0] + t[1] * std::log(x);
    case CurveModel::powerlaw:
      return t[0] * std::pow(x, t[1]);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

std::vector<double> curve_model_gradient(CurveModel model, const std::vector<double>& t, double x) {
  const double lx = std::log(x);
  switch (model) {
    case CurveModel::power: {
      const double z = std::pow(x, t[2]);
      return {1.0, z, t[1] * z * lx};
    }
    case CurveModel::loglinear:
      return {1.0, lx};
    case CurveModel::powerlaw: {
      const double z = std::pow(x, t[1]);
      return {z, t[0] * z * lx};
    }
  }
  return {};
}

}  // namespace armtune
