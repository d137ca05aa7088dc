// Damping and resonance from a case's operating points: the half-power bandwidth of the FRF
// magnitude, a fit of an SDOF FRF, and the energy ratio at the peak point.
//
// The SDOF fit is linear: for a force F on a mass-spring-dashpot the dynamic stiffness
// Z = F / x = k - m w^2 + i c w, and x = -a / w^2 for an acceleration output, so each point's
// complex FRF gives Re Z and Im Z and least squares give k, m (from Re) and c (from Im), exact
// for a linear SDOF: f_n = sqrt(k/m) / 2 pi, zeta = c / (2 sqrt(k m)).
#pragma once

#include <string>
#include <vector>

#include "scenario.pb.h"

namespace pdsim {

// `output_unit` "m/s^2" (accelerance) or "m" (receptance); the fit is skipped (noted) for other
// outputs or an excitation that is not a force ("N").
Identification identify(const std::vector<OperatingPoint>& points, const std::string& excitation_unit,
                        const std::string& output_unit);

}  // namespace pdsim
