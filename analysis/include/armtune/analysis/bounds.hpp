// Numeric checks of Theorem 1 and Corollary 1 (method.md §2.1, §8.1).
//
// The closed forms come from the toolkit (armtune/toolkit/boundary_layer.hpp: lipschitz_bound,
// error_bound, corollary_interval → DeltaInterval). The mappings φ_δ(x) = |x|^α sat(x/δ) and
// ψ(x) = |x|^α sign(x) are evaluated here by this module's own code (not the controller's), so
// the checks are an independent look at the closed forms
//   L(α,δ) = (1+α) δ^{α−1}          (global Lipschitz constant of φ_δ)
//   E(α,δ) = α^α/(1+α)^{1+α} · δ^α  (sup_x |φ_δ(x) − ψ(x)|).
// Both are suprema that are attained (L only as a limit of pairs x, y → ±δ from inside the
// layer), so a numeric search must find them to within 1e-9 relative and never above them.
//
// Note on C¹ (method.md §9.3): φ_δ' jumps at |x| = δ from (1+α)δ^{α−1} (inside) to
// αδ^{α−1} (outside), a jump of δ^{α−1}; φ_δ is C¹ at 0 only. The `c1` check reports the
// measured derivative continuity at ±δ as it is (false) and is not part of Theorem 1's verdict.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "armtune/toolkit/boundary_layer.hpp"

namespace armtune {

// φ_δ(x) (method.md (2.4)). alpha in (0,1), delta > 0 (not validated here: hot-path helper).
double bl_phi(double x, double alpha, double delta);
// ψ(x) = |x|^α sign(x) (method.md (2.3)).
double bl_psi(double x, double alpha);
// φ_δ(y) − φ_δ(x) without cancellation: φ_δ is increasing and piecewise a power of |x|, so the
// difference is split at −δ, 0, δ and each same-sign piece is computed as
// u^p·expm1(p·log1p((v−u)/u)). Relative error a few ulps for any x, y.
double bl_phi_increment(double x, double y, double alpha, double delta);

struct BoundCheckSettings {
  // Dense grid: `samples` equally spaced points on [−range·δ, range·δ] (range ≥ 1.5 so both
  // kinks ±δ and the error peaks at ±α/(1+α)·δ lie well inside).
  int samples = 20001;  // ≥ 101
  double range = 4.0;   // in units of δ
  // Pair width used when refining the Lipschitz quotient: pairs (y − h, y) with
  // h = pair_width·|y|. The quotient of such a pair is at most (α/2)·pair_width below the
  // supremum, so 1e-10 keeps that deficit far below `attained_tol`.
  double pair_width = 1e-10;
  double exceed_tol = 1e-12;   // relative: a numeric sup above bound·(1 + exceed_tol) fails
  double attained_tol = 1e-9;  // relative: a numeric sup below bound·(1 − attained_tol) fails
  int random_points = 2000;    // random x (and pairs) for odd / sign / Lipschitz property
  std::uint64_t seed = 1;      // for the random points
};

struct BoundCheck {
  double alpha = 0.0;  // α
  double delta = 0.0;  // δ, units of x
  // Closed forms (method.md (2.6)–(2.7), from the toolkit).
  double lipschitz_bound = 0.0;  // L(α,δ)
  double error_bound = 0.0;      // E(α,δ)
  // Numeric suprema found by dense sampling + refinement.
  double lipschitz_numeric = 0.0;        // largest difference quotient found
  double lipschitz_x = 0.0;              // upper point y of that pair (→ ±δ)
  double error_numeric = 0.0;            // largest |φ_δ(x) − ψ(x)| found
  double error_x = 0.0;                  // where (→ ±α/(1+α)·δ)
  double largest_random_quotient = 0.0;  // over random pairs (must not exceed L)
  double continuity_gap = 0.0;           // largest one-sided gap at −δ, 0, δ (ε = 1e-9·δ)
  double derivative_jump = 0.0;  // |φ'(δ⁻) − φ'(δ⁺)|, numeric (closed form δ^{α−1})
  double derivative_jump_at_zero = 0.0;  // |φ'(0⁻) − φ'(0⁺)|, numeric (0)
  // name → verdict: continuous, odd, sign_preserving, lipschitz_not_exceeded,
  // lipschitz_attained, error_not_exceeded, error_attained, c1, c1_at_zero.
  std::map<std::string, bool> checks;
  // Theorem 1's claims hold numerically: the seven checks other than c1 and c1_at_zero
  // (those two are measured properties, not part of the theorem).
  bool theorem_holds() const;
};

// Numeric check of Theorem 1 at (α, δ). Throws std::invalid_argument (with the argument name
// and range) unless 0 < alpha < 1 and delta > 0, both finite, or if a setting is out of range.
BoundCheck check_bounds(double alpha, double delta, const BoundCheckSettings& settings = {});

// Corollary 1 (method.md (2.8)): the toolkit's corollary_interval(alpha, eps_max, lip_max) gives
// [lo, hi] and feasibility; this says whether a given δ lies in it (false when infeasible).
bool delta_in_interval(const DeltaInterval& interval, double delta);

// One row of the table over α and δ (method.md §8.1).
struct BoundTableRow {
  double alpha = 0.0;
  double delta = 0.0;
  double lipschitz_bound = 0.0;
  double lipschitz_numeric = 0.0;
  double error_bound = 0.0;
  double error_numeric = 0.0;
  bool theorem_holds = false;
};
// Every (α, δ) pair, α outer loop. Throws like check_bounds for any bad value.
std::vector<BoundTableRow> bound_table(const std::vector<double>& alphas,
                                       const std::vector<double>& deltas,
                                       const BoundCheckSettings& settings = {});
// Header line + one line per row, values with 17 significant digits.
std::string bound_table_csv(const std::vector<BoundTableRow>& rows);
// A GitHub-flavoured markdown table (relative gaps 1 − numeric/bound in scientific notation).
std::string bound_table_markdown(const std::vector<BoundTableRow>& rows);

// The same check along a recorded error signal (method.md §8.1), e.g. one joint's e(t_k), rad.
struct SignalBoundCheckSettings {
  // Difference quotients are taken between every pair (k, j), 0 < j − k ≤ window, whose
  // samples differ (consecutive pairs are window = 1). Pairs further apart have quotients
  // that are averages of nearer ones along a monotone stretch, so a short window suffices.
  int window = 8;             // ≥ 1
  double exceed_tol = 1e-12;  // relative, as in BoundCheckSettings
};
struct SignalBoundCheck {
  std::size_t n = 0;                      // samples
  double error_bound = 0.0;               // E(α,δ)
  double lipschitz_bound = 0.0;           // L(α,δ)
  double max_error = 0.0;                 // max_k |φ_δ(e_k) − ψ(e_k)|
  std::size_t max_error_index = 0;        // its k
  double max_quotient_consecutive = 0.0;  // max over distinct consecutive samples
  double max_quotient_window = 0.0;       // max over all pairs within the window
  std::size_t pairs = 0;                  // pairs with distinct values examined
  bool error_within = true;               // max_error ≤ E(1 + tol)
  bool lipschitz_within = true;           // max_quotient_window ≤ L(1 + tol)
};
// Throws std::invalid_argument for bad α, δ, window, or any non-finite sample.
SignalBoundCheck check_signal(double alpha, double delta, const std::vector<double>& e,
                              const SignalBoundCheckSettings& settings = {});

}  // namespace armtune
