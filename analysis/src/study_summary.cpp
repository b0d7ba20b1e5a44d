// Tables of the optimiser study and the cost-weight sweep (method.md §8.4–§8.6). See study_summary.hpp.
#include "armtune/analysis/study_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <tuple>

namespace armtune {

std::string csv_cell(double v) {
  if (std::isnan(v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  return buf;
}

std::string md_cell(double v, const char* fmt) {
  if (!std::isfinite(v)) return "–";
  char buf[40];
  std::snprintf(buf, sizeof(buf), fmt, v);
  return buf;
}

namespace {

std::string cell(double v) { return csv_cell(v); }
std::string md(double v, const char* fmt = "%.4g") { return md_cell(v, fmt); }

// Mean and sample standard deviation of the finite values (NaN when there are none / fewer
// than two).
std::pair<double, double> mean_std(const std::vector<double>& v) {
  std::vector<double> f;
  for (double x : v)
    if (std::isfinite(x)) f.push_back(x);
  if (f.empty()) return {kMissing, kMissing};
  double m = 0.0;
  for (double x : f) m += x;
  m /= static_cast<double>(f.size());
  if (f.size() < 2) return {m, kMissing};
  double ss = 0.0;
  for (double x : f) ss += (x - m) * (x - m);
  return {m, std::sqrt(ss / static_cast<double>(f.size() - 1))};
}

double mean_of(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m += x;
  return v.empty() ? kMissing : m / static_cast<double>(v.size());
}

}  // namespace

std::uint64_t splitmix64(std::uint64_t x) {
  std::uint64_t z = x + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t study_run_seed(std::uint64_t seed_base, std::size_t run) {
  return splitmix64(seed_base ^ splitmix64(static_cast<std::uint64_t>(run)));
}

// --- Optimiser study ---------------------------------------------------------------------------

std::vector<StudyRow> summarize_study(const std::vector<StudySample>& samples, const std::string& reference) {
  std::vector<std::vector<double>> costs(samples.size());
  const std::vector<double>* ref = nullptr;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (samples[k].runs.empty())
      throw std::invalid_argument("summarize_study: optimiser " + samples[k].optimizer + " has no runs");
    for (const StudyRun& r : samples[k].runs) costs[k].push_back(r.best_cost);
    if (samples[k].optimizer == reference) ref = &costs[k];
  }
  std::vector<StudyRow> rows;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const StudySample& s = samples[k];
    StudyRow row;
    row.optimizer = s.optimizer;
    row.cost = summarize(costs[k]);
    std::vector<double> mae, ev;
    for (const StudyRun& r : s.runs) {
      mae.push_back(r.mae1);
      ev.push_back(r.evaluations);
    }
    std::tie(row.mae1_mean, row.mae1_std) = mean_std(mae);
    row.evaluations_mean = mean_of(ev);
    if (ref && s.optimizer != reference) {
      const MannWhitney mw = mann_whitney_u(costs[k], *ref);
      row.compared = true;
      row.p_value = mw.p_value;
      row.p_method = mw.method;
      row.a12 = vargha_delaney_a12(costs[k], *ref);
    }
    rows.push_back(row);
  }
  return rows;
}

std::string study_summary_csv(const std::vector<StudyRow>& rows) {
  std::string s =
      "optimizer,runs,best,median,mean,std,q1,q3,iqr,worst,mae1_mean,mae1_std,evaluations_mean,p_value,p_method,"
      "a12\n";
  for (const StudyRow& r : rows) {
    const Summary& c = r.cost;
    s += r.optimizer + "," + std::to_string(c.n) + "," + cell(c.best) + "," + cell(c.median) + "," + cell(c.mean) +
         "," + cell(c.std) + "," + cell(c.q1) + "," + cell(c.q3) + "," + cell(c.iqr) + "," + cell(c.worst) + "," +
         cell(r.mae1_mean) + "," + cell(r.mae1_std) + "," + cell(r.evaluations_mean) + "," +
         (r.compared ? cell(r.p_value) : "") + "," + (r.compared ? r.p_method : "") + "," +
         (r.compared ? cell(r.a12) : "") + "\n";
  }
  return s;
}

std::string study_summary_markdown(const std::vector<StudyRow>& rows, const std::string& reference,
                                   const std::string& context) {
  const StudyRow* ref = nullptr;
  for (const StudyRow& r : rows)
    if (r.optimizer == reference) ref = &r;
  std::string s = "# Optimiser study\n\n" + context + "\n\n## Best cost per run\n\n";
  s += "| optimizer | runs | best | median | mean | std | q1 | q3 | IQR | worst | evaluations | p vs " + reference +
       " | method | A12 |\n";
  s += "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|\n";
  for (const StudyRow& r : rows) {
    const Summary& c = r.cost;
    s += "| " + r.optimizer + " | " + std::to_string(c.n) + " | " + md(c.best) + " | " + md(c.median) + " | " +
         md(c.mean) + " | " + md(c.std) + " | " + md(c.q1) + " | " + md(c.q3) + " | " + md(c.iqr) + " | " +
         md(c.worst) + " | " + md(r.evaluations_mean, "%.0f") + " | " + (r.compared ? md(r.p_value, "%.3g") : "–") +
         " | " + (r.compared ? r.p_method : "–") + " | " + (r.compared ? md(r.a12, "%.3f") : "–") + " |\n";
  }
  s += "\n## Table 4 style: cost and Joint-1 steady-state MAE of each run's best parameters\n\n";
  s += "| optimizer | best J | J mean ± std | Joint-1 MAE mean ± std (rad) |\n|---|---:|---:|---:|\n";
  for (const StudyRow& r : rows)
    s += "| " + r.optimizer + " | " + md(r.cost.best) + " | " + md(r.cost.mean) + " ± " + md(r.cost.std) + " | " +
         md(r.mae1_mean, "%.3e") + " ± " + md(r.mae1_std, "%.2e") + " |\n";
  if (ref) {
    s += "\n## " + reference + " relative to each optimiser\n\n";
    s += "Positive = " + reference + "'s cost is that much below the other optimiser's: (other − " + reference +
         ") / other.\n\n| optimizer | best | median | mean | std ratio (" + reference +
         " / other) |\n"
         "|---|---:|---:|---:|---:|\n";
    for (const StudyRow& r : rows) {
      if (&r == ref) continue;
      auto rel = [](double other, double mine) { return md(100.0 * (other - mine) / other, "%+.1f %%"); };
      s += "| " + r.optimizer + " | " + rel(r.cost.best, ref->cost.best) + " | " +
           rel(r.cost.median, ref->cost.median) + " | " + rel(r.cost.mean, ref->cost.mean) + " | " +
           md(ref->cost.std / r.cost.std, "%.3f") + " |\n";
    }
  }
  s += "\nStatistics: p is the two-sided Mann–Whitney U (rank-sum) test of each optimiser's best costs against " +
       reference +
       "'s; `exact` = the exact null distribution of U (used when no two costs are equal and both samples have "
       "at most 50 runs), `normal` = the normal approximation with tie and continuity corrections (used "
       "otherwise). A12 (Vargha–Delaney) = P(cost of the optimiser > cost of " +
       reference +
       ") + ½ P(equal): costs are minimised, so A12 > 0.5 means the optimiser tends to end with a "
       "HIGHER (worse) cost than " +
       reference +
       ", A12 < 0.5 that it tends to beat it, 0.5 no tendency (|A12 − 0.5| ≥ 0.21 is a large effect "
       "by Vargha and Delaney's thresholds 0.56 / 0.64 / 0.71). Quantiles are type 7; std is the sample "
       "standard deviation.\n";
  return s;
}

// --- Convergence bands -------------------------------------------------------------------------

Band step_curve_band(const std::vector<StepCurve>& curves) {
  if (curves.empty()) throw std::invalid_argument("step_curve_band: no curves");
  double start = -std::numeric_limits<double>::infinity();
  std::vector<double> grid;
  for (const StepCurve& c : curves) {
    if (c.x.empty() || c.x.size() != c.y.size())
      throw std::invalid_argument("step_curve_band: a curve is empty or its x and y differ in length");
    for (std::size_t k = 1; k < c.x.size(); ++k)
      if (!(c.x[k] > c.x[k - 1])) throw std::invalid_argument("step_curve_band: x must be strictly ascending");
    start = std::max(start, c.x.front());
    grid.insert(grid.end(), c.x.begin(), c.x.end());
  }
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  grid.erase(grid.begin(), std::lower_bound(grid.begin(), grid.end(), start));
  Band b;
  std::vector<std::size_t> at(curves.size(), 0);  // index of the last x_k <= the grid point
  std::vector<double> v(curves.size());
  for (double g : grid) {
    for (std::size_t i = 0; i < curves.size(); ++i) {
      while (at[i] + 1 < curves[i].x.size() && curves[i].x[at[i] + 1] <= g) ++at[i];
      v[i] = curves[i].y[at[i]];
    }
    std::vector<double> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    b.x.push_back(g);
    b.median.push_back(quantile_type7(sorted, 0.5));
    b.q1.push_back(quantile_type7(sorted, 0.25));
    b.q3.push_back(quantile_type7(sorted, 0.75));
  }
  return b;
}

// --- Cost-weight sweep -------------------------------------------------------------------------

std::vector<WeightRow> summarize_weight_sweep(const std::vector<WeightCase>& cases) {
  std::vector<WeightRow> rows;
  std::size_t n = 0;
  for (const WeightCase& c : cases) {
    if (c.runs.empty()) throw std::invalid_argument("summarize_weight_sweep: case " + c.name + " has no runs");
    WeightRow row;
    row.name = c.name;
    row.weight = c.weight;
    row.factor = c.factor;
    row.weights = c.weights;
    row.runs = c.runs.size();
    std::vector<double> J, mae1, chat;
    for (const WeightRun& r : c.runs) {
      if (n == 0) n = r.mae_ss.size();
      if (r.mae_ss.size() != n || r.chatter_pp.size() != n || n == 0)
        throw std::invalid_argument("summarize_weight_sweep: case " + c.name + ": inconsistent joint counts");
      J.push_back(r.best_cost);
      mae1.push_back(r.mae_ss[0]);
      chat.push_back(*std::max_element(r.chatter_pp.begin(), r.chatter_pp.end()));
    }
    row.best_cost_mean = mean_std(J).first;
    std::tie(row.mae1_mean, row.mae1_std) = mean_std(mae1);
    std::tie(row.chatter_max_mean, row.chatter_max_std) = mean_std(chat);
    for (std::size_t j = 0; j < n; ++j) {
      std::vector<double> m, ch;
      for (const WeightRun& r : c.runs) {
        m.push_back(r.mae_ss[j]);
        ch.push_back(r.chatter_pp[j]);
      }
      row.mae_mean.push_back(mean_std(m).first);
      row.chatter_mean.push_back(mean_std(ch).first);
    }
    rows.push_back(row);
  }
  return rows;
}

std::string weight_sweep_csv(const std::vector<WeightRow>& rows) {
  const std::size_t n = rows.empty() ? 0 : rows.front().mae_mean.size();
  std::string s =
      "case,weight,factor,w_ss,w_tv,w_os,w_ts,runs,best_J_mean,mae1_mean,mae1_std,chatter_max_mean,"
      "chatter_max_std";
  for (std::size_t j = 1; j <= n; ++j) s += ",mae_j" + std::to_string(j);
  for (std::size_t j = 1; j <= n; ++j) s += ",chatter_j" + std::to_string(j);
  s += "\n";
  for (const WeightRow& r : rows) {
    s += r.name + "," + r.weight + "," + cell(r.factor);
    for (double w : r.weights) s += "," + cell(w);
    s += "," + std::to_string(r.runs) + "," + cell(r.best_cost_mean) + "," + cell(r.mae1_mean) + "," +
         cell(r.mae1_std) + "," + cell(r.chatter_max_mean) + "," + cell(r.chatter_max_std);
    for (double v : r.mae_mean) s += "," + cell(v);
    for (double v : r.chatter_mean) s += "," + cell(v);
    s += "\n";
  }
  return s;
}

std::string weight_sweep_markdown(const std::vector<WeightRow>& rows, const std::string& context) {
  std::string s = "# Cost-weight sensitivity (Table 5 style)\n\n" + context + "\n\n";
  s += "| case | w_ss (w1) | w_tv (w2) | runs | best J | Joint-1 MAE (rad) | Δ MAE | max chattering (N·m) | "
       "Δ chattering |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  const WeightRow* base = rows.empty() ? nullptr : &rows.front();
  for (const WeightRow& r : rows) {
    auto delta = [&](double v, double b) {
      return &r == base ? std::string("–") : md(100.0 * (v - b) / b, "%+.1f %%");
    };
    std::string mae = md(r.mae1_mean, "%.3e"), ch = md(r.chatter_max_mean, "%.4g");
    if (r.runs > 1) {
      mae += " ± " + md(r.mae1_std, "%.2e");
      ch += " ± " + md(r.chatter_max_std, "%.3g");
    }
    s += "| " + r.name + " | " + md(r.weights[0]) + " | " + md(r.weights[1]) + " | " + std::to_string(r.runs) + " | " +
         md(r.best_cost_mean) + " | " + mae + " | " + delta(r.mae1_mean, base->mae1_mean) + " | " + ch + " | " +
         delta(r.chatter_max_mean, base->chatter_max_mean) + " |\n";
  }
  s += "\nΔ: change relative to the baseline (first row). MAE: joint-1 steady-state mean absolute error of the "
       "best parameters re-simulated; chattering: the largest over the joints of the steady-state peak-to-peak "
       "of τ minus its moving average (docs/method.md §5.3). Per-joint values in weights.csv. Costs of different cases "
       "are not comparable (the weights differ).\n";
  return s;
}

}  // namespace armtune
