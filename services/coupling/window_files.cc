#include "coupling/window_files.h"

#include <google/protobuf/util/json_util.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace pdsim {

void write_window_header(std::ostream& out) {
  out << "window,t_start,t_end,frequency,excitation_amplitude,response_rms,response_amplitude,"
         "response_phase,response_mean,energy_in,structural_damping,damper_dissipation,"
         "normal_damping,tangential_damping,sliding_friction,rolling,damper_work,wall_work,"
         "structure_energy_change,particle_energy_change,balance_residual,particle_residual\n";
  out.flush();
}

void write_window_row(std::ostream& out, const WindowRecord& w) {
  const DamperDissipation& d = w.damper();
  out << w.index() << ',' << w.t_start() << ',' << w.t_end() << ',' << w.frequency() << ','
      << w.excitation_amplitude() << ',' << w.response_rms() << ',' << w.response_amplitude() << ','
      << w.response_phase() << ',' << w.response_mean() << ',' << w.energy_in() << ','
      << w.structural_damping() << ',' << d.total() << ',' << d.normal_damping() << ','
      << d.tangential_damping() << ',' << d.sliding_friction() << ',' << d.rolling() << ','
      << w.damper_work() << ',' << w.wall_work() << ',' << w.structure_energy_change() << ','
      << w.particle_energy_change() << ',' << w.balance_residual() << ',' << w.particle_residual()
      << '\n';
  out.flush();
}

namespace {

void write_json(const std::string& path, const google::protobuf::Message& message) {
  std::string json;
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.always_print_primitive_fields = true;
  if (!google::protobuf::util::MessageToJsonString(message, &json, options).ok())
    throw std::runtime_error(path + ": cannot serialise the summary");
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << json << '\n';
    if (!out) throw std::runtime_error("cannot write `" + tmp + "`; check the run directory");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename `" + tmp + "` to `" + path + "`");
}

}  // namespace

void write_summary_json(const std::string& path, const ScenarioSummary& summary) { write_json(path, summary); }
void write_cases_summary_json(const std::string& path, const CasesSummary& summary) { write_json(path, summary); }

}  // namespace pdsim
