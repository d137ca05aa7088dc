// The set-up's side of each registered normal law (physics/law_list.h): the damping that
// delivers a restitution, and what the time step and the float check need of a pair. One
// specialisation of NormalSetupOf per law, in law_setup.cc.
#pragma once

#include "dem/physics/contact_law.h"

namespace pdsim {

// The law's damping (PairLaw::damping) that delivers restitution e under the no-tension rule,
// its textbook closed form, and the symbol the calibration notes give it ("zeta", "g").
double damping_for_restitution(NormalLaw law_kind, double e);
double closed_form_damping(NormalLaw law_kind, double e);
const char* damping_symbol(NormalLaw law_kind);

// Contact duration (s) of a pair of effective radius r_eff and mass m_eff meeting at speed v.
double contact_duration(NormalLaw law_kind, const PairLaw<double>& law, double r_eff, double m_eff,
                        double v);
// The deepest overlap (m) of an elastic impact at v (a damped impact goes less deep).
double impact_overlap(NormalLaw law_kind, const PairLaw<double>& law, double r_eff, double m_eff,
                      double v);
// The overlap (m) of a grain of mass m resting in the field a (force m a).
double resting_overlap(NormalLaw law_kind, const PairLaw<double>& law, double r_eff, double m,
                       double a);
// Whether the law reads the materials' elastic constants (E*, G*): the Rayleigh time of its
// grains is then reported beside the step.
bool elastic_law(NormalLaw law_kind);

}  // namespace pdsim
