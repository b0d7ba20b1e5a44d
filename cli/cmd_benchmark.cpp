// armtune benchmark: every law tuned K times at one budget and optimiser, each run's best θ
// re-simulated on the training scenario and on held-out validation scenarios, with rank tests
// against RBF-IITSMC (issue 11; method.md §8.7; docs/law-benchmark.md). Runs through the study
// machinery (study_common.hpp): a job is one (law, run) of a job list (job_list.hpp), so it resumes
// like a study and spreads over --shard k/N slices or MPI ranks (issue 15).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>

#include "armtune/analysis/benchmark_summary.hpp"
#include "armtune/analysis/study_config.hpp"
#include "armtune/config/format.hpp"
#include "armtune/optimisers/optimizer.hpp"
#include "armtune/toolkit/laws.hpp"
#include "armtune/toolkit/run_record.hpp"
#include "benchmark_scenarios.hpp"
#include "commands.hpp"
#include "flag_values.hpp"
#include "limits.hpp"
#include "load.hpp"
#include "plots.hpp"
#include "study_common.hpp"
#include "study_plots.hpp"

namespace armtune::cli {

namespace {

namespace fs = std::filesystem;

constexpr const char* kReferenceLaw = "rbf-iitsmc";

struct BenchmarkOptions {
  ExperimentArgs x;
  std::string laws, law, optimizer;
  bool laws_given = false, law_given = false;  // given on the command line (even if empty)
  std::size_t runs = 0;
  std::size_t budget = 0;
  long seed_base = -1;
  long threads = 0;
  bool force = false;
  long lanes = -1;
  std::string out = "out/benchmark";
  bool plots = false;
  Distribution dist;
};

// Everything a benchmark runs, validated before any work.
struct BenchmarkPlan {
  BenchmarkConfig b;
  Loaded base;                                                      // the config as given (its own law)
  std::map<std::string, Loaded> per_law;                            // the config with tuning.law = the law
  std::map<std::string, std::vector<BenchmarkScenario>> scenarios;  // per law: training, validation...
  std::vector<std::string> scenario_names;
  nlohmann::json settings;
  std::string fingerprint;
};

BenchmarkConfig benchmark_config(const BenchmarkOptions& o, const Loaded& l) {
  if (!l.tuning) throw ConfigError(o.x.config + ": tuning: missing (armtune benchmark needs a [tuning] table)");
  if (!l.benchmark)
    throw ConfigError(o.x.config + ": benchmark: missing (armtune benchmark needs a [benchmark] table: laws, runs)");
  BenchmarkConfig b = *l.benchmark;
  if (o.laws_given && o.law_given) throw ConfigError("--law " + o.law + ": give --law or --laws, not both");
  if (o.laws_given || o.law_given) {
    const std::string text = o.laws_given ? o.laws : o.law;
    b.laws = split_list(text);
    validate_law_list(b.laws, (o.laws_given ? "--laws " : "--law ") + (text.empty() ? "''" : text));
    if (o.law_given && b.laws.size() != 1) throw ConfigError("--law " + text + ": one law (use --laws for several)");
  }
  if (o.runs > 0) b.runs = o.runs;
  if (o.seed_base >= 0) b.seed_base = static_cast<std::uint64_t>(o.seed_base);
  if (!o.optimizer.empty()) b.optimizer = o.optimizer;
  if (b.optimizer.empty()) b.optimizer = l.tuning->optimizer;
  return b;
}

BenchmarkPlan make_plan(const BenchmarkOptions& o) {
  BenchmarkPlan p{{}, load_config(o.x), {}, {}, {}, {}, {}};
  check_threads(p.base.x, o.threads, "--threads");
  p.b = benchmark_config(o, p.base);
  TuningConfig base_tuning = *p.base.tuning;
  override_tuning(base_tuning, p.b.optimizer, o.budget, o.threads);
  override_lanes(base_tuning, o.lanes);
  for (const std::string& law : p.b.laws) {
    ExperimentArgs a = o.x;
    a.law = law;
    p.per_law.emplace(law, load_config(a));
    p.scenarios.emplace(law, load_benchmark_scenarios(o.x, p.b, law));
  }
  p.scenario_names.push_back(kTrainingScenario);
  for (const ValidationScenario& v : p.b.validation) p.scenario_names.push_back(v.name);
  // The law is chosen per job (like the optimiser of a study), so it is not a setting.
  p.settings = run_settings(p.base.x, base_tuning,
                            {{"seed_base", p.b.seed_base},
                             {"optimizer", p.b.optimizer},
                             {"validation", scenarios_settings(p.scenarios.begin()->second, p.b)}});
  if (p.base.ensemble.configured()) p.settings["ensemble"] = ensemble_settings(p.base.ensemble);
  p.settings["config"].erase("controller");
  p.settings["config"]["tuning"].erase("law");
  p.fingerprint = settings_fingerprint(p.settings);
  return p;
}

// The training config for `law` with the values of a run's best_params.toml (`params`, not yet
// on disk: a job writes nothing, so the text goes through a private temporary file).
Loaded load_with_params(ExperimentArgs a, const std::string& law, const JobFile& params) {
  std::string path = (fs::temp_directory_path() / "armtune-params-XXXXXX").string();
  const int fd = mkstemp(path.data());
  if (fd < 0) throw std::runtime_error("cannot create a temporary file for " + params.name + " in " + path);
  close(fd);
  struct Remove {
    std::string p;
    ~Remove() { std::remove(p.c_str()); }
  } remove{path};
  write_file_atomic(path, params.content);
  a.law = law;
  a.params = path;
  return load_config(a);
}

const JobFile& job_file(const std::vector<JobFile>& files, const std::string& name) {
  for (const JobFile& f : files)
    if (f.name == name) return f;
  throw std::logic_error("benchmark: a run produced no " + name);
}

std::string run_dir(const std::string& out, const std::string& law, std::size_t r) {
  return out + "/runs/" + law + "/" + std::to_string(r);
}

// Job k: (law k / runs, run k % runs + 1), built on demand (TuneJobList holds no list).
TuneJob benchmark_job(const BenchmarkOptions& o, const BenchmarkPlan& p, std::size_t k) {
  const std::string& law = p.b.laws[k / p.b.runs];
  const Loaded& l = p.per_law.at(law);
  const std::vector<BenchmarkScenario>* scenarios = &p.scenarios.at(law);
  const std::size_t r = k % p.b.runs + 1;
  TuneJob j;
  j.label = law + " run " + std::to_string(r) + "/" + std::to_string(p.b.runs);
  j.dir = run_dir(o.out, law, r);
  j.x = &l.x;
  j.ensemble = &l.ensemble;  // robust tuning when the config has [tuning.ensemble]
  j.tuning = *l.tuning;
  override_tuning(j.tuning, p.b.optimizer, o.budget, o.threads);
  override_lanes(j.tuning, o.lanes);
  j.seed = study_run_seed(p.b.seed_base, r);
  j.command = "benchmark";
  j.extra = {{"fingerprint", p.fingerprint}, {"law", law}, {"run", r}, {"seed_base", p.b.seed_base}, {"seed", j.seed}};
  j.more = [train = o.x, law, scenarios, r, space = j.tuning.space, seed = j.seed, label = j.label,
            lanes = j.tuning.lanes](const TuneResult&, std::vector<JobFile>& files, nlohmann::json&) {
    // The tuned values as written to best_params.toml, so a resumed benchmark and this one
    // re-simulate the same bits (the file round-trips every double).
    const Loaded tuned = load_with_params(train, law, job_file(files, "best_params.toml"));
    const std::vector<BenchmarkRow> rows =
        resimulate_run(*scenarios, space, tuned.x.selected(), r, seed, "benchmark " + label, lanes);
    files.push_back({"validation.csv", validation_csv(rows)});
  };
  return j;
}

// The runs whose optimum sits on a bound of the space (record.json "on_bound"), for summary.md.
std::string on_bound_notes(const TuneJobList& jobs) {
  std::string s;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    const std::string dir = jobs.dir(k), label = jobs.label(k);
    const FinishedRun f = read_run(dir);
    const nlohmann::json b = f.record.value("on_bound", nlohmann::json::array());
    if (b.empty()) continue;
    s += "- " + label + ":";
    for (const nlohmann::json& e : b) s += " " + e.get<std::string>() + ";";
    s += "\n";
  }
  if (s.empty()) return "No run's optimum sits on a bound of its space (tolerance 0.1 % of the range).";
  return "Runs whose optimum sits on a bound of the space (within 0.1 % of the range; the optimum may lie "
         "beyond it):\n\n" +
         s;
}

void print_summary(const std::vector<BenchmarkSummaryRow>& rows) {
  std::printf("%-16s %-12s %4s %4s %12s %11s %12s %9s %6s\n", "law", "scenario", "runs", "div", "J median", "J IQR",
              "mae median", "p", "A12");
  for (const BenchmarkSummaryRow& r : rows) {
    std::printf("%-16s %-12s %4zu %4zu %12.6g %11.4g %12.4e ", r.law.c_str(), r.scenario.c_str(), r.runs, r.diverged,
                r.J.median, r.J.iqr, r.mae_median);
    if (r.compared)
      std::printf("%9.3g %6.3f\n", r.mwu_p, r.a12);
    else
      std::printf("%9s %6s\n", "-", "-");
  }
}

// The box plots (one per scenario); returns their paths.
std::vector<std::string> write_plots(const BenchmarkOptions& o, const BenchmarkPlan& p,
                                     const std::vector<BenchmarkRow>& rows, std::size_t budget) {
  std::vector<std::string> figs;
  const std::string sub = std::to_string(p.b.runs) + " runs per law, budget " + std::to_string(budget);
  for (const std::string& sc : p.scenario_names) {
    std::vector<StudySeries> series;
    for (const std::string& law : p.b.laws) {
      StudySeries s;
      s.optimizer = law;
      for (const BenchmarkRow& r : rows)
        if (r.law == law && r.scenario == sc) s.best_costs.push_back(r.J);
      series.push_back(std::move(s));
    }
    figs.push_back(plot_study_boxplot(o.out, series, sub, "boxplot_" + sc, "J on scenario " + sc + " per run"));
    std::printf("figure %s\n", figs.back().c_str());
  }
  return figs;
}

int run_benchmark(const BenchmarkOptions& o) {
  Distribution dist = o.dist;
  validate(dist);
  const BenchmarkPlan p = make_plan(o);
  const TuneJobList jobs(
      p.b.laws.size() * p.b.runs, [&](std::size_t k) { return benchmark_job(o, p, k); }, "benchmark");
  const std::size_t budget = benchmark_job(o, p, 0).tuning.stop.max_evaluations;
  char header[512];
  std::snprintf(header, sizeof header,
                "benchmark: %zu laws x %zu runs with %s, budget %zu evaluations each, %zu scenarios, output %s",
                p.b.laws.size(), p.b.runs, p.b.optimizer.c_str(), budget, p.scenario_names.size(), o.out.c_str());
  JobListOutcome done = run_job_list(jobs, {o.out, "benchmark", p.settings, header, o.force}, dist);
  if (done.exit_code) return *done.exit_code;
  Unit& files = done.folder->unit();

  // Read back from the run directories, so a resumed benchmark writes the same bytes.
  std::vector<BenchmarkRow> rows;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    const std::vector<BenchmarkRow> r = read_validation_csv(jobs.dir(k) + "/validation.csv");
    rows.insert(rows.end(), r.begin(), r.end());
  }
  const std::vector<BenchmarkSummaryRow> summary = summarize_benchmark(rows, p.b.laws, p.scenario_names, kReferenceLaw);
  const std::string context =
      "Config `" + o.x.config + "`; laws " + join(p.b.laws) + "; " + std::to_string(p.b.runs) + " runs per law with " +
      p.b.optimizer + ", budget " + std::to_string(budget) +
      " evaluations per run, on the training scenario; each run's best parameters re-simulated on the scenarios " +
      join(p.scenario_names) +
      ". Run r uses seed splitmix64(seed_base XOR splitmix64(r)) with seed_base = " + std::to_string(p.b.seed_base) +
      ", the same for every law. Settings fingerprint " + p.fingerprint + ".";
  files.stage("benchmark.csv", benchmark_csv_header() + benchmark_csv_rows(rows));
  files.stage("summary.csv", benchmark_summary_csv(summary));
  files.stage("summary.md", benchmark_summary_markdown(summary, kReferenceLaw, context, on_bound_notes(jobs)));
  files.commit();
  print_summary(summary);
  std::printf("wrote %s/benchmark.csv, %s/summary.csv, %s/summary.md and runs/<law>/<r>/\n", o.out.c_str(),
              o.out.c_str(), o.out.c_str());
  if (o.plots) files.adopt_figures(write_plots(o, p, rows, budget));
  return 0;
}

}  // namespace

void register_benchmark(Registry& r) {
  auto o = std::make_shared<BenchmarkOptions>();
  CLI::App* sub = r.app->add_subcommand(
      "benchmark",
      "K seeded tuning runs per law at one budget, re-simulated on validation scenarios, with rank tests against "
      "rbf-iitsmc (resumable)");
  sub->add_option("--config", o->x.config, "Config with [tuning] and [benchmark], e.g. configs/benchmark-quick.toml")
      ->required();
  add_list_flag(sub, "--laws", o->laws, law_names(),
                "Comma-separated laws, e.g. itsmc,rbf-iitsmc (default: benchmark.laws)");
  add_choice_flag(sub, "--law", o->law, law_names(), "One law only (the same as --laws with one name)");
  add_choice_flag(sub, "--optimizer", o->optimizer, optimizer_names(),
                  "Optimiser of every run (default: benchmark.optimizer, else tuning's)");
  add_run_set_flags(sub, o->runs, o->budget, o->seed_base, o->threads, "Runs per law K (default: benchmark.runs)",
                    "benchmark");
  add_lanes_option(sub, o->lanes);
  add_plant_option(sub, o->x.plant);
  sub->add_option("--out", o->out, "Output directory (re-running resumes it)")->capture_default_str();
  sub->add_flag("--plots", o->plots, "Write boxplot_<scenario>.png: J per run and law, one figure per scenario");
  add_force_option(sub, o->force);
  add_plot_format_option(sub);
  add_set_option(sub, o->x.sets);
  add_distribution_options(sub, o->dist);
  r.add(sub, [o, sub] {
    o->laws_given = sub->count("--laws") > 0;
    o->law_given = sub->count("--law") > 0;
    return run_benchmark(*o);
  });
}

}  // namespace armtune::cli
