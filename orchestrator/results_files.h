// The run directory, written as the run goes: windows.csv gains a row per finished window
// (whole, at once), summary.json is rewritten after each window (aside and renamed), so nothing
// finished is lost when a service dies or the disk fills. Same columns and JSON as the
// in-process runner (services/coupling). Writes that fail throw FileWriteError.
#pragma once

#include <string>

#include "files/append_file.h"
#include "scenario.pb.h"

namespace pdsim::orchestrator {

class ResultsFiles {
 public:
  explicit ResultsFiles(const std::string& out_dir);  // creates the directory
  void add_window(const WindowRecord& record);
  void write_summary(const ScenarioSummary& summary) const;
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  AppendFile windows_;
};

}  // namespace pdsim::orchestrator
