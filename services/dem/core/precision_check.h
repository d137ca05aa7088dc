// Whether float resolves a scene's contacts. The contact geometry is taken from offsets to a
// wall's origin or to the partner, with the positions' low parts (compensated.h), so an overlap
// resolves to a float's spacing at the cavity's span (4.7e-10 m for a hole of 4 mm radius), not
// at its distance from the body origin; an overlap of a few spacings still moves in whole steps,
// and the forces and losses with it (docs/physics.md, "Float positions").
#pragma once

#include <string>

#include "dem/core/scene_setup.h"
#include "dem/core/solver.h"

namespace pdsim {

// The ratio of the resolution to the smallest overlap that matters. Measured against double on
// steel (Hertz-Mindlin): beads pressed on the walls of holes spinning 60 mm from the axis (ratio
// 0.21: every ledger entry, the wall work and the mean wrench within 0.9%), a bed of 1 mm beads
// at 20 g (0.03: within 0.9%), and one of 0.5 mm beads at rest under 1 g (0.36, near the origin
// or 0.15 m from it alike: the wall work, the normal damping and the mean wrench within 0.8%, the
// split of the tangential loss 6-10% off). The shipped scenes sit at 0.09 or below. The warning
// starts at 0.25.
constexpr double kFloatResolutionLimit = 0.25;
// Past this the normal damping and the ledger go too (measured when the geometry was taken from
// the positions themselves: 12% off at 14.5, 87% at 46).
constexpr double kFloatResolutionFailLimit = 10;

struct PrecisionCheck {
  double resolution = 0;  // m, the spacing of floats at `span`
  double overlap = 0;     // m, the smallest overlap that matters there
  std::string overlap_kind;  // which: "resting under 15.3 g, steel on the wall", ...
  std::string cavity;
  double span = 0;        // m, the largest offset from a wall's origin or a partner that enters a contact
  double ratio = 0;       // resolution / overlap, the worst over the cavities
};

// The worst cavity's ratio. The overlaps: an elastic impact at the characteristic speed and a
// grain resting under its weight in the body-frame field (gravity plus the centrifugal
// acceleration of the body's spin at the cavity's farthest point from the axis), of the
// smallest grain of each material on the wall and on a grain like it.
PrecisionCheck check_float_resolution(const SceneSetup& setup);

// Empty while check.ratio <= kFloatResolutionLimit, else the warning: the numbers, what they
// cost, and the fix.
std::string float_resolution_warning(const PrecisionCheck& check);

// The warning for a solver that runs in float ("" for double): what pdsim-dem logs at start-up
// and writes to summary.json, and the particle solver of a coupled run reports to `pdsim run`.
std::string precision_warning(const ParticleSolver& solver);

}  // namespace pdsim
