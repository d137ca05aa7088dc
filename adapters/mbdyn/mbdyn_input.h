// What pdsim reads of an MBDyn input file before starting MBDyn: the time step and the
// `external structural` socket force's settings, so that a mismatch with the scenario is
// refused with a message naming the file instead of surfacing as a deadlock or an MBDyn abort.
// A scanner, not a parser: comments stripped, statements split at `;`, arguments at `,`.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace pdsim::mbdyn {

struct ExternalForceSettings {
  bool found = false;
  bool create = false;           // `create, yes`: MBDyn is the socket server
  std::string path;              // `path, "..."` (as written)
  bool inet = false;             // `port, P` given
  std::string coupling = "loose";   // loose | tight | staggered | none | <n>
  bool send_after_predict = true;
  bool labels = false;
  std::string orientation = "orientation matrix";
  bool accelerations = false;
  bool reference_node = false;
  int nodes = -1;                // the node count, when written as a number
};

struct MbdynInput {
  std::string path;
  std::optional<double> time_step;  // unset when the expression is not understood
  std::string time_step_text;       // as written ("" when absent)
  std::optional<double> final_time; // unset for `forever` or an expression not understood
  bool derivatives_max_iterations = false;  // the keyword is present
  std::map<std::string, double> variables;  // `set: [const] real|integer NAME = number;`
  ExternalForceSettings force;
};

// Throws std::runtime_error "cannot read the MBDyn input `PATH`" when the file is unreadable.
MbdynInput scan_mbdyn_input(const std::string& path);
MbdynInput scan_mbdyn_text(const std::string& text, const std::string& path);

// Evaluates a number, a known variable or + - * / ( ) of those; nullopt otherwise.
std::optional<double> evaluate(const std::string& expr, const std::map<std::string, double>& vars);

}  // namespace pdsim::mbdyn
