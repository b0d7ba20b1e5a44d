// Numeric checks of Theorem 1 / Corollary 1 (method.md §2.1, §8.1). See bounds.hpp.
#include "armtune/analysis/bounds.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "armtune/config/format.hpp"
#include "armtune/toolkit/random_streams.hpp"

namespace armtune {
namespace {

std::string num(double v) { return format_exact(v); }

void require_alpha_delta(const char* where, double alpha, double delta) {
  if (!(std::isfinite(alpha) && alpha > 0.0 && alpha < 1.0)) {
    throw std::invalid_argument(std::string(where) + ": alpha must be in (0, 1), got " +
                                num(alpha));
  }
  if (!(std::isfinite(delta) && delta > 0.0)) {
    throw std::invalid_argument(std::string(where) + ": delta must be finite and > 0, got " +
                                num(delta));
  }
}

// v^p − u^p for 0 ≤ u ≤ v, without cancellation.
double pow_difference(double u, double v, double p) {
  if (u == v) return 0.0;
  if (u == 0.0) return std::pow(v, p);
  return std::pow(u, p) * std::expm1(p * std::log1p((v - u) / u));
}

// φ_δ(t) − φ_δ(s) for 0 ≤ s ≤ t with [s, t] inside one piece (both ≤ δ or both ≥ δ).
double piece_increment(double s, double t, double alpha, double delta) {
  if (t <= delta) return pow_difference(s, t, 1.0 + alpha) / delta;
  return pow_difference(s, t, alpha);
}

// φ_δ(t) − φ_δ(s), s ≤ t, the segment lying in one region between the breakpoints −δ, 0, δ.
double segment_increment(double s, double t, double alpha, double delta) {
  if (s >= 0.0) return piece_increment(s, t, alpha, delta);
  // t ≤ 0: φ odd, so φ(t) − φ(s) = φ(−s) − φ(−t).
  return piece_increment(-t, -s, alpha, delta);
}

// |φ(x) − φ(y)| / |x − y| for x ≠ y.
double quotient(double x, double y, double alpha, double delta) {
  return std::fabs(bl_phi_increment(x, y, alpha, delta)) / std::fabs(y - x);
}

// Golden-section maximisation of f on [lo, hi]; returns the best evaluated point.
// Stops when the bracket is narrower than `width` or after `max_iter` steps.
template <class F>
std::pair<double, double> golden_max(F&& f, double lo, double hi, double width, int max_iter) {
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  double best_x = f1 >= f2 ? x1 : x2, best_f = std::max(f1, f2);
  for (int it = 0; it < max_iter && hi - lo > width; ++it) {
    if (f1 >= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - r * (hi - lo);
      f1 = f(x1);
      if (f1 > best_f) best_f = f1, best_x = x1;
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + r * (hi - lo);
      f2 = f(x2);
      if (f2 > best_f) best_f = f2, best_x = x2;
    }
  }
  // The last few doubles of the bracket, one by one: the Lipschitz quotient peaks at a kink
  // and falls steeply past it, so the final ulps matter.
  double x = lo;
  for (int k = 0; k < 64 && x <= hi; ++k, x = std::nextafter(x, hi + 1.0)) {
    const double fx = f(x);
    if (fx > best_f) best_f = fx, best_x = x;
    if (x == hi) break;
  }
  return {best_x, best_f};
}

// One-sided gaps of φ around c at distance eps.
double gap_at(double c, double eps, double alpha, double delta) {
  const double fc = bl_phi(c, alpha, delta);
  const double fl = bl_phi(c - eps, alpha, delta), fr = bl_phi(c + eps, alpha, delta);
  return std::max({std::fabs(fr - fl), std::fabs(fc - fl), std::fabs(fr - fc)});
}

// |φ'(c⁻) − φ'(c⁺)| from one-sided difference quotients at distance eps.
double derivative_jump_at(double c, double eps, double alpha, double delta, double* scale) {
  const double dl = quotient(c - eps, c, alpha, delta);
  const double dr = quotient(c, c + eps, alpha, delta);
  *scale = std::max(dl, dr);
  return std::fabs(dl - dr);
}

}  // namespace

double bl_phi(double x, double alpha, double delta) {
  const double ax = std::fabs(x);
  if (ax <= delta) return x * std::pow(ax, alpha) / delta;
  return std::copysign(std::pow(ax, alpha), x);
}

double bl_psi(double x, double alpha) {
  if (x == 0.0) return 0.0;
  return std::copysign(std::pow(std::fabs(x), alpha), x);
}

double bl_phi_increment(double x, double y, double alpha, double delta) {
  if (x == y) return 0.0;
  if (x > y) return -bl_phi_increment(y, x, alpha, delta);
  const double breaks[3] = {-delta, 0.0, delta};
  double sum = 0.0, s = x;
  for (double b : breaks) {
    if (b > s && b < y) {
      sum += segment_increment(s, b, alpha, delta);
      s = b;
    }
  }
  return sum + segment_increment(s, y, alpha, delta);
}

bool BoundCheck::theorem_holds() const {
  for (const char* name : {"continuous", "odd", "sign_preserving", "lipschitz_not_exceeded",
                           "lipschitz_attained", "error_not_exceeded", "error_attained"}) {
    const auto it = checks.find(name);
    if (it == checks.end() || !it->second) return false;
  }
  return true;
}

namespace {
// Outside this band x·|x|^α over the sampled range [−range·δ, range·δ] can overflow or
// underflow, so the check is run at δ = 1 and scaled (method.md §2.1: φ_δ(δu) = δ^α φ_1(u) and
// ψ(δu) = δ^α ψ(u) exactly, so errors scale by δ^α, difference quotients by δ^{α−1}, points by δ,
// and every verdict is the same as at δ = 1).
constexpr double kDirectDeltaMin = 1e-100, kDirectDeltaMax = 1e100;

BoundCheck scaled_check(double alpha, double delta, const BoundCheckSettings& s) {
  BoundCheck r = check_bounds(alpha, 1.0, s);
  const double e = std::pow(delta, alpha), q = std::pow(delta, alpha - 1.0);
  BoundCheck unit = r;
  r.delta = delta;
  r.lipschitz_bound = unit.lipschitz_bound * q;
  r.error_bound = unit.error_bound * e;
  r.lipschitz_numeric = unit.lipschitz_numeric * q;
  r.lipschitz_x = unit.lipschitz_x * delta;
  r.error_numeric = unit.error_numeric * e;
  r.error_x = unit.error_x * delta;
  r.largest_random_quotient = unit.largest_random_quotient * q;
  r.continuity_gap = unit.continuity_gap * e;
  r.derivative_jump = unit.derivative_jump * q;
  r.derivative_jump_at_zero = unit.derivative_jump_at_zero * q;
  return r;
}
}  // namespace

BoundCheck check_bounds(double alpha, double delta, const BoundCheckSettings& s) {
  require_alpha_delta("check_bounds", alpha, delta);
  if (delta < kDirectDeltaMin || delta > kDirectDeltaMax) return scaled_check(alpha, delta, s);
  if (s.samples < 101) {
    throw std::invalid_argument("BoundCheckSettings.samples must be >= 101, got " +
                                std::to_string(s.samples));
  }
  if (!(std::isfinite(s.range) && s.range >= 1.5)) {
    throw std::invalid_argument("BoundCheckSettings.range must be finite and >= 1.5, got " +
                                num(s.range));
  }
  if (!(s.pair_width > 0.0 && s.pair_width <= 1e-3)) {
    throw std::invalid_argument("BoundCheckSettings.pair_width must be in (0, 1e-3], got " +
                                num(s.pair_width));
  }
  if (!(s.exceed_tol > 0.0 && s.exceed_tol < 1.0) ||
      !(s.attained_tol > 0.0 && s.attained_tol < 1.0)) {
    throw std::invalid_argument("BoundCheckSettings.exceed_tol and attained_tol must be in (0, 1)");
  }
  if (s.random_points < 0) {
    throw std::invalid_argument("BoundCheckSettings.random_points must be >= 0");
  }

  BoundCheck out;
  out.alpha = alpha;
  out.delta = delta;
  out.lipschitz_bound = lipschitz_bound(alpha, delta);
  out.error_bound = error_bound(alpha, delta);

  const int n = s.samples;
  const double x0 = -s.range * delta, dx = 2.0 * s.range * delta / (n - 1);
  std::vector<double> grid(n);
  for (int i = 0; i < n; ++i) grid[i] = x0 + i * dx;

  bool sign_ok = bl_phi(0.0, alpha, delta) == 0.0;
  auto sign_matches = [&](double x) {
    const double f = bl_phi(x, alpha, delta);
    return (x > 0.0 && f > 0.0) || (x < 0.0 && f < 0.0) || (x == 0.0 && f == 0.0);
  };

  // Dense sampling: consecutive quotients and the error at each point.
  int iq = 0, ie = 0;
  double qmax = -1.0, emax = -1.0;
  for (int i = 0; i < n; ++i) {
    sign_ok = sign_ok && sign_matches(grid[i]);
    const double e = std::fabs(bl_phi(grid[i], alpha, delta) - bl_psi(grid[i], alpha));
    if (e > emax) emax = e, ie = i;
    if (i + 1 < n) {
      const double q = quotient(grid[i], grid[i + 1], alpha, delta);
      if (q > qmax) qmax = q, iq = i;
    }
  }

  // Refine the Lipschitz quotient: pairs (y − h, y), y in the bracket around the best pair.
  {
    const double lo = grid[std::max(iq - 1, 0)], hi = grid[std::min(iq + 2, n - 1)];
    const double h = s.pair_width * std::max({std::fabs(grid[iq]), std::fabs(grid[iq + 1]), dx});
    auto g = [&](double y) { return quotient(y - h, y, alpha, delta); };
    const double width =
        32.0 * std::numeric_limits<double>::epsilon() * std::max(std::fabs(lo), std::fabs(hi));
    const auto [y, q] = golden_max(g, lo, hi, width, 400);
    out.lipschitz_numeric = std::max(q, qmax);
    out.lipschitz_x = q >= qmax ? y : grid[iq + 1];
  }
  // Refine the error: a smooth maximum, so golden section to a tight tolerance suffices.
  {
    const double lo = grid[std::max(ie - 1, 0)], hi = grid[std::min(ie + 1, n - 1)];
    auto f = [&](double x) { return std::fabs(bl_phi(x, alpha, delta) - bl_psi(x, alpha)); };
    const double width = 1e-13 * std::max(std::fabs(lo), std::fabs(hi));
    const auto [x, e] = golden_max(f, lo, hi, width, 400);
    out.error_numeric = std::max(e, emax);
    out.error_x = e >= emax ? x : grid[ie];
  }

  // Random points and pairs: oddness, sign, Lipschitz inequality. Magnitudes log-uniform over
  // [1e-6 δ, 1e3 δ] so both pieces and the far tail are visited; pairs near and far.
  std::mt19937_64 rng(s.seed);
  auto random_x = [&] {
    const double mag = delta * std::pow(10.0, -6.0 + 9.0 * unit(rng));
    return unit(rng) < 0.5 ? -mag : mag;
  };
  bool odd_ok = true;
  double rq = 0.0;
  for (int k = 0; k < s.random_points; ++k) {
    const double x = random_x();
    const double f = bl_phi(x, alpha, delta), fm = bl_phi(-x, alpha, delta);
    odd_ok =
        odd_ok && std::fabs(f + fm) <= 4.0 * std::numeric_limits<double>::epsilon() * std::fabs(f);
    sign_ok = sign_ok && sign_matches(x) && sign_matches(-x);
    // A far pair and a near pair (relative width 1e-6 … 1e-1).
    const double y = random_x();
    if (y != x) rq = std::max(rq, quotient(x, y, alpha, delta));
    const double z = x + std::fabs(x) * std::pow(10.0, -6.0 + 5.0 * unit(rng));
    if (z != x) rq = std::max(rq, quotient(x, z, alpha, delta));
  }
  out.largest_random_quotient = rq;

  // Continuity at −δ, 0, δ: the one-sided gaps must shrink with ε (a jump would not) and be
  // negligible against φ's scale δ^α at ε = 1e-9 δ.
  const double phi_scale = std::pow(delta, alpha);
  bool cont_ok = true;
  for (double c : {-delta, 0.0, delta}) {
    const double g_big = gap_at(c, 1e-6 * delta, alpha, delta);
    const double g_small = gap_at(c, 1e-9 * delta, alpha, delta);
    out.continuity_gap = std::max(out.continuity_gap, g_small);
    cont_ok = cont_ok && g_small <= 1e-6 * phi_scale && g_small <= 1e-2 * g_big;
  }

  // Derivative continuity from one-sided quotients at ε = 1e-7 δ (their own error is
  // O(ε/δ), far below any real jump).
  const double deps = 1e-7 * delta, dscale = phi_scale / delta;
  double sc_p = 0.0, sc_m = 0.0, sc_0 = 0.0, sc_0_near = 0.0;
  const double jp = derivative_jump_at(delta, deps, alpha, delta, &sc_p);
  const double jm = derivative_jump_at(-delta, deps, alpha, delta, &sc_m);
  const double j0 = derivative_jump_at(0.0, deps, alpha, delta, &sc_0);
  // At 0 the one-sided quotients are ε^α/δ: equal on both sides and shrinking with ε.
  derivative_jump_at(0.0, 1e-3 * deps, alpha, delta, &sc_0_near);
  out.derivative_jump = std::max(jp, jm);
  out.derivative_jump_at_zero = j0;

  const double L = out.lipschitz_bound, E = out.error_bound;
  out.checks["continuous"] = cont_ok;
  out.checks["odd"] = odd_ok;
  out.checks["sign_preserving"] = sign_ok;
  out.checks["lipschitz_not_exceeded"] =
      out.lipschitz_numeric <= L * (1.0 + s.exceed_tol) && rq <= L * (1.0 + s.exceed_tol);
  out.checks["lipschitz_attained"] = out.lipschitz_numeric >= L * (1.0 - s.attained_tol);
  out.checks["error_not_exceeded"] = out.error_numeric <= E * (1.0 + s.exceed_tol);
  out.checks["error_attained"] = out.error_numeric >= E * (1.0 - s.attained_tol);
  out.checks["c1"] = jp <= 1e-5 * std::max(sc_p, dscale) && jm <= 1e-5 * std::max(sc_m, dscale);
  out.checks["c1_at_zero"] = j0 <= 1e-5 * dscale && sc_0_near < 0.9 * sc_0;
  return out;
}

bool delta_in_interval(const DeltaInterval& interval, double delta) {
  return interval.feasible && delta >= interval.lo && delta <= interval.hi;
}

std::vector<BoundTableRow> bound_table(const std::vector<double>& alphas,
                                       const std::vector<double>& deltas,
                                       const BoundCheckSettings& settings) {
  std::vector<BoundTableRow> rows;
  rows.reserve(alphas.size() * deltas.size());
  for (double a : alphas) {
    for (double d : deltas) {
      const BoundCheck c = check_bounds(a, d, settings);
      rows.push_back({a, d, c.lipschitz_bound, c.lipschitz_numeric, c.error_bound, c.error_numeric,
                      c.theorem_holds()});
    }
  }
  return rows;
}

std::string bound_table_csv(const std::vector<BoundTableRow>& rows) {
  std::ostringstream os;
  os << "alpha,delta,lipschitz_bound,lipschitz_numeric,error_bound,error_numeric,"
        "theorem_holds\n";
  for (const auto& r : rows) {
    os << num(r.alpha) << ',' << num(r.delta) << ',' << num(r.lipschitz_bound) << ','
       << num(r.lipschitz_numeric) << ',' << num(r.error_bound) << ',' << num(r.error_numeric)
       << ',' << (r.theorem_holds ? "true" : "false") << '\n';
  }
  return os.str();
}

std::string bound_table_markdown(const std::vector<BoundTableRow>& rows) {
  std::ostringstream os;
  os << "| α | δ | L(α,δ) | 1 − L_num/L | E(α,δ) | 1 − E_num/E | Theorem 1 |\n"
     << "|---|---|---|---|---|---|---|\n";
  char buf[256];
  for (const auto& r : rows) {
    std::snprintf(buf, sizeof buf, "| %g | %g | %.6g | %.2e | %.6g | %.2e | %s |\n", r.alpha,
                  r.delta, r.lipschitz_bound, 1.0 - r.lipschitz_numeric / r.lipschitz_bound,
                  r.error_bound, 1.0 - r.error_numeric / r.error_bound,
                  r.theorem_holds ? "holds" : "FAILS");
    os << buf;
  }
  return os.str();
}

SignalBoundCheck check_signal(double alpha, double delta, const std::vector<double>& e,
                              const SignalBoundCheckSettings& settings) {
  require_alpha_delta("check_signal", alpha, delta);
  if (settings.window < 1) {
    throw std::invalid_argument("SignalBoundCheckSettings.window must be >= 1, got " +
                                std::to_string(settings.window));
  }
  if (!(settings.exceed_tol > 0.0 && settings.exceed_tol < 1.0)) {
    throw std::invalid_argument("SignalBoundCheckSettings.exceed_tol must be in (0, 1)");
  }
  for (std::size_t k = 0; k < e.size(); ++k) {
    if (!std::isfinite(e[k])) {
      throw std::invalid_argument("check_signal: sample " + std::to_string(k) + " is not finite");
    }
  }
  SignalBoundCheck out;
  out.n = e.size();
  out.error_bound = error_bound(alpha, delta);
  out.lipschitz_bound = lipschitz_bound(alpha, delta);
  const std::size_t w = static_cast<std::size_t>(settings.window);
  for (std::size_t k = 0; k < e.size(); ++k) {
    const double err = std::fabs(bl_phi(e[k], alpha, delta) - bl_psi(e[k], alpha));
    if (err > out.max_error) out.max_error = err, out.max_error_index = k;
    for (std::size_t j = k + 1; j < e.size() && j <= k + w; ++j) {
      if (e[j] == e[k]) continue;
      const double q = quotient(e[k], e[j], alpha, delta);
      ++out.pairs;
      out.max_quotient_window = std::max(out.max_quotient_window, q);
      if (j == k + 1) out.max_quotient_consecutive = std::max(out.max_quotient_consecutive, q);
    }
  }
  out.error_within = out.max_error <= out.error_bound * (1.0 + settings.exceed_tol);
  out.lipschitz_within =
      out.max_quotient_window <= out.lipschitz_bound * (1.0 + settings.exceed_tol);
  return out;
}

}  // namespace armtune
