#include "plots.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "armtune/toolkit/run_record.hpp"

namespace armtune::cli {

namespace fs = std::filesystem;

void run_gnuplot(const std::string& script_path, const std::string& script, const std::string& png_path) {
  const std::string tmp_png = png_path + ".tmp.png";
  std::string text = "set terminal pngcairo enhanced font 'Sans,9' size 1400,1000\nset output '" + tmp_png + "'\n" + script +
                     "\nunset output\n";
  write_file_atomic(script_path, text);
  const std::string cmd = "gnuplot '" + script_path + "' 2>'" + script_path + ".log'";
  const int rc = std::system(cmd.c_str());
  if (rc != 0 || !fs::exists(tmp_png)) {
    std::error_code ec;
    fs::remove(tmp_png, ec);
    throw std::runtime_error("gnuplot failed on " + script_path + " (see " + script_path + ".log)");
  }
  fs::rename(tmp_png, png_path);
  std::error_code ec;
  if (fs::file_size(script_path + ".log", ec) == 0) fs::remove(script_path + ".log", ec);
}

namespace {

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};

// Column of signal `kind` (0 q, 1 dq, 2 qref, 3 e, 4 tau) of joint i (0-based) in timeseries.csv.
int column(int kind, int i, int n) { return 2 + kind * n + i; }

std::string panel_grid(int n, int& rows, int& cols) {
  cols = n > 3 ? 2 : 1;
  rows = (n + cols - 1) / cols;
  std::ostringstream os;
  os << "set datafile separator ','\nset key top left font ',8' samplen 2\nset grid lc rgb '#dddddd'\n";
  return os.str();
}

// min and max of `col` over rows with t in [t_from, t_to] across the runs' timeseries.csv
// ({0, 0} if there are none).
std::pair<double, double> range_between(const std::vector<SchemeRun>& runs, int col, double t_from, double t_to) {
  double lo = 0.0, hi = 0.0;
  bool any = false;
  for (const SchemeRun& r : runs) {
    std::ifstream in(r.dir + "/timeseries.csv");
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      const char* p = line.c_str();
      char* end = nullptr;
      const double t = std::strtod(p, &end);
      if (t < t_from || t > t_to) continue;
      for (int c = 2; c <= col && end && *end == ','; ++c) {
        const double v = std::strtod(end + 1, &end);
        if (c != col) continue;
        lo = any ? std::min(lo, v) : v;
        hi = any ? std::max(hi, v) : v;
        any = true;
      }
    }
  }
  return {lo, hi};
}

double max_abs_after(const std::vector<SchemeRun>& runs, int col, double t_from) {
  const auto [lo, hi] = range_between(runs, col, t_from, 1e300);
  return std::max(std::abs(lo), std::abs(hi));
}

// One multiplot figure with a panel per joint of signal `kind` for every run; when `zoom` > 0
// an inset per panel shows [zoom_lo, zoom_hi]. `with_ref`: also draw q_ref (tracking).
std::string joint_figure(const std::vector<SchemeRun>& runs, int n, int kind, const std::string& ylabel,
                         const std::string& title, double horizon, double zoom_lo, double zoom_hi, bool with_ref) {
  int rows = 0, cols = 0;
  std::ostringstream os;
  os << panel_grid(n, rows, cols);
  os << "set multiplot title '" << title << "'\n";
  const double w = 1.0 / cols, h = 0.95 / rows;
  for (int i = 0; i < n; ++i) {
    const int r = i / cols, c = i % cols;
    const double x0 = c * w, y0 = 0.95 - (r + 1) * h;
    os << "set origin " << x0 << "," << y0 << "\nset size " << w << "," << h << "\n";
    os << "set xrange [0:" << horizon << "]\nset autoscale y\n";
    if (!with_ref) {
      // errors and torques: the start-up transient would flatten the rest, so the main panel's
      // y range covers t >= 1 s (the inset and the data keep everything)
      const double m = max_abs_after(runs, column(kind, i, n), std::min(1.0, 0.1 * horizon));
      if (m > 0) os << "set yrange [" << -1.3 * m << ":" << 1.3 * m << "]\n";
    }
    os << "set tics font ',8'\nset xlabel 't [s]'\nset ylabel '" << ylabel << " joint "
       << (i + 1) << "'\nset key bottom left\n";
    os << "plot ";
    bool first = true;
    if (with_ref) {
      os << "'" << runs.front().dir << "/timeseries.csv' every ::1 using 1:" << column(2, i, n)
         << " with lines lw 2 dt 2 lc rgb 'black' title 'reference'";
      first = false;
    }
    for (std::size_t k = 0; k < runs.size(); ++k) {
      os << (first ? "" : ", ") << "'" << runs[k].dir << "/timeseries.csv' every ::1 using 1:" << column(kind, i, n)
         << " with lines lw 1.2 lc rgb '" << kColours[k % 6] << "' title '" << runs[k].label << "'";
      first = false;
    }
    os << "\n";
    if (zoom_hi > zoom_lo) {
      // the inset: the upper right of the panel, no key, its own y range
      os << "set origin " << x0 + 0.58 * w << "," << y0 + 0.52 * h << "\nset size " << 0.38 * w << "," << 0.36 * h
         << "\nset xrange [" << zoom_lo << ":" << zoom_hi << "]\nunset xlabel\nunset ylabel\n"
         << "set tics font ',7'\nset format y '%.2e'\n";
      // the inset's own y range with three ticks (autoscaled ticks crowd a small panel)
      auto [lo, hi] = range_between(runs, column(kind, i, n), zoom_lo, zoom_hi);
      if (with_ref) {
        const auto [rlo, rhi] = range_between(runs, column(2, i, n), zoom_lo, zoom_hi);
        lo = std::min(lo, rlo);
        hi = std::max(hi, rhi);
      }
      if (hi > lo) {
        const double pad = 0.08 * (hi - lo);
        os << "set yrange [" << lo - pad << ":" << hi + pad << "]\nset ytics " << lo << ", " << 0.5 * (hi - lo) << ", "
           << hi << "\n";
      } else {
        os << "set autoscale y\n";
      }
      os << "unset key\nset object 1 rectangle from graph 0,0 to graph 1,1 behind fc rgb 'white' fs solid 1.0\n";
      os << "plot ";
      first = true;
      if (with_ref) {
        os << "'" << runs.front().dir << "/timeseries.csv' every ::1 using 1:" << column(2, i, n)
           << " with lines lw 2 dt 2 lc rgb 'black' notitle";
        first = false;
      }
      for (std::size_t k = 0; k < runs.size(); ++k) {
        os << (first ? "" : ", ") << "'" << runs[k].dir << "/timeseries.csv' every ::1 using 1:"
           << column(kind, i, n) << " with lines lw 1.2 lc rgb '" << kColours[k % 6] << "' notitle";
        first = false;
      }
      os << "\nunset object 1\nset format y '% h'\nset ytics autofreq\n";
    }
  }
  os << "unset multiplot\n";
  return os.str();
}

}  // namespace

std::vector<std::string> plot_runs(const std::string& out_dir, const std::vector<SchemeRun>& runs, int n,
                                   double horizon, double zoom_time, const std::string& prefix) {
  fs::create_directories(out_dir);
  std::vector<std::string> files;
  const double lo = std::max(0.0, zoom_time - 0.1), hi = std::min(horizon, zoom_time + 0.4);
  struct Fig {
    const char* name;
    int kind;
    const char* ylabel;
    const char* title;
    bool ref;
  };
  const Fig figs[] = {{"tracking", 0, "q [rad]", "Joint tracking (inset: around the impact)", true},
                      {"errors", 3, "e [rad]", "Tracking errors e = q - q_d (inset: around the impact)", false},
                      {"torques", 4, "tau [N m]", "Control torques (inset: around the impact)", false}};
  for (const Fig& f : figs) {
    const std::string base = out_dir + "/" + prefix + f.name;
    run_gnuplot(base + ".gp", joint_figure(runs, n, f.kind, f.ylabel, f.title, horizon, lo, hi, f.ref), base + ".png");
    files.push_back(base + ".png");
  }
  return files;
}

std::vector<std::string> plot_run(const std::string& dir, const std::string& label, int n,
                                  const std::vector<double>& impacts, double horizon) {
  if (horizon <= 0.0) {
    // the last time in the series
    std::ifstream in(dir + "/timeseries.csv");
    std::string line, last;
    while (std::getline(in, line))
      if (!line.empty()) last = line;
    horizon = std::atof(last.c_str());
  }
  const double zoom = impacts.empty() ? 0.5 * horizon : impacts.front();
  return plot_runs(dir, {{label, dir}}, n, horizon, zoom);
}

std::string plot_mae_bars(const std::string& out_dir, const std::string& prefix) {
  const std::string base = out_dir + "/" + prefix + "mae_bars";
  std::ostringstream os;
  // compare.csv is long format; gnuplot's histogram wants one column per scheme, so the table is
  // pivoted in a small data block written here.
  std::ifstream in(out_dir + "/compare.csv");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> schemes;
  std::vector<std::vector<std::string>> mae;  // [scheme][joint]
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string scheme, joint, value;
    std::getline(ss, scheme, ',');
    std::getline(ss, joint, ',');
    std::getline(ss, value, ',');
    if (schemes.empty() || schemes.back() != scheme) {
      schemes.push_back(scheme);
      mae.emplace_back();
    }
    mae.back().push_back(value);
  }
  if (schemes.empty()) throw std::runtime_error(out_dir + "/compare.csv: no rows to plot");
  os << "$data << EOD\njoint";
  for (const auto& s : schemes) os << " " << s;
  os << "\n";
  for (std::size_t j = 0; j < mae.front().size(); ++j) {
    os << "J" << (j + 1);
    for (const auto& m : mae) os << " " << (j < m.size() ? m[j] : "0");
    os << "\n";
  }
  os << "EOD\nset style data histograms\nset style histogram clustered gap 1\nset style fill solid 0.85 border -1\n"
     << "set logscale y\nset format y '10^{%L}'\nset ylabel 'steady-state MAE [rad]'\nset grid ytics\n"
     << "set key top left\nset title 'Steady-state MAE per joint and scheme (log scale)'\n"
     << "plot for [k=2:" << schemes.size() + 1 << "] $data using k:xtic(1) title columnheader(k) lc rgb word('"
     << "#1f77b4 #d62728 #2ca02c #9467bd #ff7f0e #8c564b', k-1)\n";
  run_gnuplot(base + ".gp", os.str(), base + ".png");
  return base + ".png";
}

}  // namespace armtune::cli
