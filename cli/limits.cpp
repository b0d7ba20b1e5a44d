#include "limits.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>
#include <variant>

#include "armtune/config/error.hpp"
#include "armtune/config/format.hpp"

namespace armtune::cli {

namespace {

std::string megabytes(double bytes) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.0f MB", std::ceil(bytes / 1e6));
  return buf;
}

}  // namespace

void check_threads(const Experiment& x, long threads, const std::string& what) {
  if (threads >= 0 && static_cast<std::size_t>(threads) > x.limits.max_threads)
    throw ConfigError(what + " = " + std::to_string(threads) + ": must be in [0, " +
                      std::to_string(x.limits.max_threads) + "] (limits.max_threads of " + x.config_path +
                      "; 0 = every core)");
  const double per_run = controller_bytes(x);
  if (per_run <= 0.0) return;
  const double concurrent =
      threads > 0 ? static_cast<double>(threads) : std::max(1.0, static_cast<double>(std::thread::hardware_concurrency()));
  char detail[160];
  std::snprintf(detail, sizeof detail, "%.0f thread(s), each with a Grünwald–Letnikov history of ~%s", concurrent,
                megabytes(per_run).c_str());
  check_memory(x, concurrent * per_run, "controllers.rbf-iitsmc.fractional (grunwald_letnikov, memory 0 = full)",
               detail);
}

double controller_bytes(const Experiment& x) {
  double bytes = 0.0;
  const double n = x.nominal.dof();
  for (const auto& [law, spec] : x.controllers) {
    const auto* p = std::get_if<RbfIitsmcParams>(&spec.params);
    if (!p || p->fractional.method != "grunwald_letnikov") continue;
    const FractionalApproximation& f = p->fractional;
    // GrunwaldLetnikovIntegral: n × capacity samples and capacity weights (fractional.cpp).
    const double capacity = f.memory == 0 ? std::ceil((f.horizon + f.history) / x.scenario.control_period) + 2.0
                                          : static_cast<double>(f.memory) + 1.0;
    bytes = std::max(bytes, 8.0 * capacity * (n + 1.0));
  }
  return bytes;
}

double recorded_run_bytes(const Experiment& x) {
  const double ticks = std::round(x.scenario.horizon / x.scenario.control_period);
  const double n = x.nominal.dof();
  const double rows = std::ceil(ticks / std::max(1, x.decimation));
  // The decimated trace (6 signals and the time), its CSV text (at most 17 characters a number
  // with its comma) and the streamed metrics' torque window (MetricsAccumulator, method.md §5.1).
  const double window = std::min(ticks, 2.0 * std::round(x.metrics.chatter_window / (2.0 * x.scenario.control_period)) + 1.0);
  double bytes = 8.0 * (6.0 * rows * n + rows) + 17.0 * rows * (6.0 * n + 1.0) + 8.0 * n * (window + 1.0) +
                 controller_bytes(x);
  const PracticalEffects& pe = x.scenario.practical;
  if (pe.noise_q_std > 0.0 || pe.noise_dq_std > 0.0) bytes += 8.0 * ticks * 2.0 * n;
  return bytes;
}

void check_memory(const Experiment& x, double bytes, const std::string& key, const std::string& detail) {
  if (bytes <= x.limits.memory_mb * 1e6) return;
  throw ConfigError(x.config_path + ": " + key + ": needs ~" + megabytes(bytes) + " (" + detail +
                    "), above limits.memory_mb = " + format_g(x.limits.memory_mb, 10) + "; lower it or raise the cap");
}

void check_recorded_runs(const Experiment& x, std::size_t concurrent) {
  const double ticks = std::round(x.scenario.horizon / x.scenario.control_period);
  char detail[256];
  std::snprintf(detail, sizeof detail,
                "%zu recorded run(s) of %.4g control ticks x %d joints: every %d-th tick of 6 signals, 8 B a "
                "number and up to 17 B of CSV text",
                concurrent, ticks, x.nominal.dof(), std::max(1, x.decimation));
  check_memory(x, static_cast<double>(concurrent) * recorded_run_bytes(x),
               "scenario.horizon = " + format_g(x.scenario.horizon, 10), detail);
}

}  // namespace armtune::cli
