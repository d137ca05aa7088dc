// The files of a coupled run, one format for the in-process runner and the DDS orchestrator:
// windows.csv (a row per finished window, flushed) and summary.json (protobuf JSON).
#pragma once

#include <ostream>
#include <string>

#include "scenario.pb.h"

namespace pdsim {

void write_window_header(std::ostream& out);
void write_window_row(std::ostream& out, const WindowRecord& w);  // flushes: nothing finished is lost
// Written aside and renamed, so a reader (or a crash) never sees half a file.
void write_summary_json(const std::string& path, const ScenarioSummary& summary);
void write_cases_summary_json(const std::string& path, const CasesSummary& summary);

}  // namespace pdsim
