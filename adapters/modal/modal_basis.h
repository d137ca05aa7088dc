// The modes of a `modal` structure as numbers: natural frequency, damping, modal mass and the
// shape at the attachment, drive and measurement points, whether the scenario lists them
// (ModeList) or asks for a cantilever's (CantileverBeam, cantilever.h).
#pragma once

#include <vector>

#include "dem/physics/vec3.h"
#include "scenario.pb.h"

namespace pdsim {

// A mode's shape at a body's reference point, world frame, per unit modal coordinate.
struct ShapeAtBody {
  V3d translation;  // m
  V3d rotation;     // rad (rotation vector)
};

struct ModeData {
  double omega = 0;  // rad/s, undamped
  double zeta = 0;
  double mass = 1;                   // kg, modal mass
  std::vector<ShapeAtBody> at_body;  // per ModalModel.body
  double drive = 0;                  // shape at the drive point along the drive direction
  double measurement = 0;            // shape at the measurement point along the measured direction
};

constexpr int kDefaultCantileverModes = 3;

// From a model that validated cleanly.
std::vector<ModeData> modal_basis(const ModalModel& model);

}  // namespace pdsim
