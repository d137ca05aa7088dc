// cosim_compare_summaries A/summary.json B/summary.json [REL]: exit 0 when both runs have the
// same windows and every number of every window agrees to REL (default 1e-12) relative; else
// prints the first differences and exits 1. Used by the DDS-vs-in-process and isolation tests.
#include <google/protobuf/descriptor.h>
#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "scenario.pb.h"

namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;

bool load(const char* path, pdsim::ScenarioSummary* out) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  if (!in || !google::protobuf::util::JsonStringToMessage(text.str(), out).ok()) {
    std::fprintf(stderr, "cannot read the summary `%s`\n", path);
    return false;
  }
  return true;
}

// Every double (and integer) field, recursively; reports and counts the differences.
int compare(const Message& a, const Message& b, const std::string& path, double rel) {
  int differences = 0;
  const auto* d = a.GetDescriptor();
  const auto* ra = a.GetReflection();
  const auto* rb = b.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    const std::string name = path + f->name();
    if (f->is_repeated()) {  // a window's outputs and energy terms (gear)
      if (ra->FieldSize(a, f) != rb->FieldSize(b, f)) {
        std::printf("%s: %d vs %d entries\n", name.c_str(), ra->FieldSize(a, f), rb->FieldSize(b, f));
        ++differences;
        continue;
      }
      for (int k = 0; k < ra->FieldSize(a, f); ++k) {
        const std::string item = name + "[" + std::to_string(k) + "]";
        if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
          differences += compare(ra->GetRepeatedMessage(a, f, k), rb->GetRepeatedMessage(b, f, k), item + ".", rel);
        } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE) {
          const double x = ra->GetRepeatedDouble(a, f, k), y = rb->GetRepeatedDouble(b, f, k);
          if (!(std::abs(x - y) <= rel * std::max({std::abs(x), std::abs(y), 1e-300}))) {
            std::printf("%s: %.17g vs %.17g\n", item.c_str(), x, y);
            ++differences;
          }
        }
      }
      continue;
    }
    if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
      differences += compare(ra->GetMessage(a, f), rb->GetMessage(b, f), name + ".", rel);
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE) {
      const double x = ra->GetDouble(a, f), y = rb->GetDouble(b, f);
      const double scale = std::max({std::abs(x), std::abs(y), 1e-300});
      if (!(std::abs(x - y) <= rel * scale)) {
        std::printf("%s: %.17g vs %.17g (relative %.3g)\n", name.c_str(), x, y, std::abs(x - y) / scale);
        ++differences;
      }
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_UINT32) {
      if (ra->GetUInt32(a, f) != rb->GetUInt32(b, f)) {
        std::printf("%s: %u vs %u\n", name.c_str(), ra->GetUInt32(a, f), rb->GetUInt32(b, f));
        ++differences;
      }
    }
  }
  return differences;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) {
    std::fprintf(stderr, "usage: cosim_compare_summaries A.json B.json [REL]\n");
    return 2;
  }
  const double rel = argc == 4 ? std::stod(argv[3]) : 1e-12;
  pdsim::ScenarioSummary a, b;
  if (!load(argv[1], &a) || !load(argv[2], &b)) return 2;
  if (a.window_size() == 0 || a.window_size() != b.window_size()) {
    std::printf("windows: %d vs %d\n", a.window_size(), b.window_size());
    return 1;
  }
  int differences = 0;
  for (int w = 0; w < a.window_size(); ++w)
    differences += compare(a.window(w), b.window(w), "window[" + std::to_string(w) + "].", rel);
  differences += a.exchanges() != b.exchanges();
  std::printf("%d windows compared to %.0e relative: %d differences\n", a.window_size(), rel, differences);
  return differences == 0 ? 0 : 1;
}
