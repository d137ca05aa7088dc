// Structural models by name: the scenario's `structure { <name> { ... } }` picks one. A new
// model is one class (with a static `validate` and a constructor from the scenario) plus one
// line in its .cc file:
//
//   PDSIM_REGISTER_STRUCTURAL_MODEL("sdof", SdofStructure)
//
// The name is the field name of the model's message in scenario.proto's `Structure.model`.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "adapters/sdk/structural_model.h"
#include "dem/scene/scene_validate.h"
#include "scenario.pb.h"

namespace pdsim {

struct StructuralModelEntry {
  std::string name;
  // Problems of the scenario as this model reads it (field paths from the scenario root).
  std::function<std::vector<SceneProblem>(const Scenario&)> validate;
  // Builds the model from a scenario that validated cleanly.
  std::function<std::unique_ptr<StructuralModel>(const Scenario&)> create;
};

class StructuralModelRegistry {
 public:
  static StructuralModelRegistry& instance();
  bool add(StructuralModelEntry entry);  // returns true (for the registration line's static)
  const StructuralModelEntry* find(const std::string& name) const;  // nullptr if unknown
  std::vector<std::string> names() const;                           // sorted

 private:
  std::vector<StructuralModelEntry> entries_;
};

// The scenario's model name ("sdof"), or "" when `structure` names none.
std::string structural_model_name(const Scenario& scenario);
// Problems of the `structure` section: unset, unknown to the registry, or the model's own.
std::vector<SceneProblem> validate_structure(const Scenario& scenario);
// Throws SceneError (every problem on a line) unless the structure validates.
std::unique_ptr<StructuralModel> create_structural_model(const Scenario& scenario);

}  // namespace pdsim

#define PDSIM_REGISTER_STRUCTURAL_MODEL(NAME, CLASS)                                       \
  namespace {                                                                              \
  [[maybe_unused]] const bool pdsim_registered_model_##CLASS =                             \
      ::pdsim::StructuralModelRegistry::instance().add(                                    \
          {NAME, &CLASS::validate, [](const ::pdsim::Scenario& s) {                        \
             return std::unique_ptr<::pdsim::StructuralModel>(std::make_unique<CLASS>(s)); \
           }});                                                                            \
  }
