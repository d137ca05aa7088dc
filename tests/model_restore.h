// A structural model's restore from raw bytes, for the tests that hand it a checkpoint written
// by hand or another model's: the refusal's message, or "" when it was accepted.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

#include "structure/structural_model.h"

namespace pdsim::test {

inline std::string restore_error(StructuralModel* model, const std::string& bytes) {
  std::stringstream in(bytes);
  try {
    model->restore(in);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace pdsim::test
