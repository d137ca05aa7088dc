// What crosses between the structure and the particle solver at each exchange, indexed by
// scene body. Step k is the instant t_k = k * interval; a wrench sample labelled k+1 is the
// result of the interval [t_k, t_k+1] (as wire.proto's Wrench: "the interval ending at step").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dem/core/kinematics.h"
#include "dem/core/solver.h"
#include "results.pb.h"

namespace pdsim {

enum class CouplingSchemeKind {
  kSerial,    // structure over [t_k, t_k+1] first, then the DEM on interpolated kinematics
  kParallel,  // both at once: the DEM on kinematics extrapolated from t_k
};
std::string scheme_name(CouplingSchemeKind scheme);

struct KinematicsSample {
  uint64_t step = 0;
  double time = 0;                    // s
  std::vector<BodyKinematics> bodies; // per scene body, world frame
  uint32_t iteration = 0;             // > 0: the structure's n-th iterate of this step (wire.proto)
};

struct WrenchSample {
  uint64_t step = 0;                  // k+1 for the interval [t_k, t_k+1]
  double time = 0;                    // s, t_k+1
  std::vector<BodyWrench> mean;       // per scene body, impulse / interval
  std::vector<BodyWrench> end;        // per scene body, at t_k+1
  EnergyLedger losses;                // dissipation and wall work during the interval
  uint64_t dem_steps = 0;
  uint32_t iteration = 0;             // the kinematics iteration it answers
};

}  // namespace pdsim
