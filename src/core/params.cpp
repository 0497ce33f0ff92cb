#include "coxswain/core/params.hpp"

#include <sstream>

namespace coxswain {

std::string Range::describe() const {
  std::ostringstream os;
  os.precision(12);
  const bool lo_inf = std::isinf(lo), hi_inf = std::isinf(hi);
  if (lo_inf && hi_inf) return "a finite number";
  if (hi_inf) {
    os << "a number " << (lo_open ? "> " : ">= ") << lo;
    return os.str();
  }
  if (lo_inf) {
    os << "a number " << (hi_open ? "< " : "<= ") << hi;
    return os.str();
  }
  os << "a number in " << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
  return os.str();
}

}  // namespace coxswain
