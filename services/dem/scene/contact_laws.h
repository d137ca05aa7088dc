// The scene's side of the registered contact laws (physics/law_list.h): the name a scene gives
// each, the fields it reads, and its validation. The set-up (core/contact_table.cc) and the
// scene's rules (contact_, material_ and interaction_validate.cc) both ask here, so a law is
// accepted, named and checked in one place.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dem/physics/contact_law.h"
#include "dem/scene/problem_list.h"
#include "scene.pb.h"

namespace pdsim {

struct SceneCheck;

// One registered law as a scene names it.
struct LawEntry {
  int value = 0;                // its enumerator in scene.proto
  const char* name = "";        // e.g. "LSD"
  const char* parameters = "";  // the scene fields it reads
};
const std::vector<LawEntry>& normal_law_entries();
const std::vector<LawEntry>& tangential_law_entries();
const std::vector<LawEntry>& rolling_law_entries();
// "LSD or HERTZ": the names a scene may give, in the list's order.
std::string law_names(const std::vector<LawEntry>& laws);

// The laws `contact` selects; an unset field takes ContactConfig's default.
struct LawSelection {
  std::optional<NormalLaw> normal;  // empty: the value is not a registered law
  std::optional<TangentialLaw> tangential;
  std::optional<RollingLaw> rolling;
};
// A value no law is registered under is added to `problems`: the field, the value and the names
// to give, e.g. "field `contact.normal` = 7: unknown normal model; use LSD or HERTZ".
LawSelection select_laws(const ContactModel& contact, ProblemList* problems);
// The same for a rule that needs the laws; contact_validate.cc reports an unknown one.
LawSelection select_laws(const ContactModel& contact);

// A normal law's own rules (NormalRulesOf<law>::check): required when selected, checked when
// given. Each registered normal law's run in the list's order.
void check_normal_law_fields(SceneCheck* c, std::optional<NormalLaw> selected);
// Whether the selected law reads the materials' youngs_modulus and poisson_ratio.
bool uses_elastic_constants(std::optional<NormalLaw> selected);
// Whether the selected law reads the interaction pairs' rolling_friction.
bool reads_rolling_friction(std::optional<RollingLaw> selected);

}  // namespace pdsim
