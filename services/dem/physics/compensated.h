// Positions carried to twice the stored precision. A grain's step moves it by v dt, which in a
// stiff contact far from the body origin is below the position's resolution: at 60 mm a float
// holds 3.7e-9 m, a steel bead of 0.5 mm at 0.1 m/s moves 3.4e-9 m in a step of 3.4e-8 s. Each
// drift then rounded away 10-70% of the step's motion (measured on a spinning four-hole scene),
// a random walk of the positions that heated the contacts: the normal damping booked twice
// double's and the ledger missed by most of it. The drift keeps what the rounding drops (the
// low part, TwoSum) and adds it back on the next one: the stored position stays the rounding of
// the exact one, and no step's motion is lost.
#pragma once

#include <type_traits>

#include "dem/physics/vec3.h"

namespace pdsim {

// Float positions carry their low part; double ones need none (at 1 m from the origin a double
// holds 1.1e-16 m).
template <class T>
constexpr bool kCarriesLowPart = std::is_same_v<T, float>;

// hi + lo = a + b exactly (Knuth's TwoSum: no ordering of |a|, |b| needed; only additions, so
// fused multiply-adds do not change it).
template <class T>
PDSIM_HD void two_sum(T a, T b, T* hi, T* lo) {
  const T s = a + b;
  const T b_part = s - a;
  *lo = (a - (s - b_part)) + (b - b_part);
  *hi = s;
}

// *x += step, *low carrying what the rounding of *x leaves out.
template <class T>
PDSIM_HD void compensated_drift(V3<T>* x, V3<T>* low, const V3<T>& step) {
  two_sum(x->x, step.x + low->x, &x->x, &low->x);
  two_sum(x->y, step.y + low->y, &x->y, &low->y);
  two_sum(x->z, step.z + low->z, &x->z, &low->z);
}

// The offset a - b of two positions carried with their low parts, to a float's precision at the
// offset (1e-10 m for beads 1 mm apart), not at the positions: the high parts' difference is
// exact or rounds at the offset's scale, and the low parts bring back what the positions'
// roundings dropped.
template <class T>
PDSIM_HD V3<T> compensated_offset(const V3<T>& a, const V3<T>& a_low, const V3<T>& b, const V3<T>& b_low) {
  return (a - b) + (a_low - b_low);
}

// A pair's high parts within this factor of the squared reach may touch once the low parts are
// added (compensated_offset): those move the offset by at most sqrt(3) spacings of a float at the
// positions, within reach * 2^-10 while the positions are within 4700 reaches of the origin.
// Farther out a pair may touch by less than that spacing unseen, as without the low parts.
constexpr double kLowPartGate = 1 + 1.0 / 512;

}  // namespace pdsim
