// The curve models of the sensitivity fits: names, values and parameter gradients, and the fit
// settings a sweep reads (method.md §8.3). See curve_fit.hpp.
#include <cmath>
#include <limits>
#include <stdexcept>

#include "armtune/analysis/curve_fit.hpp"
#include "armtune/config/enum_names.hpp"
#include "armtune/config/fields.hpp"

namespace armtune {

namespace {
constexpr EnumName<CurveModel> kCurveModels[] = {
    {CurveModel::power, "power"}, {CurveModel::loglinear, "loglinear"}, {CurveModel::powerlaw, "powerlaw"}};
}  // namespace

std::vector<std::string> curve_model_names() { return enum_names(kCurveModels); }

CurveModel curve_model_from_name(const std::string& name) {
  CurveModel m = CurveModel::power;
  if (!string_to_enum(kCurveModels, name, &m))
    throw std::invalid_argument("curve model: unknown name '" + name + "' (allowed: " + join(curve_model_names()) + ")");
  return m;
}

std::string curve_model_name(CurveModel model) { return enum_to_string(kCurveModels, model); }

const std::vector<std::string>& robust_loss_names() {
  static const std::vector<std::string> names = {"none", "huber", "cauchy"};
  return names;
}

const FieldTable<FitSettings>& fit_fields() {
  using F = FitSettings;
  static const FieldTable<F> table(
      "fit",
      {choice_field("model", &F::model, curve_model_names(), "power | loglinear | powerlaw (curve_fit.hpp)"),
       choice_field("loss", &F::loss, robust_loss_names(), "robust loss of the residuals"),
       number_field("loss_scale", &F::loss_scale, Range::positive(), "residual size where the loss bends, units of y"),
       number_field("exponent_min", &F::exponent_min, Range::any(), "lower bound on the exponent c"),
       number_field("exponent_max", &F::exponent_max, Range::any(), "upper bound on the exponent c"),
       integer_field("max_iterations", &F::max_iterations, 1, 100000, "Ceres iterations")},
      {{"exponent_min", "exponent_max", true}});
  return table;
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
