// armtune evaluate: J and the per-joint metric summary at every point of a CSV (issue 13) — for
// designs of experiments and for checking points found elsewhere. J goes through the same kernel
// as `armtune tune` (SIMD lanes unless --lanes 1, docs/lanes.md), so a tuned θ gets the bits the
// tuner saw; the status, the metrics and J come from one run of each row on that kernel, in lanes
// with every lane streaming its metrics (an ensemble's J aggregates every member's run, the status
// and metrics are the first member's).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "armtune/config/format.hpp"
#include "armtune/toolkit/lanes/lane_batch.hpp"
#include "armtune/toolkit/parallel.hpp"
#include "armtune/toolkit/run_record.hpp"
#include "armtune/toolkit/tuning_cost.hpp"
#include "commands.hpp"
#include "flag_values.hpp"
#include "limits.hpp"
#include "load.hpp"
#include "output_folder.hpp"
#include "study_common.hpp"

namespace armtune::cli {

namespace {

struct EvaluateOptions {
  ExperimentArgs x;
  std::string points, out;
  bool normalised = false, force = false;
  long lanes = -1, threads = 0;
};

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    const auto a = cell.find_first_not_of(" \t\r"), b = cell.find_last_not_of(" \t\r");
    cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

// The rows of `file` as normalised points (row-major). A header of the space's tuned-coordinate
// names (as in best_params.toml's record) is required for physical values and optional with
// --normalised; its columns may come in any order but must name every coordinate once.
std::vector<double> read_points(const std::string& file, const ParameterSpace& space, bool normalised) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw ConfigError("--points " + file + ": is a folder, not a CSV file");
  std::ifstream in(file);
  if (!in) throw ConfigError("--points " + file + ": cannot be read");
  const std::vector<std::string> labels = space.labels();
  const std::size_t D = labels.size();
  const std::vector<const ParameterDef*> defs = space.tuned();
  std::vector<std::size_t> column_of(D);  // CSV column of coordinate d
  for (std::size_t d = 0; d < D; ++d) column_of[d] = d;
  std::vector<double> points;
  std::string line;
  long row = 0;  // 1-based data row
  bool first = true;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> cells = split_csv_line(line);
    const bool header = first && !cells.empty() && !cells[0].empty() &&
                        (std::isalpha(static_cast<unsigned char>(cells[0][0])) || cells[0][0] == '_');
    const std::string where = file + ": " + (header ? std::string("header") : "row " + std::to_string(row + 1));
    if (cells.size() != D)
      throw ConfigError(where + ": " + std::to_string(cells.size()) + " columns: must be " + std::to_string(D) + " (" +
                        join(labels, ",") + ")");
    if (header) {
      first = false;
      std::vector<bool> seen(D, false);
      for (std::size_t c = 0; c < D; ++c) {
        const auto it = std::find(labels.begin(), labels.end(), cells[c]);
        if (it == labels.end() || seen[static_cast<std::size_t>(it - labels.begin())])
          throw ConfigError(where + ", column " + std::to_string(c + 1) + ": \"" + cells[c] +
                            "\": must be one of the tuned coordinates " + join(labels, ",") + ", each once");
        seen[static_cast<std::size_t>(it - labels.begin())] = true;
        column_of[static_cast<std::size_t>(it - labels.begin())] = c;
      }
      continue;
    }
    if (first && !normalised)
      throw ConfigError(file + ": row 1: a header of the tuned coordinates (" + join(labels, ",") +
                        ") must come first (or pass --normalised)");
    first = false;
    ++row;
    std::vector<double> phys(D);
    for (std::size_t d = 0; d < D; ++d) {
      const std::size_t c = column_of[d];
      const std::string col = ", column " + std::to_string(c + 1) + " (" + labels[d] + ")";
      double v = 0.0;
      std::size_t used = 0;
      try {
        v = std::stod(cells[c], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != cells[c].size() || !std::isfinite(v))
        throw ConfigError(where + col + " = \"" + cells[c] + "\": must be a finite number");
      const double lo = normalised ? 0.0 : defs[d]->lower, hi = normalised ? 1.0 : defs[d]->upper;
      if (!(v >= lo && v <= hi))
        throw ConfigError(where + col + " = " + format_number(v) + ": must be in [" + format_number(lo) + ", " +
                          format_number(hi) + "]");
      phys[d] = v;
    }
    const std::vector<double> x = normalised ? phys : space.to_normalised(phys);
    points.insert(points.end(), x.begin(), x.end());
  }
  if (points.empty()) throw ConfigError(file + ": no rows (a header and one row per point)");
  return points;
}

// row,J,status, the per-joint metrics of member 0, then with an ensemble J_<member> per member.
std::string evaluations_csv(const std::vector<std::vector<RunResult>>& members, const std::vector<double>& J,
                            const std::vector<std::string>& member_names, int n) {
  std::string s = "row,J,status";
  for (int j = 1; j <= n; ++j)
    for (const char* m : {"max_abs_e", "mae_ss", "chatter_pp", "max_abs_tau"})
      s += "," + std::string(m) + std::to_string(j);
  for (const std::string& name : member_names) s += ",J_" + name;
  s += "\n";
  const std::vector<RunResult>& runs = members.front();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    s += std::to_string(i + 1) + "," + format_exact(J[i]) + "," + run_status_to_string(runs[i].status);
    for (const JointMetrics& m : runs[i].metrics)
      for (double v : {m.max_abs_e, m.mae_ss, m.chatter_pp, m.max_abs_tau}) s += "," + format_g(v, 10);
    if (!member_names.empty())
      for (const std::vector<RunResult>& member : members) s += "," + format_exact(member[i].J);
    s += "\n";
  }
  return s;
}

// Member k's run of every point on the tuner's kernel: in lanes (TuningCost::member_batch), each
// thread's batch takes rows w, w + T, … and a lane that ends takes the thread's next row; else
// the scalar path. Member 0 keeps its metrics (every lane streams them, LaneOptions::metrics).
std::vector<RunResult> member_runs(const TuningCost& cost, std::size_t member, const Experiment& m,
                                   const std::vector<double>& points, std::size_t threads) {
  const std::size_t D = cost.dimension(), count = points.size() / D;
  std::vector<RunResult> runs(count);
  const bool metrics = member == 0;
  if (cost.member_in_lanes(member)) {
    ParallelRunner(threads).run(threads, [&](std::size_t w, std::size_t) {
      const std::unique_ptr<lanes::LaneBatch> batch = cost.member_batch(member, metrics);
      std::vector<ControllerSpec> specs;
      for (std::size_t i = w; i < count; i += threads) specs.push_back(cost.spec_at(points.data() + i * D));
      std::vector<RunResult> mine = lanes::run_all(*batch, specs);
      for (std::size_t k = 0; k < mine.size(); ++k) runs[w + k * threads] = std::move(mine[k]);
    });
    return runs;
  }
  ParallelRunner(threads).run(count, [&](std::size_t i, std::size_t w) {
    RunOptions ro;
    ro.record = metrics;
    ro.decimation = m.decimation;
    runs[i] = cost.run_recorded(member, w, cost.spec_at(points.data() + i * D), ro);
    runs[i].trace = Trace{};
  });
  return runs;
}

int run_evaluate(const EvaluateOptions& o) {
  Loaded l = load_config(o.x);
  check_threads(l.x, o.threads, "--threads");
  if (!l.tuning)
    throw ConfigError(o.x.config + ": tuning: missing (armtune evaluate reads the tuned coordinates from it)");
  TuningConfig t = *l.tuning;
  override_tuning(t, "", 0, o.threads);
  override_lanes(t, o.lanes);
  const std::size_t D = t.space.dimension();
  const std::vector<double> points = read_points(o.points, t.space, o.normalised);
  const std::size_t count = points.size() / D;
  const std::size_t threads = resolve_threads(t.threads, count);
  check_recorded_runs(l.x, threads);  // each thread records a row's run (its metrics)
  std::optional<OutputFolder> folder;
  if (!o.out.empty()) {
    nlohmann::json extra = {{"normalised", o.normalised}};
    if (l.ensemble.configured()) extra["ensemble"] = ensemble_settings(l.ensemble);
    const nlohmann::json settings = {{"run", run_settings(l.x, t, extra)},
                                     {"points", std::vector<double>(points.begin(), points.end())}};
    folder.emplace(
        OutputFolder::open(o.out, {"evaluate", settings_fingerprint(settings)}, FolderAccess::exclusive, o.force));
  }
  // The tuner's cost: with [tuning.ensemble], J aggregates its members (method.md §6.6).
  TuningCost cost(l.x, l.ensemble.experiments(l.x), l.ensemble.aggregate, t.space, threads);
  cost.use_lanes(t.lanes);
  // Each row's run of every member on the tuner's kernel: member 0's status, metrics and J come
  // from one run, and the aggregate of the members' J is the bits a tuning run computed for the
  // row (TuningCost::evaluate_members, method.md §6.6).
  std::vector<std::vector<RunResult>> members;
  for (std::size_t k = 0; k < cost.members(); ++k)
    members.push_back(member_runs(cost, k, l.ensemble.member(k, l.x), points, threads));
  std::vector<double> J(count);
  for (std::size_t i = 0; i < count; ++i) {
    std::vector<double> costs;
    for (const std::vector<RunResult>& m : members) costs.push_back(m[i].J);
    J[i] = aggregate_costs(costs, cost.aggregate());
  }
  const std::vector<std::string> names = l.ensemble.configured() ? l.ensemble.names : std::vector<std::string>{};
  const std::string csv = evaluations_csv(members, J, names, l.x.nominal.dof());
  if (o.out.empty()) {
    std::fputs(csv.c_str(), stdout);
  } else {
    folder->unit().stage("evaluations.csv", csv);
    folder->unit().commit({}, "evaluations.csv");
    std::fprintf(stderr, "evaluate: %zu points (%s × %d lanes, %zu threads); wrote %s/evaluations.csv\n", count,
                 cost.simd_target().c_str(), cost.lanes(), threads, o.out.c_str());
  }
  return 0;
}

}  // namespace

void register_evaluate(Registry& r) {
  auto o = std::make_shared<EvaluateOptions>();
  CLI::App* sub = r.app->add_subcommand("evaluate", "J and per-joint metrics at every point of a CSV");
  sub->add_option("--config", o->x.config, "Experiment config with a [tuning] table (the tuned coordinates)")
      ->required();
  sub->add_option("--points", o->points,
                  "CSV: a header of tuned-coordinate names (as in best_params.toml's record) and physical "
                  "values, or with --normalised numbers in [0,1] (header optional)")
      ->required();
  sub->add_flag("--normalised", o->normalised, "Rows are normalised coordinates in [0,1]");
  add_lanes_option(sub, o->lanes);
  add_integer_flag(sub, "--threads", o->threads, 0, static_cast<long>(kMaxThreads),
                   "Evaluation threads (default: tuning.threads; 0 = every core)");
  sub->add_option("--out", o->out, "Output directory for evaluations.csv (default: CSV on stdout)");
  add_force_option(sub, o->force);
  add_plant_option(sub, o->x.plant);
  add_set_option(sub, o->x.sets);
  r.add(sub, [o] { return run_evaluate(*o); });
}

}  // namespace armtune::cli
