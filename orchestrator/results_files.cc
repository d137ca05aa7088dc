#include "results_files.h"

#include <filesystem>
#include <stdexcept>

#include "coupling/window_files.h"

namespace pdsim::orchestrator {

ResultsFiles::ResultsFiles(const std::string& out_dir) : dir_(out_dir) {
  std::filesystem::create_directories(out_dir);
  windows_.open(out_dir + "/windows.csv");
  if (!windows_) throw std::runtime_error("cannot write `" + out_dir + "/windows.csv`; check --out");
  windows_.precision(10);
  write_window_header(windows_);
}

void ResultsFiles::add_window(const WindowRecord& w) { write_window_row(windows_, w); }

void ResultsFiles::write_summary(const ScenarioSummary& summary) const {
  write_summary_json(dir_ + "/summary.json", summary);
}

}  // namespace pdsim::orchestrator
