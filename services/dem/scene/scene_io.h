// Reading scene files (protobuf text format, `.pbtxt`): syntax errors with file:line:column,
// then validation with one line per problem (field path, value, what to change).
#pragma once

#include <stdexcept>
#include <string>

#include "scene.pb.h"

namespace pdsim {

// A scene that cannot be read, parsed or run; what() is meant to be shown to the user as is.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The whole file at `path` (`kind`: "scene", "scenario"). Throws SceneError naming the path and
// the fix when it cannot be read or is a directory (which an ifstream reads as empty).
std::string read_input_file(const std::string& path, const std::string& kind);

// Parses text-format `text`. A syntax error or an unknown field throws SceneError
// "ORIGIN:LINE:COL: <protobuf's message>" (1-based line and column), one line per error.
// Does not validate.
Scene parse_scene_text(const std::string& text, const std::string& origin);

// Reads, parses and validates the scene file at `path`. Throws SceneError naming the path when
// the file cannot be read, as parse_scene_text does on syntax errors, and, when validation
// finds problems, with every problem on its own line: "PATH: field `F` = VALUE: what; fix".
// The returned scene has its axes and normals normalised, as scene.proto promises.
Scene load_scene_file(const std::string& path);

}  // namespace pdsim
