// Whether float positions resolve a scene's contacts: a float position at distance X from the
// body origin is a multiple of ulp(X) (3.7e-9 m at 60 mm), and so is every overlap computed from
// two of them; an overlap of a few resolution steps moves in whole steps and the contact forces,
// the Mindlin cap and the losses booked from them with it (docs/physics.md, "Float positions").
#pragma once

#include <string>

#include "dem/core/scene_setup.h"
#include "dem/core/solver.h"

namespace pdsim {

// The ratio of the position resolution to the smallest overlap that matters, measured against
// double on steel beads pressed on the holes of a spinning disk (Hertz-Mindlin): the split of the
// tangential loss between damping and sliding was 1.8% off at 0.33, 7.8% at 0.76, 13% at 1.6,
// 33% at 3.4, while the wall work, the normal damping and the mean wrench stayed within 0.3%; a
// steel bed at rest 0.15 m from the origin had its normal damping 12% off at 14.5 and 87% at 46.
// The shipped scenes sit at or below 0.34 (PMB's soft LSD beds, where float's wrench and power
// agree with double to 1e-6), so the warning starts at 0.5.
constexpr double kFloatResolutionLimit = 0.5;
// Past this the normal damping and the ledger go too.
constexpr double kFloatResolutionFailLimit = 10;

struct PrecisionCheck {
  double resolution = 0;  // m, ulp of a float at the largest coordinate of `cavity`
  double overlap = 0;     // m, the smallest overlap that matters there
  std::string overlap_kind;  // which: "resting under 15.3 g, steel on the wall", ...
  std::string cavity;
  double coordinate = 0;  // m, the largest |coordinate| of the cavity in the body frame
  double ratio = 0;       // resolution / overlap, the worst over the cavities
  double half_size = 0;   // m, the cavity's largest half size: the closest it can come to the origin
  bool spins = false;     // its body spins (about an axis through the origin: it cannot move)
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
