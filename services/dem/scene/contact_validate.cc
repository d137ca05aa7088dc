// Scene section `contact`: the contact laws (contact_laws.h) and their constants.
#include "dem/scene/contact_laws.h"
#include "dem/scene/scene_check.h"

namespace pdsim {
namespace {

constexpr Range kStiffnessRatio = Range::closed(0, 10);     // k_t / k_n
constexpr Range kViscosity = Range::closed(0, 1e6);         // N s/m

}  // namespace

void check_contact(SceneCheck* c) {
  const ContactModel& m = c->scene.contact();
  check_normal_law_fields(c, select_laws(m, &c->problems).normal);
  c->problems.within(
      "contact.tangential_stiffness_ratio", m.tangential_stiffness_ratio(), kStiffnessRatio,
      "give k_t/k_n, e.g. tangential_stiffness_ratio: 0.2857, or 0 for the default 2/7");
  c->problems.within("contact.coulomb_viscosity", m.coulomb_viscosity(), kViscosity,
                     "give gamma_t in N s/m, or 0 for the default (relaxation in t_c/10)");
}

}  // namespace pdsim
