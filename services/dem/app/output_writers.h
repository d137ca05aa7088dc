// The standalone run's files: CSV time series (flushed row by row, so a stopped run keeps what
// it finished), summary.json, guard dumps.
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "dem/core/solver.h"

namespace pdsim {

class CsvWriter {
 public:
  CsvWriter(const std::string& path, const std::string& header);  // throws on failure
  void row(const std::vector<double>& values);

 private:
  std::ofstream out_;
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
