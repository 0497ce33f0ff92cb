#pragma once
// Numbers in messages: the one short form every warning and error text uses.
#include <cstdio>
#include <string>

namespace coxswain {

/// x with 4 significant digits, "%.4g" (e.g. 0.3, 12.8, 1.544e+04).
inline std::string short_number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}

}  // namespace coxswain
