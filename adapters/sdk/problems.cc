#include "adapters/sdk/problems.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace pdsim {
namespace {

// The rule's subject: the last component of the path ("structure.sdof.mass" -> "mass").
std::string leaf(const std::string& field) {
  const std::size_t dot = field.rfind('.');
  return dot == std::string::npos ? field : field.substr(dot + 1);
}

}  // namespace

std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char text[32];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, v);
    if (std::strtod(text, nullptr) == v) break;
  }
  std::string s = text;
  const std::size_t e = s.find('e');
  if (e == std::string::npos) return s;
  // A compact exponent (1e-6, not 1e-06), as a user writes it.
  std::string exponent = s.substr(e + 1);
  const bool negative = exponent[0] == '-';
  exponent.erase(0, exponent.find_first_not_of("+-0"));
  return s.substr(0, e + 1) + (negative ? "-" : "") + (exponent.empty() ? "0" : exponent);
}

std::string vector_text(const Vec3& v) {
  return "{ x: " + number_text(v.x()) + " y: " + number_text(v.y()) + " z: " + number_text(v.z()) +
         " }";
}

void ProblemList::add(const std::string& field, const std::string& value,
                      const std::string& message) {
  problems_.push_back({field, value, message});
}

bool ProblemList::finite(const std::string& field, double v, const std::string& fix) {
  if (std::isfinite(v)) return true;
  add(field, number_text(v), leaf(field) + " must be a finite number; " + fix);
  return false;
}

bool ProblemList::positive(const std::string& field, double v, const std::string& fix) {
  if (!finite(field, v, fix)) return false;
  if (v > 0) return true;
  add(field, number_text(v), leaf(field) + " must be > 0; " + fix);
  return false;
}

bool ProblemList::non_negative(const std::string& field, double v, const std::string& fix) {
  if (!finite(field, v, fix)) return false;
  if (v >= 0) return true;
  add(field, number_text(v), leaf(field) + " must be >= 0; " + fix);
  return false;
}

bool ProblemList::in_range(const std::string& field, double v, double lo, double hi,
                           const std::string& fix) {
  if (!finite(field, v, fix)) return false;
  if (v >= lo && v < hi) return true;
  add(field, number_text(v),
      leaf(field) + " must be in [" + number_text(lo) + ", " + number_text(hi) + "); " + fix);
  return false;
}

void ProblemList::append(const std::vector<SceneProblem>& problems, const std::string& prefix) {
  for (const SceneProblem& p : problems) problems_.push_back({prefix + p.field, p.value, p.message});
}

std::string problem_lines(const std::string& origin, const std::vector<SceneProblem>& problems) {
  std::string lines;
  for (const SceneProblem& p : problems) {
    if (!lines.empty()) lines += '\n';
    lines += origin + ": " + format_problem(p);
  }
  return lines;
}

}  // namespace pdsim
