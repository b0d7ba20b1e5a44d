// Progress lines on stderr: what runs, how far, an estimate of the time left. Only redraws
// on a terminal-friendly carriage return when stderr is a TTY; otherwise prints at most one
// line per 10 % so logs stay short.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace armtune::cli {

class Progress {
 public:
  explicit Progress(std::string what) : what_(std::move(what)), start_(clock::now()), tty_(isatty(2)) {}
  void update(double fraction) {
    const double el = elapsed();
    const int decile = static_cast<int>(fraction * 10);
    if (!tty_ && decile == last_decile_) return;
    last_decile_ = decile;
    const double eta = fraction > 1e-6 ? el * (1.0 - fraction) / fraction : 0.0;
    std::fprintf(stderr, "%s%s: %5.1f %%  elapsed %.1f s  left ~%.1f s%s", tty_ ? "\r" : "", what_.c_str(),
                 100.0 * fraction, el, eta, tty_ ? "   " : "\n");
    std::fflush(stderr);
  }
  void done(const std::string& summary = "") {
    std::fprintf(stderr, "%s%s: done in %.2f s%s%s\n", tty_ ? "\r" : "", what_.c_str(), elapsed(),
                 summary.empty() ? "" : ", ", summary.c_str());
  }
  double elapsed() const { return std::chrono::duration<double>(clock::now() - start_).count(); }

 private:
  using clock = std::chrono::steady_clock;
  std::string what_;
  clock::time_point start_;
  bool tty_;
  int last_decile_ = -1;
};

}  // namespace armtune::cli
