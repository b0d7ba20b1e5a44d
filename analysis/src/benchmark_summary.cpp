// Tables of `armtune benchmark` (method.md §8.7). See benchmark_summary.hpp.
#include "armtune/analysis/benchmark_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace armtune {

namespace {

std::string exact_cell(double v) {
  if (std::isnan(v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

// Type-7 median and quartiles of the finite values (NaN when there are none).
struct Quartiles {
  std::size_t n = 0;
  double q1 = kMissing, median = kMissing, q3 = kMissing;
};
Quartiles finite_quartiles(const std::vector<double>& v) {
  std::vector<double> f;
  for (double x : v)
    if (std::isfinite(x)) f.push_back(x);
  Quartiles q;
  q.n = f.size();
  if (f.empty()) return q;
  std::sort(f.begin(), f.end());
  q.q1 = quantile_type7(f, 0.25);
  q.median = quantile_type7(f, 0.5);
  q.q3 = quantile_type7(f, 0.75);
  return q;
}

std::string range_md(double median, double q1, double q3, const char* fmt) {
  return md_cell(median, fmt) + " [" + md_cell(q1, fmt) + ", " + md_cell(q3, fmt) + "]";
}

}  // namespace

std::string benchmark_csv_header() {
  return "law,run,seed,scenario,J,mae_ss_mean,mae_ss_max,chatter_pp_mean,max_tau_ratio,status\n";
}

std::string benchmark_csv_rows(const std::vector<BenchmarkRow>& rows) {
  std::string s;
  for (const BenchmarkRow& r : rows)
    s += r.law + "," + std::to_string(r.run) + "," + std::to_string(r.seed) + "," + r.scenario + "," + exact_cell(r.J) +
         "," + csv_cell(r.mae_ss_mean) + "," + csv_cell(r.mae_ss_max) + "," + csv_cell(r.chatter_pp_mean) + "," +
         csv_cell(r.max_tau_ratio) + "," + r.status + "\n";
  return s;
}

std::vector<BenchmarkSummaryRow> summarize_benchmark(const std::vector<BenchmarkRow>& rows,
                                                     const std::vector<std::string>& laws,
                                                     const std::vector<std::string>& scenarios,
                                                     const std::string& reference) {
  auto column = [&](const std::string& law, const std::string& scenario, double BenchmarkRow::*m) {
    std::vector<double> v;
    for (const BenchmarkRow& r : rows)
      if (r.law == law && r.scenario == scenario) v.push_back(r.*m);
    return v;
  };
  bool have_reference = false;
  for (const std::string& l : laws) have_reference = have_reference || l == reference;
  std::vector<BenchmarkSummaryRow> out;
  for (const std::string& law : laws) {
    for (const std::string& scenario : scenarios) {
      BenchmarkSummaryRow s;
      s.law = law;
      s.scenario = scenario;
      const std::vector<double> J = column(law, scenario, &BenchmarkRow::J);
      if (J.empty()) throw std::invalid_argument("summarize_benchmark: no rows for " + law + " on " + scenario);
      s.runs = J.size();
      for (const BenchmarkRow& r : rows)
        if (r.law == law && r.scenario == scenario && r.status == "diverged") ++s.diverged;
      s.J = summarize(J);
      const Quartiles m = finite_quartiles(column(law, scenario, &BenchmarkRow::mae_ss_mean));
      s.mae_runs = m.n;
      s.mae_median = m.median;
      s.mae_q1 = m.q1;
      s.mae_q3 = m.q3;
      s.mae_iqr = m.q3 - m.q1;
      if (have_reference && law != reference) {
        const std::vector<double> ref = column(reference, scenario, &BenchmarkRow::J);
        const MannWhitney t = mann_whitney_u(J, ref);
        s.compared = true;
        s.mwu_p = t.p_value;
        s.mwu_method = t.method;
        s.a12 = vargha_delaney_a12(J, ref);
      }
      out.push_back(std::move(s));
    }
  }
  return out;
}

std::string benchmark_summary_csv(const std::vector<BenchmarkSummaryRow>& rows) {
  std::string s =
      "law,scenario,runs,diverged,J_median,J_q1,J_q3,J_iqr,mae_ss_mean_median,mae_ss_mean_q1,mae_ss_mean_q3,"
      "mae_ss_mean_iqr,mwu_p,mwu_method,a12\n";
  for (const BenchmarkSummaryRow& r : rows)
    s += r.law + "," + r.scenario + "," + std::to_string(r.runs) + "," + std::to_string(r.diverged) + "," +
         csv_cell(r.J.median) + "," + csv_cell(r.J.q1) + "," + csv_cell(r.J.q3) + "," + csv_cell(r.J.iqr) + "," +
         csv_cell(r.mae_median) + "," + csv_cell(r.mae_q1) + "," + csv_cell(r.mae_q3) + "," + csv_cell(r.mae_iqr) +
         "," + (r.compared ? csv_cell(r.mwu_p) : "") + "," + (r.compared ? r.mwu_method : "") + "," +
         (r.compared ? csv_cell(r.a12) : "") + "\n";
  return s;
}

std::string benchmark_summary_markdown(const std::vector<BenchmarkSummaryRow>& rows, const std::string& reference,
                                       const std::string& context, const std::string& notes) {
  std::string s = "# Benchmark of the control laws\n\n" + context + "\n";
  std::vector<std::string> scenarios;
  for (const BenchmarkSummaryRow& r : rows)
    if (std::find(scenarios.begin(), scenarios.end(), r.scenario) == scenarios.end()) scenarios.push_back(r.scenario);
  for (const std::string& sc : scenarios) {
    s += "\n## Scenario `" + sc +
         "`\n\n| law | runs | diverged | J median [q1, q3] | J IQR | mae_ss_mean median "
         "[q1, q3] (rad) | p vs " +
         reference + " | method | A12 |\n|---|---:|---:|---:|---:|---:|---:|---|---:|\n";
    for (const BenchmarkSummaryRow& r : rows) {
      if (r.scenario != sc) continue;
      s += "| " + r.law + " | " + std::to_string(r.runs) + " | " + std::to_string(r.diverged) + " | " +
           range_md(r.J.median, r.J.q1, r.J.q3, "%.4g") + " | " + md_cell(r.J.iqr) + " | " +
           range_md(r.mae_median, r.mae_q1, r.mae_q3, "%.3e") + " | " + (r.compared ? md_cell(r.mwu_p, "%.3g") : "–") +
           " | " + (r.compared ? r.mwu_method : "–") + " | " + (r.compared ? md_cell(r.a12, "%.3f") : "–") + " |\n";
    }
  }
  if (!notes.empty()) s += "\n" + notes + "\n";
  s += "\nStatistics: per law and scenario, the median and the type-7 quartiles of the runs' J (each run's best "
       "parameters re-simulated on the scenario; a diverged run counts with its penalty J) and of mae_ss_mean "
       "(the steady-state MAE averaged over the joints; runs without metrics left out). p is the two-sided "
       "Mann–Whitney U test of the law's J against " +
       reference +
       "'s J on the same scenario (`exact` without ties and with at most 50 runs per law, else `normal` with tie "
       "and continuity corrections). A12 (Vargha–Delaney) = P(J of the law > J of " +
       reference + ") + ½ P(equal): A12 > 0.5 means the law tends to cost MORE than " + reference +
       ", A12 < 0.5 less (|A12 − 0.5| ≥ 0.21 is a large effect). The tests are per scenario, not corrected for "
       "multiple comparisons.\n";
  return s;
}

}  // namespace armtune
