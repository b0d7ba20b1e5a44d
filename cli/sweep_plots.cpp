#include "sweep_plots.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "armtune/config/format.hpp"
#include "plots.hpp"

namespace armtune::cli {

namespace {

std::string g4(double v) { return format_g(v, 4); }

const SweepCurveFit* find_fit(const std::vector<SweepCurveFit>& fits, int joint, const std::string& metric) {
  for (const auto& c : fits)
    if (c.joint == joint && c.metric == metric) return &c;
  return nullptr;
}

// Inline data of one joint: measured points and, per metric, the fitted curve with its 95 % band
// on a dense log grid (columns x fit lower upper).
std::string joint_data(const BoundarySweep& sw, const std::vector<SweepCurveFit>& fits, int j) {
  std::ostringstream os;
  os.precision(10);
  os << "$pts" << j << " << EOD\n";
  for (const auto& p : sw.points)
    if (p.status == RunStatus::ok && static_cast<int>(p.metrics.size()) > j)
      os << p.value[j] << " " << p.metrics[j].mae_ss << " " << p.metrics[j].chatter_pp << "\n";
  os << "EOD\n";
  const double lo = sw.points.front().value[j], hi = sw.points.back().value[j];
  std::vector<double> xs;
  for (int i = 0; i <= 200; ++i) xs.push_back(lo * std::pow(hi / lo, i / 200.0));
  for (const char* metric : {"mae_ss", "chatter_pp"}) {
    os << "$" << metric << j << " << EOD\n";
    const SweepCurveFit* c = find_fit(fits, j, metric);
    if (c && c->ok) {
      const ConfidenceBand b = c->fit.confidence_band(xs, 0.95);
      for (std::size_t i = 0; i < xs.size(); ++i) {
        os << xs[i] << " " << b.fit[i];
        if (std::isfinite(b.lower[i]) && std::isfinite(b.upper[i]))
          os << " " << b.lower[i] << " " << b.upper[i] << "\n";
        else
          os << " " << b.fit[i] << " " << b.fit[i] << "\n";
      }
    } else {
      os << "NaN NaN NaN NaN\n";  // keeps the plot command valid; nothing is drawn
    }
    os << "EOD\n";
  }
  return os.str();
}

// Tick format with enough significant digits to tell the measured values apart (chattering can
// vary by 0.1 % across a sweep).
std::string tick_format(const BoundarySweep& sw, int j, bool chatter) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, big = 0.0;
  for (const auto& p : sw.points)
    if (p.status == RunStatus::ok && static_cast<int>(p.metrics.size()) > j) {
      const double v = chatter ? p.metrics[j].chatter_pp : p.metrics[j].mae_ss;
      lo = std::min(lo, v), hi = std::max(hi, v), big = std::max(big, std::fabs(v));
    }
  int sig = 2;
  if (hi > lo) sig = static_cast<int>(std::ceil(std::log10(big / (hi - lo)))) + 2;
  sig = std::max(2, std::min(6, sig));
  return "%." + std::to_string(sig - 1) + "e";
}

// One panel: MAE on the left axis, chattering on the right (y2), log x, the chosen value marked.
// `big`: the single-joint figure (key below the plot); otherwise a grid panel without a key.
std::string joint_panel(const BoundarySweep& sw, const std::vector<SweepCurveFit>& fits, int j, bool big,
                        const std::string& title) {
  std::ostringstream os;
  const std::size_t ju = static_cast<std::size_t>(j);
  const std::string sym = sw.param == "delta" ? "{/Symbol d}"
                                              : "{/Symbol F}_" + std::to_string(j + 1) + " = m {/Symbol F}_{0," +
                                                    std::to_string(j + 1) + "}";
  const SweepCurveFit* fm = find_fit(fits, j, "mae_ss");
  const SweepCurveFit* fc = find_fit(fits, j, "chatter_pp");
  auto label = [&](const SweepCurveFit* c, const char* what) {
    std::string s = std::string(what) + " fit";
    if (c && c->ok && c->fit.names.back() == "c") s += ", c = " + g4(c->fit.parameters.back());
    if (!c || !c->ok) s += " failed";
    return s;
  };
  const double xlo = sw.points.front().value[ju] / 1.3, xhi = sw.points.back().value[ju] * 1.3;
  const double chosen = sw.chosen[ju];
  os << "set logscale x\nset xrange [" << xlo << ":" << xhi << "]\nset format x '10^{%L}'\n"
     << "set grid xtics mxtics ytics lc rgb '#e4e4e4'\n"
     << "set ytics nomirror tc rgb '#1f4e9c'\nset y2tics nomirror tc rgb '#b2182b'\nset autoscale y\nset autoscale y2\n"
     << "set xlabel '" << sym << "'\nset ylabel 'steady-state MAE [rad]' tc rgb '#1f4e9c'\n"
     << "set y2label 'chattering amplitude [N m]' tc rgb '#b2182b'\n"
     << "set format y '" << tick_format(sw, j, false) << "'\nset format y2 '" << tick_format(sw, j, true) << "'\n";
  if (big)
    os << "set key below horizontal maxrows 2 samplen 3 width 2\n";
  else
    os << "unset key\n";
  os << "set title '" << title << "'\n"
     << "set arrow 1 from " << chosen << ", graph 0 to " << chosen
     << ", graph 1 nohead dt 2 lw 1.5 lc rgb '#444444' front\n"
     << "set label 1 'chosen' at " << chosen << ", graph 0.96 offset 0.6,0 font '," << (big ? 10 : 7)
     << "' tc rgb '#444444' front\n"
     << "plot $mae_ss" << j << " using 1:3:4 with filledcurves lc rgb '#1f4e9c' fs transparent solid 0.18 noborder "
     << "title 'MAE 95 % band', \\\n"
     << "     $mae_ss" << j << " using 1:2 with lines lw 2 lc rgb '#1f4e9c' title '" << label(fm, "MAE") << "', \\\n"
     << "     $pts" << j << " using 1:2 with points pt 7 ps " << (big ? 1.6 : 1.0)
     << " lc rgb '#1f4e9c' title 'MAE measured', \\\n"
     << "     $chatter_pp" << j
     << " using 1:3:4 axes x1y2 with filledcurves lc rgb '#b2182b' fs transparent solid 0.15 "
     << "noborder title 'chattering 95 % band', \\\n"
     << "     $chatter_pp" << j << " using 1:2 axes x1y2 with lines lw 2 dt 4 lc rgb '#b2182b' title '"
     << label(fc, "chattering") << "', \\\n"
     << "     $pts" << j << " using 1:3 axes x1y2 with points pt 5 ps " << (big ? 1.5 : 0.9)
     << " lc rgb '#b2182b' title 'chattering measured'\n";
  return os.str();
}

// Panel title of the grid: the joint and its fitted exponents.
std::string grid_title(const std::vector<SweepCurveFit>& fits, int j) {
  std::string t = "joint " + std::to_string(j + 1);
  for (const char* metric : {"mae_ss", "chatter_pp"}) {
    const SweepCurveFit* c = find_fit(fits, j, metric);
    t += std::string(metric[0] == 'm' ? ":  c_{MAE} = " : ",  c_{chat} = ");
    t += c && c->ok && c->fit.names.back() == "c" ? g4(c->fit.parameters.back()) : std::string("–");
  }
  return t;
}

}  // namespace

std::vector<std::string> plot_sweep(const std::string& out, const BoundarySweep& sw,
                                    const std::vector<SweepCurveFit>& fits, const std::string& model) {
  const int n = static_cast<int>(sw.chosen.size());
  const std::string what =
      sw.param == "delta" ? "surface boundary layer {/Symbol d}" : "reaching-law boundary layer {/Symbol F}";
  std::vector<std::string> files;
  {
    std::ostringstream os;
    os << "set terminal pngcairo enhanced font 'Sans,11' size 1100,750\n"
       << joint_data(sw, fits, 0)
       << joint_panel(sw, fits, 0, true,
                      "Joint 1: steady-state MAE and chattering vs the " + what + " (" + model + " fits, 95 % bands)");
    const std::string base = out + "/sweep_" + sw.param;
    run_gnuplot(base + ".gp", os.str(), base + ".png");
    files.push_back(base + ".png");
  }
  {
    std::ostringstream os;
    os << "set terminal pngcairo enhanced font 'Sans,9' size 1500,900\n";
    for (int j = 0; j < n; ++j) os << joint_data(sw, fits, j);
    const int cols = n > 3 ? 3 : n, rows = (n + cols - 1) / cols;
    os << "set multiplot layout " << rows << "," << cols << " title 'Steady-state MAE (blue circles, left axis) and "
       << "chattering (red squares, right axis) vs the " << what << ": lines " << model
       << " fits, shaded 95 % bands, dashed the chosen value'\n";
    for (int j = 0; j < n; ++j) os << joint_panel(sw, fits, j, false, grid_title(fits, j));
    os << "unset multiplot\n";
    const std::string base = out + "/sweep_" + sw.param + "_joints";
    run_gnuplot(base + ".gp", os.str(), base + ".png");
    files.push_back(base + ".png");
  }
  return files;
}

}  // namespace armtune::cli
