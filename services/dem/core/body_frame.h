// A body's motion as its particles feel it, for both backends: the body frame's fictitious
// accelerations (physics/frame.h) in body-frame components, from the body's world-frame
// kinematics at one instant.
#pragma once

#include "dem/core/kinematics.h"
#include "dem/physics/frame.h"

namespace pdsim {

template <class T>
FrameAcceleration<T> body_frame(const BodyKinematics& k, const V3d& gravity) {
  const Mat3d& r = k.rotation;
  FrameAcceleration<T> f;
  f.gravity_minus_origin = V3<T>(r.apply_transpose(gravity - k.acceleration));
  f.omega = V3<T>(r.apply_transpose(k.omega));
  f.alpha = V3<T>(r.apply_transpose(k.alpha));
  return f;
}

}  // namespace pdsim
