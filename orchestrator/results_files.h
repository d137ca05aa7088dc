// The run directory, written as the run goes: windows.csv gains a row per finished window
// (flushed), summary.json is rewritten after each window, so nothing finished is lost when a
// service dies. Same columns and JSON as the in-process runner (services/coupling).
#pragma once

#include <fstream>
#include <string>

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
  std::ofstream windows_;
};

}  // namespace pdsim::orchestrator
