#include "tune_session.hpp"

#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "armtune/config/error.hpp"
#include "armtune/toolkit/run_record.hpp"

namespace armtune::cli {

namespace fs = std::filesystem;

namespace {

bool is_swarm(const std::string& optimizer) { return optimizer == "aspso" || optimizer == "pso"; }

// dir quoted for a POSIX shell when it holds anything but the usual path characters.
std::string shell_word(const std::string& s) {
  if (!s.empty() &&
      s.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./-+=:") == std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

TuneSession::TuneSession(std::string dir, TuneInvocation inv, std::string fingerprint, const TuningConfig& t,
                         const TuneCheckpoint* resume, bool handlers)
    : dir_(std::move(dir)),
      inv_(std::move(inv)),
      fingerprint_(std::move(fingerprint)),
      optimizer_(t.optimizer),
      dimension_(t.space.dimension()),
      budget_(t.stop.max_evaluations),
      every_(t.checkpoint_every),
      resume_(resume),
      handlers_(handlers),
      faults_(FaultHooks::from_environment()) {
  if (resume_ && resume_->fingerprint != fingerprint_)
    throw ConfigError(checkpoint_state_path(dir_) + ": fingerprint " + resume_->fingerprint + ", but " + inv_.x.config +
                      " with the run's options now gives " + fingerprint_ +
                      ": the config (or a file it reads) changed since the run, which cannot be continued exactly");
}

TuneSession::~TuneSession() {
  if (trace_) std::fclose(trace_);
}

TuneHooks TuneSession::hooks(const Ensemble* ensemble) {
  TuneHooks h;
  h.ensemble = ensemble;
  h.observer = [this](const IterationRecord& r) { on_record(r); };
  control_.stop_requested = [] { return InterruptGuard::signal() != 0; };
  if (is_swarm(optimizer_)) {
    control_.checkpoint = [this](const SwarmCheckpoint& s, const std::vector<IterationRecord>& log,
                                 const char* reason) { on_swarm_boundary(s, log, reason); };
    if (resume_) {
      control_.resume = &resume_->state;
      control_.resume_log = resume_->log;
    }
  } else {
    control_.evaluated = [this](const double* x, std::size_t d, double J) { on_evaluation(x, d, J); };
    if (resume_) control_.replay = &resume_->trace;
  }
  h.control = &control_;
  before_ = resume_ ? resume_->counters : CostCounters{};
  h.counters_before = before_;
  h.cost_ready = [this](const TuningCost& cost) { start(cost); };
  if (handlers_) guard_ = std::make_unique<InterruptGuard>();
  return h;
}

// Before the first evaluation, after every check: from here on the folder is written.
void TuneSession::start(const TuningCost& cost) {
  cost_ = &cost;
  kernel_ = cost.simd_target() == "scalar" ? "scalar" : "lanes";
  if (resume_ && resume_->kernel != kernel_)
    throw KernelMismatch("--resume " + dir_ + ": the run evaluated on the " + resume_->kernel +
                         " path and this one would take the " + kernel_ +
                         " path (docs/lanes.md), whose J differ in the last bits; keep --lanes 1 (scalar) or any other "
                         "count (lanes) as the run had it");
  fs::create_directories(dir_);
  if (!resume_) fs::remove_all(checkpoint_dir(dir_));  // a fresh run starts over
  fs::create_directories(checkpoint_dir(dir_));
  // a state.json.tmp.<pid> of a run killed while writing it (state.json itself is intact)
  for (const fs::directory_entry& e : fs::directory_iterator(checkpoint_dir(dir_)))
    if (e.path().filename().string().rfind("state.json.tmp.", 0) == 0) fs::remove(e.path());
  live_ = std::make_unique<ProgressLog>(dir_ + "/progress.jsonl");
  if (resume_ && resume_->swarm)
    for (const IterationRecord& r : resume_->log) live_->write(r);
  if (is_swarm(optimizer_)) return;
  // NLopt: the trace is the checkpoint; state.json says whose it is.
  const std::string trace = checkpoint_trace_path(dir_);
  if (resume_) fs::resize_file(trace, resume_->trace_bytes);  // drop a line cut by a kill -9
  trace_ = std::fopen(trace.c_str(), resume_ ? "a" : "w");
  if (!trace_) throw std::runtime_error("cannot write " + trace);
  if (!resume_) {
    const std::string h = trace_header(dimension_);
    std::fwrite(h.data(), 1, h.size(), trace_);
  }
  nlopt_evaluations_ = resume_ ? resume_->trace.size() : 0;
  write_file_atomic(checkpoint_state_path(dir_), state_json(nullptr, nullptr));
}

std::string TuneSession::state_json(const SwarmCheckpoint* s, const std::vector<IterationRecord>* log) const {
  return checkpoint_json(inv_, fingerprint_, optimizer_, kernel_, dimension_, before_ + cost_counters(*cost_), s, log);
}

void TuneSession::on_record(const IterationRecord& r) {
  live_->write(r);
  faults_.maybe_kill(r.evaluations);
  if (is_swarm(optimizer_)) faults_.maybe_interrupt(r.evaluations);
}

void TuneSession::on_swarm_boundary(const SwarmCheckpoint& s, const std::vector<IterationRecord>& log,
                                    const char* reason) {
  const bool interrupted = reason != nullptr && std::strcmp(reason, kInterruptedReason) == 0;
  if (reason != nullptr && !interrupted) return;  // the run is complete: its results follow
  if (!interrupted && (every_ == 0 || s.iteration % every_ != 0)) return;
  // A few kB (the swarm and its log) renamed into place: no sync, so it costs well under a
  // millisecond beside an iteration's N closed-loop runs.
  write_file_atomic(checkpoint_state_path(dir_), state_json(&s, &log));
}

void TuneSession::on_evaluation(const double* x, std::size_t d, double J) {
  ++nlopt_evaluations_;
  const std::string line = trace_line(x, d, J, before_ + cost_counters(*cost_));
  // flushed to the kernel (survives kill -9), not synced (would cost a disk round trip each)
  if (std::fwrite(line.data(), 1, line.size(), trace_) != line.size() || std::fflush(trace_) != 0)
    throw std::runtime_error("cannot write " + checkpoint_trace_path(dir_));
  faults_.maybe_interrupt(nlopt_evaluations_);
}

bool TuneSession::interrupted(const TuneResult& r) { return r.opt.stop_reason == kInterruptedReason; }

std::string TuneSession::resume_command() const { return "armtune tune --resume " + shell_word(dir_); }

void TuneSession::annotate(nlohmann::json& record, const TuneResult& r) const {
  record["status"] = interrupted(r) ? "interrupted" : "complete";
  if (!interrupted(r)) return;
  record["interrupted"] = {{"signal", signal_name(InterruptGuard::signal())},
                           {"iterations_done", r.opt.log.size()},  // records, iteration 0 included
                           {"evaluations_done", r.opt.evaluations},
                           {"resume", resume_command()}};
}

int TuneSession::finish(const TuneResult& r) {
  if (trace_) std::fclose(trace_);
  trace_ = nullptr;
  if (!interrupted(r)) {
    fs::remove_all(checkpoint_dir(dir_));
    return 0;
  }
  const int sig = InterruptGuard::signal();
  if (!handlers_) return 128 + sig;  // the job list reports it
  const std::string done =
      r.opt.log.empty() ? "no iteration done yet" : "iteration " + std::to_string(r.opt.log.back().iteration) + " done";
  std::fprintf(stderr,
               "armtune: interrupted by %s after %zu of %zu evaluations (%s); best so far, log and checkpoint in %s; "
               "resume with: %s\n",
               signal_name(sig), r.opt.evaluations, budget_, done.c_str(), dir_.c_str(), resume_command().c_str());
  return 128 + sig;
}

}  // namespace armtune::cli
