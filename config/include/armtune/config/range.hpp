// An interval of allowed values, open or closed at each end, with the wording used in every
// validation message ("(0, 1)", "> 0", ">= 0").
#pragma once

#include <string>

namespace armtune {

struct Range {
  double lo = -1e308, hi = 1e308;
  bool lo_open = false, hi_open = false;
  static Range any();
  static Range open(double lo, double hi);
  static Range closed(double lo, double hi);
  static Range open_closed(double lo, double hi);  // (lo, hi]
  static Range positive();                         // (0, inf)
  static Range non_negative();                     // [0, inf)
  static Range at_least(double lo);
  bool contains(double x) const;  // false for a non-finite x
  std::string describe() const;   // e.g. "in (0, 1)", "> 0", ">= 0"
};

}  // namespace armtune
