#include "coxswain/core/params.hpp"

#include <sstream>
#include <stdexcept>

namespace coxswain {

std::string Range::describe() const {
  if (auto_ok) {
    Range plain = *this;
    plain.auto_ok = false;
    return plain.describe() + " or auto";
  }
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

void RangeCheck::number(const char* key, double& x, Range range, const char*, const char*) const {
  if (!range.contains(x)) {
    std::ostringstream os;
    os.precision(12);
    os << key << " must be " << range.describe() << " (got " << x << ")";
    throw std::invalid_argument(os.str());
  }
}

void RangeCheck::integer(const char* key, int& x, int lo, int hi, const char*) const {
  if (x < lo || x > hi)
    throw std::invalid_argument(std::string(key) + " must be an integer in [" + std::to_string(lo) +
                                ", " + std::to_string(hi) + "] (got " + std::to_string(x) + ")");
}

void RangeCheck::choice(const char* key, std::string& x, std::initializer_list<const char*> allowed,
                        const char*) const {
  std::string list;
  for (const char* a : allowed) {
    if (x == a) return;
    list += list.empty() ? a : std::string(", ") + a;
  }
  throw std::invalid_argument(std::string(key) + " must be one of: " + list + " (got '" + x + "')");
}

}  // namespace coxswain
