// Checks a model's part of a scenario in the style of the scene validator
// (services/dem/scene/scene_validate.h): every failed rule is one SceneProblem naming the
// field path, the value as written, what is wrong and how to fix it.
#pragma once

#include <string>
#include <vector>

#include "dem/scene/scene_validate.h"
#include "scene.pb.h"

namespace pdsim {

// A double as a user would type it (shortest text that reads back as the same value).
std::string number_text(double v);
std::string vector_text(const Vec3& v);

class ProblemList {
 public:
  void add(const std::string& field, const std::string& value, const std::string& message);
  // Finite and > 0 / >= 0; `fix` says what to write, e.g. "give the mass in kg, e.g. mass: 2".
  bool positive(const std::string& field, double v, const std::string& fix);
  bool non_negative(const std::string& field, double v, const std::string& fix);
  // Finite and in [lo, hi).
  bool in_range(const std::string& field, double v, double lo, double hi, const std::string& fix);
  bool finite(const std::string& field, double v, const std::string& fix);
  // Appends another list's problems with `prefix` put before their field paths.
  void append(const std::vector<SceneProblem>& problems, const std::string& prefix);

  const std::vector<SceneProblem>& problems() const { return problems_; }
  std::vector<SceneProblem> take() { return std::move(problems_); }

 private:
  std::vector<SceneProblem> problems_;
};

// Every problem on its own line, prefixed with `origin` (a file path): "ORIGIN: field `F` = ...".
std::string problem_lines(const std::string& origin, const std::vector<SceneProblem>& problems);

}  // namespace pdsim
