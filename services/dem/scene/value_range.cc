#include "dem/scene/value_range.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace pdsim {

std::string Range::text() const {
  if (hi == kInf) return (lo_closed ? ">= " : "> ") + number_text(lo);
  return std::string("in ") + (lo_closed ? "[" : "(") + number_text(lo) + ", " + number_text(hi) +
         (hi_closed ? "]" : ")");
}

std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char text[32];
  // At least %g's 6 digits, so that 7800 stays 7800 rather than 7.8e+03.
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, v);
    if (std::strtod(text, nullptr) == v) break;
  }
  std::string s = text;
  const std::size_t e = s.find('e');
  if (e == std::string::npos) return s;
  std::string exponent = s.substr(e + 1);
  const bool negative = exponent[0] == '-';
  exponent.erase(0, exponent.find_first_not_of("+-0"));
  return s.substr(0, e + 1) + (negative ? "-" : "") + (exponent.empty() ? "0" : exponent);
}

std::string rounded_text(double v, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*g", digits, v);
  return number_text(std::strtod(text, nullptr));
}

}  // namespace pdsim
