#include "armtune/optimisers/nlopt_optimizer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <mutex>
#include <nlopt.hpp>
#include <random>
#include <stdexcept>
#include <vector>

#include "armtune/config/enum_names.hpp"
#include "armtune/config/format.hpp"
#include "armtune/optimisers/run_control.hpp"
#include "armtune/optimisers/swarm_core.hpp"

namespace armtune {

namespace {

// NLopt's random generator is shared; see the header.
std::mutex& nlopt_rng_mutex() {
  static std::mutex m;
  return m;
}

// The one table of NLopt algorithm names (optimizer_names() lists them with "nlopt:").
constexpr EnumName<nlopt::algorithm> kAlgorithms[] = {{nlopt::GN_DIRECT_L, "GN_DIRECT_L"},
                                                      {nlopt::GN_CRS2_LM, "GN_CRS2_LM"},
                                                      {nlopt::GN_ISRES, "GN_ISRES"},
                                                      {nlopt::GN_ESCH, "GN_ESCH"},
                                                      {nlopt::GN_MLSL_LDS, "GN_MLSL_LDS"}};

nlopt::algorithm parse_algorithm(const std::string& name) {
  nlopt::algorithm a = nlopt::GN_DIRECT_L;
  if (!string_to_enum(kAlgorithms, name, &a))
    throw std::invalid_argument("unknown NLopt algorithm \"" + name + "\" (allowed: " + join(enum_names(kAlgorithms)) +
                                ")");
  return a;
}

// Everything the NLopt callback touches during one run.
struct Run {
  const Objective* objective = nullptr;
  const StopCriteria* stop = nullptr;
  const IterationCallback* cb = nullptr;
  const RunControl* control = nullptr;  // optional
  std::size_t replayed = 0;             // evaluations answered from control->replay so far
  nlopt::opt* opt = nullptr;
  std::size_t record_every = 1;
  RunClock clock;

  std::vector<double> x;  // the point handed to the objective, clipped to [0,1]
  OptimizationResult* result = nullptr;
  double block_sum = 0.0;
  std::size_t block_count = 0;
  double best_at_last_record = std::numeric_limits<double>::infinity();
  std::size_t no_improve = 0;

  std::exception_ptr error;
  const char* own_reason = nullptr;  // set when one of our criteria force-stopped the run

  void emit_record() {
    IterationRecord rec;
    rec.iteration = result->log.size();
    rec.evaluations = result->evaluations;
    rec.best = result->best_value;
    rec.mean = block_sum / static_cast<double>(block_count);
    rec.wall_seconds = clock.seconds();
    block_sum = 0.0;
    block_count = 0;
    if (rec.iteration > 0) no_improve = rec.best < best_at_last_record ? 0 : no_improve + 1;
    best_at_last_record = rec.best;
    result->log.push_back(rec);
    if (*cb) (*cb)(result->log.back());
  }

  // A pseudo-iteration is complete when its record has just been written.
  const char* check_stop() const {
    const std::size_t iterations = result->log.empty() ? 0 : result->log.size() - 1;
    const bool complete = block_count == 0 && !result->log.empty();
    return reached_stop(*stop, {result->best_value, result->evaluations, iterations, complete, no_improve}, clock);
  }

  // The cost of x: from the replayed trace while it lasts (method.md §7.7), else evaluated.
  double answer() {
    const EvaluationTrace* trace = control ? control->replay : nullptr;
    if (trace && replayed < trace->size()) {
      const double* recorded = &trace->x[replayed * trace->dimension];
      if (trace->dimension != x.size() || std::memcmp(recorded, x.data(), x.size() * sizeof(double)) != 0)
        throw std::runtime_error("replay: NLopt asked at evaluation " + std::to_string(replayed + 1) +
                                 " for another point than the recorded run did; the trace belongs to another run");
      return trace->J[replayed++];
    }
    const double J = objective->evaluate(x.data(), std::numeric_limits<double>::infinity(), 0).value;
    if (control && control->evaluated) control->evaluated(x.data(), x.size(), J);
    return J;
  }

  double call(const double* xin) {
    if (error || own_reason || result->evaluations >= stop->max_evaluations) {
      // Never call the objective past a stop: NLopt may ask once more before it notices.
      if (!error && !own_reason) own_reason = "max_evaluations";
      opt->force_stop();
      return HUGE_VAL;
    }
    try {
      for (std::size_t k = 0; k < x.size(); ++k) x[k] = std::clamp(xin[k], 0.0, 1.0);
      const double J = answer();
      ++result->evaluations;
      if (J < result->best_value) {
        result->best_value = J;
        result->best_x = x;
      }
      block_sum += J;
      ++block_count;
      if (block_count == record_every) emit_record();
      // max_evaluations is left to NLopt's own maxeval (stop reason from its result code).
      const char* reason = check_stop();
      if (reason == nullptr && control && control->stop_requested && control->stop_requested())
        reason = kInterruptedReason;
      if (reason != nullptr && std::string(reason) != "max_evaluations") {
        own_reason = reason;
        opt->force_stop();
      }
      return J;
    } catch (...) {
      error = std::current_exception();
      opt->force_stop();
      return HUGE_VAL;
    }
  }
};

double nlopt_callback(unsigned, const double* x, double*, void* data) { return static_cast<Run*>(data)->call(x); }

const char* reason_of(nlopt::result r) {
  switch (r) {
    case nlopt::MAXEVAL_REACHED:
      return "max_evaluations";
    case nlopt::MAXTIME_REACHED:
      return "wall_time";
    case nlopt::STOPVAL_REACHED:
      return "target";
    case nlopt::FTOL_REACHED:
      return "nlopt:ftol_reached";
    case nlopt::XTOL_REACHED:
      return "nlopt:xtol_reached";
    default:
      return "nlopt:success";
  }
}

}  // namespace

std::vector<std::string> nlopt_algorithm_names() { return enum_names(kAlgorithms); }

NloptOptimizer::NloptOptimizer(const std::string& algorithm, const NloptSettings& settings)
    : algorithm_(algorithm), settings_(settings) {
  parse_algorithm(algorithm_);
  settings_.validate();
}

OptimizationResult NloptOptimizer::minimize(const Objective& objective, const StopCriteria& stop, std::uint64_t seed,
                                            const IterationCallback& cb, const RunControl* control) {
  stop.validate();
  const std::size_t d = objective.dimension();
  if (d == 0) throw std::invalid_argument("objective dimension must be >= 1");
  last_result_ = OptimizationResult{};
  OptimizationResult& result = last_result_;
  result.best_x.assign(d, 0.5);

  Run run;
  run.objective = &objective;
  run.stop = &stop;
  run.cb = &cb;
  run.control = control;
  run.record_every = settings_.record_every;
  run.x.assign(d, 0.5);
  run.result = &result;

  const unsigned n = static_cast<unsigned>(d);
  nlopt::opt opt(parse_algorithm(algorithm_), n);
  run.opt = &opt;
  opt.set_lower_bounds(std::vector<double>(d, 0.0));
  opt.set_upper_bounds(std::vector<double>(d, 1.0));
  opt.set_min_objective(nlopt_callback, &run);
  // NLopt takes an int budget; beyond that our own guard in Run::call still holds.
  opt.set_maxeval(static_cast<int>(std::min<std::size_t>(stop.max_evaluations, std::numeric_limits<int>::max())));
  if (stop.wall_limited()) opt.set_maxtime(stop.max_wall_seconds);
  const nlopt::algorithm algo = parse_algorithm(algorithm_);
  if (settings_.population > 0 && (algo == nlopt::GN_CRS2_LM || algo == nlopt::GN_ISRES || algo == nlopt::GN_ESCH)) {
    opt.set_population(static_cast<unsigned>(settings_.population));
  }
  if (algo == nlopt::GN_MLSL_LDS) {
    nlopt::opt local(nlopt::LN_BOBYQA, n);
    local.set_lower_bounds(std::vector<double>(d, 0.0));
    local.set_upper_bounds(std::vector<double>(d, 1.0));
    local.set_xtol_rel(settings_.local_xtol_rel);
    const std::size_t local_maxeval = settings_.local_maxeval > 0
                                          ? settings_.local_maxeval
                                          : std::max<std::size_t>(4 * (d + 1), stop.max_evaluations / 10);
    local.set_maxeval(static_cast<int>(std::min<std::size_t>(local_maxeval, std::numeric_limits<int>::max())));
    opt.set_local_optimizer(local);
  }

  std::vector<double> x0(d);
  std::mt19937_64 rng(seed);
  for (double& xi : x0) xi = uniform01(rng);
  double f_opt = HUGE_VAL;

  const char* reason = nullptr;
  {
    std::lock_guard<std::mutex> lock(nlopt_rng_mutex());
    nlopt::srand(static_cast<unsigned long>(seed));
    try {
      reason = reason_of(opt.optimize(x0, f_opt));
    } catch (const nlopt::roundoff_limited&) {
      reason = "nlopt:roundoff_limited";
    } catch (const nlopt::forced_stop&) {
      reason = run.own_reason != nullptr ? run.own_reason : "max_evaluations";
    } catch (...) {
      if (!run.error) {
        result.stop_reason = "exception";
        result.wall_seconds = run.clock.seconds();
        throw;
      }
    }
  }
  // A budget that ran out inside our guard, or a stop NLopt itself reported, wins over its code.
  if (run.own_reason != nullptr && !run.error) reason = run.own_reason;
  if (run.error) {
    result.stop_reason = "exception";
    result.iterations = result.log.empty() ? 0 : result.log.size() - 1;
    result.wall_seconds = run.clock.seconds();
    std::rethrow_exception(run.error);
  }
  // An interrupted run keeps whole pseudo-iterations only: its continuation replays the rest.
  if (run.block_count > 0 && std::strcmp(reason, kInterruptedReason) != 0) run.emit_record();
  result.iterations = result.log.empty() ? 0 : result.log.size() - 1;
  result.stop_reason = reason;
  if (result.best_value <= stop.target_value) result.stop_reason = "target";
  result.wall_seconds = run.clock.seconds();
  return result;
}

}  // namespace armtune
