#include "study_common.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include "armtune/toolkit/run_record.hpp"
#include "field_json.hpp"
#include "tune_checkpoint.hpp"
#include "tune_session.hpp"

namespace armtune::cli {

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

nlohmann::json read_json(const std::string& path) {
  try {
    return nlohmann::json::parse(read_text(path));
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(path + ": not a valid JSON file (" + e.what() + "); remove it to recompute");
  }
}

double number_or_nan(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : kMissing; }

}  // namespace

std::string optimizer_dir_name(const std::string& optimizer) {
  std::string s = optimizer;
  for (char& c : s)
    if (c == ':') c = '_';
  return s;
}

nlohmann::json run_settings(const Experiment& x, const TuningConfig& t, const nlohmann::json& extra) {
  nlohmann::json config = nlohmann::json::parse(x.doc->to_json());
  for (const char* k : {"base", "study", "sweep_weights", "sweep_boundary", "benchmark"}) config.erase(k);
  if (config.contains("tuning")) {
    config["tuning"].erase("threads");
    config["tuning"].erase("optimizer");
    config["tuning"].erase("checkpoint_every");  // when tune saves its state, not what it finds
  }
  nlohmann::json s;
  s["config"] = config;
  s["plant"] = std::string(plant_kind_to_string(x.plant.kind));
  s["max_evaluations"] = t.stop.max_evaluations;
  s["max_iterations"] = fields_json(stop_fields(), t.stop)["max_iterations"];  // null: no cap
  for (auto it = extra.begin(); it != extra.end(); ++it) s[it.key()] = it.value();
  return s;
}

std::string settings_fingerprint(const nlohmann::json& settings) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a 64 offset basis
  for (unsigned char c : settings.dump()) {
    h ^= c;
    h *= 0x100000001b3ULL;  // FNV prime
  }
  char buf[20];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

bool run_finished(const std::string& dir) { return Unit::committed(dir, "record.json"); }

std::string TuneJobList::start_note(std::size_t k) const { return ", seed " + std::to_string(make_(k).seed); }

bool TuneJobList::finished(std::size_t k) const {
  const TuneJob j = make_(k);
  if (!run_finished(j.dir)) return false;
  const nlohmann::json rec = read_json(j.dir + "/record.json");
  const std::string fp = rec.contains("study") ? rec["study"].value("fingerprint", std::string()) : "";
  if (fp != j.extra.value("fingerprint", std::string()))
    throw ConfigError(j.dir + "/record.json: a run of another " + what_ + " (fingerprint " + fp +
                      "); remove it or use another --out");
  return true;
}

namespace {

// The checkpoint a run of a job list left in its folder (killed, signalled, its MPI worker lost)
// when it continues this job exactly: this build's, for `fingerprint`. None, an unreadable one,
// another build's or another job's: the run starts afresh (TuneSession drops the old files).
std::optional<TuneCheckpoint> job_checkpoint(const std::string& dir, const std::string& fingerprint) {
  if (!std::filesystem::exists(checkpoint_state_path(dir))) return std::nullopt;
  try {
    TuneCheckpoint c = read_tune_checkpoint(dir);
    if (c.fingerprint == fingerprint) return c;
  } catch (const ConfigError&) {
  }
  return std::nullopt;
}

}  // namespace

// A job's run checkpoints as `tune` does (docs/cli.md): a swarm every tuning.checkpoint_every
// iterations, NLopt every evaluation, into <dir>/checkpoint, so a run cut by a kill, a signal or
// a lost node continues where it was when the job is run again, with the same bits.
JobResult TuneJobList::run(std::size_t k) const {
  const TuneJob j = make_(k);
  const std::string fingerprint = settings_fingerprint(
      {{"job", j.extra.value("fingerprint", std::string())}, {"optimizer", j.tuning.optimizer}, {"seed", j.seed}});
  TuneInvocation inv;  // stored in the checkpoint; a job list's runs are continued by re-running the list
  inv.cwd = std::filesystem::current_path().string();
  inv.x.config = std::filesystem::absolute(j.x->config_path).string();
  inv.optimizer = j.tuning.optimizer;
  inv.seed = static_cast<long>(j.seed);
  std::optional<TuneCheckpoint> resume = job_checkpoint(j.dir, fingerprint);
  const auto run_once = [&](const TuneCheckpoint* from) {
    if (from)
      std::fprintf(stderr, "%s: %s: continuing from %s (%ld evaluations done)\n", what_.c_str(), j.label.c_str(),
                   checkpoint_dir(j.dir).c_str(), from->counters.evaluations);
    TuneSession session(j.dir, inv, fingerprint, j.tuning, from, /*handlers=*/false);
    TuneResult r = tune(*j.x, j.tuning, j.seed, /*progress=*/true, what_ + " " + j.label, session.hooks(j.ensemble));
    const int code = session.finish(r);  // a complete run: its checkpoint goes (the commit follows)
    // stopped by a signal at an iteration (NLopt: an evaluation) whose state the checkpoint holds
    if (TuneSession::interrupted(r))
      throw JobInterrupted(code - 128, "during " + j.label + " after " + std::to_string(r.opt.evaluations) + " of " +
                                           std::to_string(j.tuning.stop.max_evaluations) +
                                           " evaluations (checkpoint in " + checkpoint_dir(j.dir) + ")");
    return r;
  };
  TuneResult r;
  try {
    r = run_once(resume ? &*resume : nullptr);
  } catch (const KernelMismatch&) {
    // Refused before its first evaluation: the checkpoint was made on the other kernel, whose J
    // differ in the last bits. Start the run afresh.
    std::fprintf(stderr, "%s: %s: its checkpoint was made on the other kernel (--lanes 1 or not), starting it afresh\n",
                 what_.c_str(), j.label.c_str());
    r = run_once(nullptr);
  }
  JobResult out;
  out.files.push_back({"convergence.csv", convergence_csv(r.opt.log)});
  out.files.push_back({"best_params.toml", best_params_toml(*j.x, j.tuning, r, j.seed)});
  nlohmann::json rec = tune_record(*j.x, j.tuning, r, j.seed);
  rec["command"] = j.command;
  rec["study"] = j.extra;
  if (j.more) j.more(r, out.files, rec);
  out.files.push_back({"record.json", rec.dump(2) + "\n"});  // last: marks the run finished
  char buf[64];
  std::snprintf(buf, sizeof buf, "best J %.6g in %.1f s", r.opt.best_value, r.opt.wall_seconds);
  out.summary = buf;
  return out;
}

FinishedRun read_run(const std::string& dir) {
  FinishedRun f;
  f.record = read_json(dir + "/record.json");
  const nlohmann::json& rec = f.record;
  f.best_cost = number_or_nan(rec.value("best_J", nlohmann::json()));
  f.evaluations = number_or_nan(rec.value("evaluations", nlohmann::json()));
  f.wall_seconds = number_or_nan(rec.value("wall_seconds", nlohmann::json()));
  const nlohmann::json::json_pointer per("/best_run/metrics/per_joint");
  if (rec.contains(per)) {
    for (const nlohmann::json& m : rec.at(per)) {
      f.mae_ss.push_back(number_or_nan(m.value("mae_ss", nlohmann::json())));
      f.chatter_pp.push_back(number_or_nan(m.value("chatter_pp", nlohmann::json())));
    }
  }
  if (!std::isfinite(f.best_cost)) throw ConfigError(dir + "/record.json: best_J is missing or not finite");
  return f;
}

std::pair<StepCurve, StepCurve> read_convergence_curves(const std::string& dir) {
  std::istringstream in(read_text(dir + "/convergence.csv"));
  std::string line;
  std::getline(in, line);  // header: iteration,evaluations,best,...
  StepCurve by_iter, by_eval;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream ls(line);
    std::string a, b, c;
    std::getline(ls, a, ',');
    std::getline(ls, b, ',');
    std::getline(ls, c, ',');
    const double it = std::stod(a), ev = std::stod(b), best = std::stod(c);
    if (by_iter.x.empty() || it > by_iter.x.back()) {
      by_iter.x.push_back(it);
      by_iter.y.push_back(best);
    }
    if (!by_eval.x.empty() && ev <= by_eval.x.back()) {
      by_eval.y.back() = std::min(by_eval.y.back(), best);  // no new evaluations: keep one point
    } else {
      by_eval.x.push_back(ev);
      by_eval.y.push_back(best);
    }
  }
  if (by_iter.x.empty()) throw ConfigError(dir + "/convergence.csv: no records");
  return {by_iter, by_eval};
}

}  // namespace armtune::cli
