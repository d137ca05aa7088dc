// A gnuplot string literal for the report's scripts (run_report.cc, gear_report.cc).
#pragma once

#include <string>

namespace pdsim::orchestrator {

// Single quotes (no backquote substitution or escapes inside), a quote doubled as gnuplot reads
// it, a line break (which would end the command) as a space: a case label is never gnuplot code.
inline std::string gnuplot_quoted(const std::string& text) {
  std::string out = "'";
  for (const char ch : text) {
    if (ch == '\'')
      out += "''";
    else if (ch == '\n' || ch == '\r')
      out += ' ';
    else
      out += ch;
  }
  return out + "'";
}

}  // namespace pdsim::orchestrator
