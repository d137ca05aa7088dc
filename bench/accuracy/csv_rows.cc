// CSV output of pdsim-speed-vs-error: missing numbers are empty fields, so that gnuplot and awk
// skip them; text fields lose their commas.
#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "bench/accuracy/sweep.h"

namespace pdsim::accuracy {

Values relative_difference(const Values& x, const Values& ref) {
  Values d;
  for (int q = 0; q < kQuantityCount; ++q)
    if (std::isfinite(x.q[q]) && std::isfinite(ref.q[q]) && ref.q[q] != 0)
      d.q[q] = (x.q[q] - ref.q[q]) / ref.q[q];
  return d;
}

double worst(const Values& err) {
  double w = kNaN;
  for (double e : err.q)
    if (std::isfinite(e)) w = std::isfinite(w) ? std::max(w, std::fabs(e)) : std::fabs(e);
  return w;
}

namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

std::string text(std::string s) {
  std::replace(s.begin(), s.end(), ',', ';');
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

FILE* open_or_throw(const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  return f;
}

}  // namespace

void write_rows_csv(const std::string& path, const std::vector<Row>& rows) {
  FILE* f = open_or_throw(path);
  std::fprintf(f, "case,config,family,role,backend,precision,normal,tangential,young_scale,"
                  "lsd_stiffness,steps_per_contact,dt_s,seed,wall_s,cpu_s,steps,status,reference");
  for (int q = 0; q < kQuantityCount; ++q) std::fprintf(f, ",%s", quantity_name(q));
  for (int q = 0; q < kQuantityCount; ++q) std::fprintf(f, ",err_%s", quantity_name(q));
  std::fprintf(f, ",max_abs_err\n");
  for (const Row& r : rows) {
    std::fprintf(f, "%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%d,%s,%s,%llu,%s,%s", r.case_name.c_str(),
                 r.config.c_str(), text(r.family).c_str(), r.role.c_str(), r.backend.c_str(),
                 r.precision.c_str(), r.normal.c_str(), r.tangential.c_str(),
                 num(r.young_scale).c_str(), num(r.lsd_stiffness).c_str(),
                 num(r.steps_per_contact).c_str(), num(r.dt).c_str(), r.seed,
                 num(r.wall_s).c_str(), num(r.cpu_s).c_str(), static_cast<unsigned long long>(r.steps),
                 text(r.status).c_str(), r.reference.c_str());
    for (double v : r.value.q) std::fprintf(f, ",%s", num(v).c_str());
    for (double e : r.error.q) std::fprintf(f, ",%s", num(e).c_str());
    std::fprintf(f, ",%s\n", num(worst(r.error)).c_str());
  }
  std::fclose(f);
}

void write_references_csv(const std::string& path, const std::vector<ReferenceRow>& refs) {
  FILE* f = open_or_throw(path);
  std::fprintf(f, "kind,case,config,versus");
  for (int q = 0; q < kQuantityCount; ++q) std::fprintf(f, ",%s", quantity_name(q));
  for (int q = 0; q < kQuantityCount; ++q) std::fprintf(f, ",diff_%s", quantity_name(q));
  std::fprintf(f, ",note\n");
  for (const ReferenceRow& r : refs) {
    std::fprintf(f, "%s,%s,%s,%s", r.kind.c_str(), r.case_name.c_str(), r.config.c_str(),
                 r.versus.c_str());
    for (double v : r.value.q) std::fprintf(f, ",%s", num(v).c_str());
    for (double d : r.difference.q) std::fprintf(f, ",%s", num(d).c_str());
    std::fprintf(f, ",%s\n", text(r.note).c_str());
  }
  std::fclose(f);
}

}  // namespace pdsim::accuracy
