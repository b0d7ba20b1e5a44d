#include "armtune/config/range.hpp"

#include <cmath>

#include "armtune/config/format.hpp"

namespace armtune {

Range Range::any() { return Range{}; }
Range Range::open(double lo, double hi) { return Range{lo, hi, true, true}; }
Range Range::closed(double lo, double hi) { return Range{lo, hi, false, false}; }
Range Range::open_closed(double lo, double hi) { return Range{lo, hi, true, false}; }
Range Range::positive() { return Range{0.0, 1e308, true, false}; }
Range Range::non_negative() { return Range{0.0, 1e308, false, false}; }
Range Range::at_least(double lo) { return Range{lo, 1e308, false, false}; }

bool Range::contains(double x) const {
  if (!std::isfinite(x)) return false;
  const bool lo_ok = lo_open ? x > lo : x >= lo;
  const bool hi_ok = hi_open ? x < hi : x <= hi;
  return lo_ok && hi_ok;
}

std::string Range::describe() const {
  const bool no_lo = lo <= -1e307, no_hi = hi >= 1e307;
  if (no_lo && no_hi) return "a finite number";
  if (no_hi) return std::string(lo_open ? "> " : ">= ") + format_number(lo);
  if (no_lo) return std::string(hi_open ? "< " : "<= ") + format_number(hi);
  return std::string("in ") + (lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
         (hi_open ? ")" : "]");
}

}  // namespace armtune
