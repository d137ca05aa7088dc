// The standalone run's files: CSV time series (written row by row, each row whole, so a stopped
// run keeps what it finished), summary.json and guard dumps (whole or absent). A write that
// fails throws FileWriteError naming the file and errno (files/file_errors.h).
#pragma once

#include <string>
#include <vector>

#include "dem/core/solver.h"
#include "files/append_file.h"

namespace pdsim {

class CsvWriter {
 public:
  CsvWriter(const std::string& path, const std::string& header);
  void row(const std::vector<double>& values);

 private:
  AppendFile file_;
};

void write_wrench_row(CsvWriter& csv, double t, const std::vector<BodyWrench>& mean);
void write_energy_row(CsvWriter& csv, double t, const EnergyLedger& l);
void write_probe_rows(CsvWriter& csv, double t, const ParticleSnapshot& s);
std::string wrench_header(size_t bodies);
std::string energy_header();
std::string probe_header();

void write_state_dump(const std::string& path, const ParticleSnapshot& s);
void write_summary(const std::string& path, const RunSummary& summary);  // protobuf JSON

}  // namespace pdsim
