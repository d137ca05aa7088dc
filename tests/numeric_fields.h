// Every floating-point field of a message, reached by reflection, with the path a validator
// names it by: "particles[0].radius", "gravity.z", "interaction[1].restitution". For the tests
// that set each one to a hostile value (nan, inf, 1e300) and expect it refused.
#pragma once

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "dem/scene/scene_validate.h"

namespace pdsim::test {

struct NumericField {
  std::string path;
  std::function<void(google::protobuf::Message*, double)> set;  // on a copy of the root
};

// The double fields of `m` (a root) and of its sub-messages: every singular one (an unset
// sub-message is entered too, so its defaults are covered) and every element of a repeated one.
inline void collect_numeric_fields(
    const google::protobuf::Message& m, const std::string& prefix,
    const std::function<google::protobuf::Message*(google::protobuf::Message*)>& reach, int depth,
    std::vector<NumericField>* out) {
  using google::protobuf::FieldDescriptor;
  const google::protobuf::Descriptor* d = m.GetDescriptor();
  const google::protobuf::Reflection* r = m.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    const std::string path = prefix + f->name();
    if (f->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE) {
      if (!f->is_repeated()) {
        out->push_back({path, [reach, f](google::protobuf::Message* root, double v) {
                          google::protobuf::Message* at = reach(root);
                          at->GetReflection()->SetDouble(at, f, v);
                        }});
        continue;
      }
      for (int k = 0; k < r->FieldSize(m, f); ++k)
        out->push_back({path + "[" + std::to_string(k) + "]",
                        [reach, f, k](google::protobuf::Message* root, double v) {
                          google::protobuf::Message* at = reach(root);
                          at->GetReflection()->SetRepeatedDouble(at, f, k, v);
                        }});
      continue;
    }
    if (f->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE || depth > 6) continue;
    if (!f->is_repeated()) {
      const auto sub = [reach, f](google::protobuf::Message* root) {
        google::protobuf::Message* at = reach(root);
        return at->GetReflection()->MutableMessage(at, f);
      };
      collect_numeric_fields(r->GetMessage(m, f), path + ".", sub, depth + 1, out);
      continue;
    }
    for (int k = 0; k < r->FieldSize(m, f); ++k) {
      const auto sub = [reach, f, k](google::protobuf::Message* root) {
        google::protobuf::Message* at = reach(root);
        return at->GetReflection()->MutableRepeatedMessage(at, f, k);
      };
      collect_numeric_fields(r->GetRepeatedMessage(m, f, k), path + "[" + std::to_string(k) + "].",
                             sub, depth + 1, out);
    }
  }
}

inline std::vector<NumericField> numeric_fields(const google::protobuf::Message& root) {
  std::vector<NumericField> out;
  collect_numeric_fields(
      root, "", [](google::protobuf::Message* m) { return m; }, 0, &out);
  return out;
}

// The problem names the field: the path itself, or the vector (or sub-message) it is part of.
inline bool names_field(const std::string& problem_field, const std::string& path) {
  return problem_field == path || (path.size() > problem_field.size() &&
                                   path.compare(0, problem_field.size(), problem_field) == 0 &&
                                   path[problem_field.size()] == '.');
}

// Sets each numeric field of `base` (but those `skip` names) in turn to nan, +-inf and +-1e300
// and expects a problem of `validate` that names it. Returns how many settings were checked.
template <class Message>
int expect_hostile_values_refused(
    const Message& base, const std::function<std::vector<SceneProblem>(const Message&)>& validate,
    const std::function<bool(const std::string& path)>& skip = {}) {
  const double hostile[] = {std::nan(""), std::numeric_limits<double>::infinity(),
                            -std::numeric_limits<double>::infinity(), 1e300, -1e300};
  int checked = 0;
  for (const NumericField& f : numeric_fields(base)) {
    if (skip && skip(f.path)) continue;
    for (const double v : hostile) {
      Message m = base;
      f.set(&m, v);
      const std::vector<SceneProblem> problems = validate(m);
      bool named = false;
      std::string lines;
      for (const SceneProblem& p : problems) {
        named |= names_field(p.field, f.path);
        lines += format_problem(p) + "\n";
      }
      EXPECT_TRUE(named) << f.path << " = " << v << " is not refused by name:\n" << lines;
      ++checked;
    }
  }
  return checked;
}

}  // namespace pdsim::test
