// printf-style formatting into a std::string (messages of any length).
#pragma once

#include <cstdarg>
#include <cstdio>
#include <string>

namespace pdsim {

__attribute__((format(printf, 1, 2))) inline std::string strf(const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  va_list copy;
  va_copy(copy, args);
  const int n = std::vsnprintf(nullptr, 0, fmt, copy);
  va_end(copy);
  std::string out(n > 0 ? static_cast<size_t>(n) : 0, '\0');
  std::vsnprintf(out.data(), out.size() + 1, fmt, args);
  va_end(args);
  return out;
}

// A number in messages and case labels: six significant digits ("0.5", "1.23457e-05").
inline std::string six_digits(double v) { return strf("%.6g", v); }

}  // namespace pdsim
