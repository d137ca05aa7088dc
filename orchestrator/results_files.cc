#include "results_files.h"

#include <filesystem>
#include <stdexcept>

#include "coupling/window_files.h"

namespace pdsim::orchestrator {

namespace {
// The directory first: the table opens in it.
const std::string& created(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw FileWriteError(dir + "/windows.csv", ec.value());
  return dir;
}
}  // namespace

ResultsFiles::ResultsFiles(const std::string& out_dir)
    : dir_(created(out_dir)), windows_(open_window_table(out_dir + "/windows.csv")) {}

void ResultsFiles::add_window(const WindowRecord& w) { write_window_row(windows_, w); }

void ResultsFiles::write_summary(const ScenarioSummary& summary) const {
  write_summary_json(dir_ + "/summary.json", summary);
}

}  // namespace pdsim::orchestrator
