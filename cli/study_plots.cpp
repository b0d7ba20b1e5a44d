#include "study_plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "armtune/config/format.hpp"
#include "plots.hpp"

namespace armtune::cli {

namespace {

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf", "#7f7f7f"};
const char* colour(std::size_t k) { return kColours[k % 8]; }

std::string num(double v) { return format_g(v, 10); }

// gnuplot single-quoted text: a quote is doubled.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

// Band data "x median q1 q3" as an inline data block.
void band_block(std::ostringstream& os, const std::string& name, const Band& b) {
  os << "$" << name << " << EOD\n";
  for (std::size_t k = 0; k < b.x.size(); ++k)
    os << num(b.x[k]) << " " << num(b.median[k]) << " " << num(b.q1[k]) << " " << num(b.q3[k]) << "\n";
  os << "EOD\n";
}

// "set <axis>tics (...)" for a log axis over [lo, hi]: at 1-2-5 steps of each decade, or at
// finer mantissas when the range is too narrow for three of those (gnuplot's own log tics are
// whole decades, so a range within one decade would get none), thinned to at most 8.
std::string log_tics(const char* axis, double lo, double hi) {
  const std::vector<std::vector<double>> mantissas = {
      {1, 2, 5}, {1, 1.5, 2, 3, 4, 5, 6, 7, 8, 9}, {}};
  std::vector<double> ticks;
  for (const std::vector<double>& set : mantissas) {
    std::vector<double> m = set;
    if (m.empty())
      for (int k = 10; k < 100; ++k) m.push_back(k / 10.0);
    ticks.clear();
    for (int e = static_cast<int>(std::floor(std::log10(lo))); e <= static_cast<int>(std::ceil(std::log10(hi))); ++e)
      for (double v : m) {
        const double t = v * std::pow(10.0, e);
        if (t >= lo && t <= hi) ticks.push_back(t);
      }
    if (ticks.size() >= 3) break;
  }
  const std::size_t step = (ticks.size() + 7) / 8;
  std::string s = std::string("set ") + axis + "tics (";
  for (std::size_t k = 0; k < ticks.size(); k += std::max<std::size_t>(step, 1))
    s += (k ? ", " : "") + num(ticks[k]);
  return s + ")\n";
}

}  // namespace

std::string plot_study_boxplot(const std::string& out_dir, const std::vector<StudySeries>& series,
                               const std::string& subtitle, const std::string& name, const std::string& what) {
  std::ostringstream os;
  os << "set terminal pngcairo noenhanced font 'Sans,12' size 1100,700\n";
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t k = 0; k < series.size(); ++k) {
    os << "$c" << k << " << EOD\n";
    const std::vector<double>& c = series[k].best_costs;
    for (std::size_t r = 0; r < c.size(); ++r) {
      // a fixed spread of the points across the box, so that equal costs stay visible
      const std::size_t m = std::min<std::size_t>(c.size(), 7);
      const double dx = 0.3 * ((static_cast<double>(r % m) + 0.5) / static_cast<double>(m) - 0.5);
      os << num(static_cast<double>(k + 1) + dx) << " " << num(c[r]) << "\n";
      lo = std::min(lo, c[r]);
      hi = std::max(hi, c[r]);
    }
    os << "EOD\n";
  }
  os << "set title " << quoted(what + " (" + subtitle + ")") << "\n"
     << "set ylabel 'best cost J (lower is better)'\nset grid ytics lc rgb '#dddddd'\nset key off\n"
     << "set style fill solid 0.25 border -1\nset style boxplot nooutliers\nset boxwidth 0.5\n"
     << "set xrange [0.4:" << series.size() + 0.6 << "]\nset xtics (";
  for (std::size_t k = 0; k < series.size(); ++k)
    os << (k ? ", " : "") << quoted(series[k].optimizer) << " " << k + 1;
  os << ")\n";
  if (lo > 0 && hi / lo > 10.0) os << "set logscale y\n" << log_tics("y", lo, hi) << "set format y '%g'\n";
  os << "plot ";
  for (std::size_t k = 0; k < series.size(); ++k)
    os << (k ? ", \\\n     " : "") << "$c" << k << " using (" << k + 1 << "):2 with boxplot lc rgb '" << colour(k)
       << "' lw 1.5, $c" << k << " using 1:2 with points pt 7 ps 0.9 lc rgb '" << colour(k) << "'";
  os << "\n";
  const std::string base = out_dir + "/" + name;
  run_gnuplot(base + ".gp", os.str(), base + ".png");
  return base + ".png";
}

std::string plot_study_convergence(const std::string& out_dir, const std::vector<StudySeries>& series,
                                   const std::string& subtitle) {
  std::ostringstream os;
  os << "set terminal pngcairo noenhanced font 'Sans,12' size 1600,650\n";
  // y range from the bands (log autoscale would round out to whole decades)
  double lo = INFINITY, hi = -INFINITY;
  for (const StudySeries& s : series)
    for (const Band* b : {&s.by_iteration, &s.by_evaluations})
      for (std::size_t k = 0; k < b->x.size(); ++k) {
        lo = std::min({lo, b->q1[k], b->median[k]});
        hi = std::max({hi, b->q3[k], b->median[k]});
      }
  const bool log_y = lo > 0 && std::isfinite(hi);
  for (std::size_t k = 0; k < series.size(); ++k) {
    band_block(os, "i" + std::to_string(k), series[k].by_iteration);
    band_block(os, "e" + std::to_string(k), series[k].by_evaluations);
  }
  os << "set multiplot layout 1,2 title " << quoted("Convergence: median best cost so far, band q1–q3 over runs (" +
                                                     subtitle + ")")
     << "\nset grid lc rgb '#dddddd'\nset key top right\nset ylabel 'best cost J'\nset autoscale xfix\n"
     << "set style fill transparent solid 0.18 noborder\n";
  if (log_y)
    os << "set logscale y\nset yrange [" << num(lo / 1.15) << ":" << num(hi * 1.15) << "]\n"
       << log_tics("y", lo / 1.15, hi * 1.15) << "set format y '%g'\n";
  for (const char* panel : {"i", "e"}) {
    const bool iter = std::string(panel) == "i";
    os << "set xlabel " << (iter ? "'iteration'" : "'evaluations'") << "\nset title "
       << (iter ? "'per iteration'" : "'per evaluation'") << "\nplot ";
    for (std::size_t k = 0; k < series.size(); ++k) {
      const std::string d = "$" + std::string(panel) + std::to_string(k);
      os << (k ? ", \\\n     " : "") << d << " using 1:3:4 with filledcurves fc rgb '" << colour(k) << "' notitle, "
         << d << " using 1:2 with lines lw 2.5 lc rgb '" << colour(k) << "' title " << quoted(series[k].optimizer);
    }
    os << "\n";
  }
  os << "unset multiplot\n";
  const std::string base = out_dir + "/convergence";
  run_gnuplot(base + ".gp", os.str(), base + ".png");
  return base + ".png";
}

std::string plot_weight_tradeoff(const std::string& out_dir, const std::vector<WeightRow>& rows,
                                 const std::string& subtitle) {
  std::ostringstream os;
  os << "set terminal pngcairo noenhanced font 'Sans,12' size 1000,700\n$t << EOD\n";
  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
  // Cases that found (nearly) the same parameters sit on one point (0.1 %): draw it once, with
  // every name.
  std::vector<std::size_t> first(rows.size());
  std::vector<std::string> label(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    first[k] = k;
    for (std::size_t i = 0; i < k; ++i)
      if (first[i] == i && std::fabs(rows[i].mae1_mean - rows[k].mae1_mean) <= 1e-3 * std::fabs(rows[k].mae1_mean) &&
          std::fabs(rows[i].chatter_max_mean - rows[k].chatter_max_mean) <= 1e-3 * std::fabs(rows[k].chatter_max_mean)) {
        first[k] = i;
        break;
      }
    label[first[k]] += (label[first[k]].empty() ? "" : " = ") + rows[k].name;
  }
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const WeightRow& r = rows[k];
    if (first[k] != k) continue;
    if (!(r.mae1_mean > 0) || !(r.chatter_max_mean > 0)) continue;  // not drawable on log axes
    // colour index: 0 baseline, then one per weight changed
    std::size_t c = 0;
    if (!r.weight.empty())
      for (std::size_t i = 0; i < kWeightNames.size(); ++i)
        if (r.weight == kWeightNames[i]) c = i + 1;
    os << num(r.mae1_mean) << " " << num(r.chatter_max_mean) << " \"" << label[k] << "\" " << c << "\n";
    xlo = std::min(xlo, r.mae1_mean);
    xhi = std::max(xhi, r.mae1_mean);
    ylo = std::min(ylo, r.chatter_max_mean);
    yhi = std::max(yhi, r.chatter_max_mean);
  }
  os << "EOD\n";
  // pad the ranges by a factor so labels fit; at least a factor 2 overall on each axis
  // (x gets extra room on the right for the labels, which are drawn right of their points)
  auto range = [](double lo, double hi, double right) {
    if (!std::isfinite(lo)) return std::string("[*:*]");
    const double mid = std::sqrt(lo * hi), half = std::max(std::sqrt(hi / lo) * 1.25, std::sqrt(2.0));
    return "[" + num(mid / half) + ":" + num(mid * half * right) + "]";
  };
  os << "set title " << quoted("Cost-weight trade-off (" + subtitle + ")") << "\n"
     << "set xlabel 'joint-1 steady-state MAE (rad)'\nset ylabel 'max chattering amplitude over joints (N·m)'\n"
     << "set logscale xy\nset grid xtics ytics lc rgb '#e5e5e5'\nset key off\n"
     << "set format x '%.2e'\nset format y '%.3g'\nset xrange " << range(xlo, xhi, 1.4) << "\nset yrange "
     << range(ylo, yhi, 1.0) << "\n";
  if (std::isfinite(xlo)) {
    const std::string xr = range(xlo, xhi, 1.4), yr = range(ylo, yhi, 1.0);
    auto bounds = [](const std::string& r) {
      const std::size_t c = r.find(':');
      return std::make_pair(std::stod(r.substr(1, c - 1)), std::stod(r.substr(c + 1, r.size() - c - 2)));
    };
    os << log_tics("x", bounds(xr).first, bounds(xr).second) << log_tics("y", bounds(yr).first, bounds(yr).second);
  }
  // grey arrows from the baseline (first row) to each case show the direction of each change
  const WeightRow* b = rows.empty() ? nullptr : &rows.front();
  const bool arrows = b && b->mae1_mean > 0 && b->chatter_max_mean > 0;
  if (arrows) {
    os << "$a << EOD\n";
    for (std::size_t k = 1; k < rows.size(); ++k)
      if (rows[k].mae1_mean > 0 && rows[k].chatter_max_mean > 0)
        os << num(b->mae1_mean) << " " << num(b->chatter_max_mean) << " " << num(rows[k].mae1_mean - b->mae1_mean)
           << " " << num(rows[k].chatter_max_mean - b->chatter_max_mean) << "\n";
    os << "EOD\n";
  }
  os
     << "set palette defined (0 '#000000', 1 '#1f77b4', 2 '#d62728', 3 '#2ca02c', 4 '#9467bd')\n"
     << "set cbrange [0:4]\nunset colorbox\n"
     << "plot " << (arrows ? "$a using 1:2:3:4 with vectors head filled size screen 0.012,20 lc rgb '#aaaaaa', " : "")
     << "$t using 1:2:4 with points pt 7 ps 2 lc palette, $t using 1:2:3 with labels offset 1.2,0.8 left\n";
  const std::string base = out_dir + "/tradeoff";
  run_gnuplot(base + ".gp", os.str(), base + ".png");
  return base + ".png";
}

}  // namespace armtune::cli
