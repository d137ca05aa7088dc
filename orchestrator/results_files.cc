#include "results_files.h"

#include <google/protobuf/util/json_util.h>

#include <filesystem>
#include <stdexcept>

namespace pdsim::orchestrator {

ResultsFiles::ResultsFiles(const std::string& out_dir) : dir_(out_dir) {
  std::filesystem::create_directories(out_dir);
  windows_.open(out_dir + "/windows.csv");
  if (!windows_) throw std::runtime_error("cannot write `" + out_dir + "/windows.csv`; check --out");
  windows_.precision(10);
  windows_ << "window,t_start,t_end,frequency,excitation_amplitude,response_rms,response_amplitude,"
              "response_phase,response_mean,energy_in,structural_damping,damper_dissipation,"
              "normal_damping,tangential_damping,sliding_friction,rolling,damper_work,wall_work,"
              "structure_energy_change,particle_energy_change,balance_residual\n";
  windows_.flush();
}

void ResultsFiles::add_window(const WindowRecord& w) {
  const DamperDissipation& d = w.damper();
  windows_ << w.index() << ',' << w.t_start() << ',' << w.t_end() << ',' << w.frequency() << ','
           << w.excitation_amplitude() << ',' << w.response_rms() << ',' << w.response_amplitude() << ','
           << w.response_phase() << ',' << w.response_mean() << ',' << w.energy_in() << ','
           << w.structural_damping() << ',' << d.total() << ',' << d.normal_damping() << ','
           << d.tangential_damping() << ',' << d.sliding_friction() << ',' << d.rolling() << ','
           << w.damper_work() << ',' << w.wall_work() << ',' << w.structure_energy_change() << ','
           << w.particle_energy_change() << ',' << w.balance_residual() << '\n';
  windows_.flush();
}

void ResultsFiles::write_summary(const ScenarioSummary& summary) const {
  std::string json;
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.always_print_primitive_fields = true;
  if (!google::protobuf::util::MessageToJsonString(summary, &json, options).ok())
    throw std::runtime_error("summary.json: cannot serialise the summary");
  // Write then rename: a reader (or a crash) never sees half a file.
  const std::string tmp = dir_ + "/summary.json.tmp";
  {
    std::ofstream out(tmp);
    out << json << '\n';
    if (!out) throw std::runtime_error("cannot write `" + tmp + "`");
  }
  std::filesystem::rename(tmp, dir_ + "/summary.json");
}

}  // namespace pdsim::orchestrator
