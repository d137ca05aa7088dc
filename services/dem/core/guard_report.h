// What a tripped guard tells the user: one wording for every backend. A backend detects the
// hit (kind, value, partner); these functions turn it into the GuardEvent and its message.
#pragma once

#include <string>

#include "dem/core/guard_kind.h"
#include "dem/core/scene_setup.h"
#include "results.pb.h"

namespace pdsim {

const char* guard_name(GuardKind kind);

// The event for particle `particle` (scene order) of cavity `cavity` at `step`, `time`.
GuardEvent guard_event(const SceneSetup& setup, const GuardHit& hit, int particle, int cavity,
                       uint64_t step, double time);

}  // namespace pdsim
