// The cavity's body frame: particles move relative to it, and its motion enters as fictitious
// accelerations (translation, Euler, centrifugal, Coriolis) and the body-frame gravity.
#pragma once

#include "dem/physics/vec3.h"

namespace pdsim {

// Body-frame components of the frame's motion at one instant.
template <class T>
struct FrameAcceleration {
  V3<T> gravity_minus_origin;  // m/s^2, g - a_origin
  V3<T> omega;                 // rad/s, body angular velocity
  V3<T> alpha;                 // rad/s^2, body angular acceleration
};

template <class T>
PDSIM_HD V3<T> frame_acceleration(const FrameAcceleration<T>& f, const V3<T>& r, const V3<T>& v) {
  return f.gravity_minus_origin - cross(f.alpha, r) - cross(f.omega, cross(f.omega, r)) -
         cross(f.omega, v) * T(2);
}

// Spin is stored relative to the frame, w = w_particle - omega (small numbers even on a fast gear):
// dw/dt = M/I - omega x w - alpha.
template <class T>
PDSIM_HD V3<T> frame_spin_acceleration(const FrameAcceleration<T>& f, const V3<T>& w) {
  return -cross(f.omega, w) - f.alpha;
}

}  // namespace pdsim
