// Number formatting shared by the commands' tables, reports and plot scripts.
#pragma once

#include <cstdio>
#include <string>

namespace armtune::cli {

// v in printf "%.<digits>g" (digits: significant digits, 1..17; nan / inf as printf writes them).
inline std::string format_g(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// v in printf "%.<digits>e" (digits after the point, 0..17).
inline std::string format_e(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*e", digits, v);
  return buf;
}

}  // namespace armtune::cli
