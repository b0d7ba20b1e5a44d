// armtune compare: ITSMC, ST-ITSMC, hand-set RBF-IITSMC (and the tuned RBF-IITSMC when --params
// is given) on the same scenario; the paper's Table 3 and chattering amplitudes (issue 3).
#include <chrono>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <sstream>

#include "armtune/toolkit/experiment.hpp"
#include "armtune/toolkit/parallel.hpp"
#include "armtune/toolkit/run_record.hpp"
#include "commands.hpp"
#include "flag_values.hpp"
#include "limits.hpp"
#include "load.hpp"
#include "output_folder.hpp"
#include "plots.hpp"
#include "progress.hpp"
#include "study_common.hpp"

namespace armtune::cli {

namespace {

struct CompareOptions {
  ExperimentArgs x;
  std::string out = "out/compare";
  bool plots = false;
  bool force = false;
  int threads = 0;
};

struct Scheme {
  std::string name;  // itsmc | st-itsmc | rbf-iitsmc | tuned
  std::string law;
  std::string params;
};

struct SchemeResult {
  Scheme scheme;
  Experiment x;
  RunResult r;
  double wall = 0.0;
};

std::string table(const std::vector<SchemeResult>& res, int n, bool markdown, bool chatter) {
  std::ostringstream os;
  char buf[64];
  if (markdown) {
    os << "| scheme |";
    for (int i = 0; i < n; ++i) os << " J" << i + 1 << " |";
    os << "\n|---|";
    for (int i = 0; i < n; ++i) os << "---|";
    os << "\n";
  } else {
    std::snprintf(buf, sizeof(buf), "%-12s", "scheme");
    os << buf;
    for (int i = 0; i < n; ++i) {
      std::snprintf(buf, sizeof(buf), " %11s", ("J" + std::to_string(i + 1)).c_str());
      os << buf;
    }
    os << "\n";
  }
  for (const auto& s : res) {
    if (markdown)
      os << "| " << s.scheme.name << " |";
    else {
      std::snprintf(buf, sizeof(buf), "%-12s", s.scheme.name.c_str());
      os << buf;
    }
    for (int i = 0; i < n; ++i) {
      const double v = i < static_cast<int>(s.r.metrics.size())
                           ? (chatter ? s.r.metrics[i].chatter_pp : s.r.metrics[i].mae_ss)
                           : 0.0;
      std::snprintf(buf, sizeof(buf), markdown ? " %.3e |" : " %11.3e", v);
      os << buf;
    }
    if (s.r.status != RunStatus::ok)
      os << (markdown ? " " : "  ") << "(" << run_status_to_string(s.r.status) << ": " << s.r.reason << ")";
    os << "\n";
  }
  return os.str();
}

int run_compare(const CompareOptions& o) {
  std::vector<Scheme> schemes;
  for (Law law : {Law::itsmc, Law::st_itsmc, Law::rbf_iitsmc})
    schemes.push_back({law_to_string(law), law_to_string(law), ""});
  if (!o.x.params.empty()) schemes.push_back({"tuned", law_to_string(Law::rbf_iitsmc), o.x.params});
  // Load (and validate) every scheme's experiment before anything runs or is written.
  std::vector<SchemeResult> res;
  for (const Scheme& s : schemes) {
    ExperimentArgs a = o.x;
    a.controller = s.law;
    a.params = s.params;
    res.push_back({s, load_config(a).x, {}, 0.0});
  }
  const int n = res.front().x.nominal.dof();
  check_threads(res.front().x, o.threads, "--threads");
  const std::size_t threads = resolve_threads(static_cast<std::size_t>(o.threads), res.size());
  check_recorded_runs(res.front().x, res.size());  // every scheme's trace is kept until the end
  nlohmann::json settings = nlohmann::json::array();
  for (const SchemeResult& s : res)
    settings.push_back({{"config", nlohmann::json::parse(s.x.doc->to_json())},
                        {"plant", plant_kind_to_string(s.x.plant.kind)},
                        {"parameters", params_json(s.x.selected(), n)}});
  OutputFolder folder =
      OutputFolder::open(o.out, {"compare", settings_fingerprint(settings)}, FolderAccess::exclusive, o.force);
  Unit& files = folder.unit();
  ParallelRunner runner(threads);
  Progress all("compare " + std::to_string(res.size()) + " schemes on the " +
               std::string(plant_kind_to_string(res.front().x.plant.kind)) + " plant");
  std::size_t finished = 0;
  std::mutex mutex;
  runner.run(res.size(), [&](std::size_t i, std::size_t) {
    SchemeResult& s = res[i];
    ClosedLoop loop = s.x.make_loop();
    RunOptions ro;
    ro.record = true;
    ro.decimation = s.x.decimation;
    const auto t0 = std::chrono::steady_clock::now();
    s.r = loop.run(s.x.selected(), ro);
    s.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::lock_guard<std::mutex> lock(mutex);
    all.update(static_cast<double>(++finished) / static_cast<double>(res.size()));
  });
  all.done();

  std::string csv = "scheme,joint,mae_ss,chatter_pp,recovery_time\n";
  for (const auto& s : res) {
    nlohmann::json rec = record_head("compare", s.x);
    rec["scheme"] = s.scheme.name;
    rec["params_file"] = s.scheme.params;
    rec.update(result_json(s.r));
    rec["wall_seconds"] = s.wall;
    files.stage(s.scheme.name + "/timeseries.csv", timeseries_csv(s.r.trace));
    files.stage(s.scheme.name + "/record.json", rec.dump(2) + "\n");
    for (std::size_t i = 0; i < s.r.metrics.size(); ++i) {
      char buf[160];
      std::snprintf(buf, sizeof(buf), "%s,%zu,%.9g,%.9g,%.9g\n", s.scheme.name.c_str(), i + 1, s.r.metrics[i].mae_ss,
                    s.r.metrics[i].chatter_pp, s.r.metrics[i].recovery_time);
      csv += buf;
    }
  }
  files.stage("compare.csv", csv);
  const std::string md = "## Steady-state MAE per joint, rad (paper Table 3)\n\n" + table(res, n, true, false) +
                         "\n## Chattering amplitude (peak-to-peak), N m\n\n" + table(res, n, true, true);
  files.stage("compare.md", md);
  files.commit();

  std::printf("Steady-state MAE per joint, rad (paper Table 3), %s plant\n%s\n",
              plant_kind_to_string(res.front().x.plant.kind), table(res, n, false, false).c_str());
  std::printf("Chattering amplitude (peak-to-peak of tau minus its moving average), N m\n%s\n",
              table(res, n, false, true).c_str());
  std::printf("Markdown:\n\n%s\n", md.c_str());
  std::printf("wrote %s/compare.csv, %s/compare.md and %s/<scheme>/{record.json,timeseries.csv}\n", o.out.c_str(),
              o.out.c_str(), o.out.c_str());
  if (o.plots) {
    std::vector<SchemeRun> runs;
    for (const auto& s : res) runs.push_back({s.scheme.name, o.out + "/" + s.scheme.name});
    const auto impacts = res.front().x.scenario.impact_times();
    const double zoom = impacts.empty() ? 0.5 * res.front().x.scenario.horizon : impacts.front();
    std::vector<std::string> figs = plot_runs(o.out, runs, n, res.front().x.scenario.horizon, zoom);
    figs.push_back(plot_mae_bars(o.out));
    files.adopt_figures(figs);
    for (const auto& f : figs) std::printf("figure %s\n", f.c_str());
  }
  for (const auto& s : res)
    if (s.r.status != RunStatus::ok) return 1;
  return 0;
}

}  // namespace

void register_compare(Registry& r) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* sub = r.app->add_subcommand(
      "compare", "Run ITSMC, ST-ITSMC, RBF-IITSMC (and the tuned RBF-IITSMC with --params) on one scenario");
  sub->add_option("--config", o->x.config, "Experiment config (TOML)")->required();
  add_plant_option(sub, o->x.plant);
  sub->add_option("--params", o->x.params, "Tuned RBF-IITSMC parameters (best_params.toml of `armtune tune`)");
  sub->add_option("--out", o->out, "Output directory")->capture_default_str();
  add_integer_flag(sub, "--threads", o->threads, 0, static_cast<long>(kMaxThreads),
                   "Schemes run in parallel (default 0: every core)");
  add_force_option(sub, o->force);
  sub->add_flag("--plots", o->plots, "Write PNG figures: tracking, errors, torques, MAE bars (paper Figs. 5-8)");
  add_plot_format_option(sub);
  add_set_option(sub, o->x.sets);
  r.add(sub, [o] { return run_compare(*o); });
}

}  // namespace armtune::cli
