#include "dem/app/output_writers.h"

#include <google/protobuf/util/json_util.h>

#include <cstdio>
#include <stdexcept>

#include "files/atomic_file.h"

namespace pdsim {
namespace {

std::string csv_row(const std::vector<double>& values) {
  std::string row;
  char buf[32];
  for (size_t i = 0; i < values.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.10g", values[i]);
    row += (i ? "," : "");
    row += buf;
  }
  return row + '\n';
}

}  // namespace

CsvWriter::CsvWriter(const std::string& path, const std::string& header) : file_(path) { file_.write(header + '\n'); }

void CsvWriter::row(const std::vector<double>& values) { file_.write(csv_row(values)); }

std::string wrench_header(size_t bodies) {
  return bodies > 1 ? "t,body,fx,fy,fz,mx,my,mz" : "t,fx,fy,fz,mx,my,mz";
}

void write_wrench_row(CsvWriter& csv, double t, const std::vector<BodyWrench>& mean) {
  for (size_t b = 0; b < mean.size(); ++b) {
    const BodyWrench& w = mean[b];
    std::vector<double> row{t};
    if (mean.size() > 1) row.push_back(static_cast<double>(b));
    row.insert(row.end(), {w.force.x, w.force.y, w.force.z, w.moment.x, w.moment.y, w.moment.z});
    csv.row(row);
  }
}

std::string energy_header() {
  return "t,kinetic_translation,kinetic_rotation,potential_gravity,elastic,wall_work,"
         "normal_damping,tangential_damping,sliding_friction,rolling,tangential_stiffness,residual";
}

void write_energy_row(CsvWriter& csv, double t, const EnergyLedger& l) {
  csv.row({t, l.kinetic_translation(), l.kinetic_rotation(), l.potential_gravity(), l.elastic(),
           l.wall_work(), l.normal_damping(), l.tangential_damping(), l.sliding_friction(),
           l.rolling(), l.tangential_stiffness(), l.residual()});
}

std::string probe_header() { return "t,id,x,y,z,vx,vy,vz,wx,wy,wz"; }

void write_probe_rows(CsvWriter& csv, double t, const ParticleSnapshot& s) {
  for (size_t i = 0; i < s.position.size(); ++i) {
    if (!s.probe[i]) continue;
    const V3d &x = s.position[i], &v = s.velocity[i], &w = s.spin[i];
    csv.row({t, static_cast<double>(i), x.x, x.y, x.z, v.x, v.y, v.z, w.x, w.y, w.z});
  }
}

void write_state_dump(const std::string& path, const ParticleSnapshot& s) {
  std::string csv = "id,x,y,z,vx,vy,vz,wx,wy,wz,radius,cavity\n";
  for (size_t i = 0; i < s.position.size(); ++i) {
    const V3d &x = s.position[i], &v = s.velocity[i], &w = s.spin[i];
    csv += csv_row({static_cast<double>(i), x.x, x.y, x.z, v.x, v.y, v.z, w.x, w.y, w.z, s.radius[i],
                    static_cast<double>(s.cavity[i])});
  }
  write_file_atomically(path, csv);
}

void write_summary(const std::string& path, const RunSummary& summary) {
  std::string json;
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  if (!google::protobuf::util::MessageToJsonString(summary, &json, options).ok())
    throw std::logic_error(path + ": the summary does not serialise");
  write_file_atomically(path, json);  // a reader never sees half a summary
}

}  // namespace pdsim
