#include "coupling/window_files.h"

#include <google/protobuf/util/json_util.h>

#include <sstream>
#include <stdexcept>

#include "files/atomic_file.h"

namespace pdsim {

AppendFile open_window_table(const std::string& path) {
  AppendFile table(path);
  table.write("window,t_start,t_end,frequency,excitation_amplitude,response_rms,response_amplitude,"
         "response_phase,response_mean,energy_in,structural_damping,damper_dissipation,"
         "normal_damping,tangential_damping,sliding_friction,rolling,damper_work,wall_work,"
         "structure_energy_change,particle_energy_change,balance_residual,particle_residual\n");
  return table;
}

void write_window_row(AppendFile& table, const WindowRecord& w) {
  const DamperDissipation& d = w.damper();
  std::ostringstream out;
  out.precision(10);
  out << w.index() << ',' << w.t_start() << ',' << w.t_end() << ',' << w.frequency() << ','
      << w.excitation_amplitude() << ',' << w.response_rms() << ',' << w.response_amplitude() << ','
      << w.response_phase() << ',' << w.response_mean() << ',' << w.energy_in() << ','
      << w.structural_damping() << ',' << d.total() << ',' << d.normal_damping() << ','
      << d.tangential_damping() << ',' << d.sliding_friction() << ',' << d.rolling() << ','
      << w.damper_work() << ',' << w.wall_work() << ',' << w.structure_energy_change() << ','
      << w.particle_energy_change() << ',' << w.balance_residual() << ',' << w.particle_residual()
      << '\n';
  table.write(out.str());
}

namespace {

void write_json(const std::string& path, const google::protobuf::Message& message) {
  std::string json;
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.always_print_primitive_fields = true;
  if (!google::protobuf::util::MessageToJsonString(message, &json, options).ok())
    throw std::logic_error(path + ": cannot serialise the summary");
  write_file_atomically(path, json + '\n');
}

}  // namespace

void write_summary_json(const std::string& path, const ScenarioSummary& summary) { write_json(path, summary); }
void write_cases_summary_json(const std::string& path, const CasesSummary& summary) { write_json(path, summary); }

}  // namespace pdsim
