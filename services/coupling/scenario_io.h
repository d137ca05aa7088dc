// Scenario files (protobuf text format): parse with file:line:column errors, validate with
// one line per problem (field path from the scenario root, value, what to change), in the
// style of the scene files (services/dem/scene/scene_io.h). Errors are SceneError.
#pragma once

#include <string>
#include <vector>

#include "dem/scene/scene_validate.h"
#include "scenario.pb.h"

namespace pdsim {

// Throws SceneError "ORIGIN:LINE:COL: message" on a syntax error or unknown field.
Scenario parse_scenario_text(const std::string& text, const std::string& origin);
// Every problem: the scene's (paths "scene.<field>"), the structure's (its model's
// validator), and those of coupling, control and services.
std::vector<SceneProblem> validate_scenario(const Scenario& scenario);
// Reads, parses, validates and normalises the scene's directions (as load_scene_file does).
// A relative structure.mbdyn.input_file is taken from the scenario file's directory.
Scenario load_scenario_file(const std::string& path);
// The scenario of case `case_index` of the file (control/case_list.h); throws SceneError when
// the file has fewer cases.
Scenario load_case_scenario(const std::string& path, uint32_t case_index);
// Validates and normalises a scenario built in code; throws SceneError naming `origin`.
Scenario prepared_scenario(Scenario scenario, const std::string& origin);
// The scenario with its outputs in a case's results directory (empty: unchanged), so that a
// structural model's own files (MBDyn's, by default under outputs.directory) are that case's,
// not one path that every case of a run overwrites.
Scenario in_results_dir(Scenario scenario, const std::string& results_dir);

}  // namespace pdsim
