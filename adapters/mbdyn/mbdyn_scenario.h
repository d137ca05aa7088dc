// The scenario's `structure.mbdyn` as the adapter uses it: resolved paths, the node list it
// negotiates, and the validation rules (every problem names the field, the value and the fix).
#pragma once

#include <string>
#include <vector>

#include "dem/scene/scene_validate.h"
#include "scenario.pb.h"

namespace pdsim::mbdyn {

// The input file, absolute (load_scenario_file has anchored a relative one at the scenario's
// directory; one still relative is taken from the working directory).
std::string input_path(const MbdynModel& m);
// The socket: structure.mbdyn.socket_path, or the input's `path, "..."`; a relative one is
// relative to the input file's directory (MBDyn runs there).
std::string socket_path(const MbdynModel& m, const std::string& input_socket);
// MBDyn's output prefix, absolute.
std::string output_prefix(const Scenario& s);
// Damper nodes, then excitation nodes, then the measurement node; each label once.
std::vector<uint32_t> node_labels(const MbdynModel& m);

std::vector<SceneProblem> validate_mbdyn(const Scenario& s);

}  // namespace pdsim::mbdyn
