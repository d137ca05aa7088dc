// The rules a scene must satisfy before a solver is built from it. Every rule that fails gives
// one problem naming the field, the value found and how to fix it, so a user can correct a
// whole file in one pass.
#pragma once

#include <string>
#include <vector>

#include "scene.pb.h"

namespace pdsim {

struct SceneProblem {
  std::string
      field;  // path in the scene, e.g. "particles[0].radius", "body[0].cavity[1].cylinder.radius"
  std::string
      value;  // the value as written ("-0.001", "\"steeel\"", "{ x: 0 y: 0 z: 0 }", "(unset)")
  std::string message;  // what is wrong; how to fix it
};

// All problems of the scene, in the order of the file's sections; empty when it can run.
std::vector<SceneProblem> validate_scene(const Scene& scene);

// "field `particles[0].radius` = -0.001: radius must be > 0; give the grain radius in metres,
// e.g. radius: 0.0015"
std::string format_problem(const SceneProblem& problem);

}  // namespace pdsim
