// The files of a coupled run, one format for the in-process runner and the DDS orchestrator:
// windows.csv (a row per finished window, each written whole at once: files/append_file.h) and
// summary.json (protobuf JSON). Writes that fail throw FileWriteError (files/file_errors.h).
#pragma once

#include <string>

#include "files/append_file.h"
#include "scenario.pb.h"

namespace pdsim {

// windows.csv, created with its header.
AppendFile open_window_table(const std::string& path);
void write_window_row(AppendFile& table, const WindowRecord& w);
// Written aside, synced and renamed (files/atomic_file.h): a reader, a crash or a full disk
// never sees half a file, and the last good one stays until the new one is whole.
void write_summary_json(const std::string& path, const ScenarioSummary& summary);
void write_cases_summary_json(const std::string& path, const CasesSummary& summary);

}  // namespace pdsim
