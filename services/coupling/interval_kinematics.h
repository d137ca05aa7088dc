// The body motion the particle solver sees within one exchange interval [t_k, t_k+1]:
// * interpolated (SERIAL): cubic Hermite on position and velocity between the samples at k and
//   k+1, linear on acceleration; rotations as a cubic Hermite of the rotation vector of
//   R(t) R_k^T with the angular velocities as end slopes, angular acceleration linear;
// * extrapolated (PARALLEL): constant acceleration (and angular acceleration) from k.
// The Hermite velocity is not exactly the integral of the linear acceleration: positions and
// velocities match the structure at both ends, the acceleration the DEM feels is continuous.
#pragma once

#include "coupling/exchange.h"

namespace pdsim {

class IntervalKinematics : public KinematicsSource {
 public:
  static IntervalKinematics interpolated(const KinematicsSample& start, const KinematicsSample& end);
  static IntervalKinematics extrapolated(const KinematicsSample& start, double end_time);
  // The state `start` held constant (before the first interval, for priming the solver).
  static IntervalKinematics frozen(const KinematicsSample& start);

  BodyKinematics at(int body, double t) const override;
  double start_time() const { return start_.time; }
  double end_time() const { return end_time_; }

 private:
  enum class Mode { kInterpolate, kExtrapolate, kFrozen };
  IntervalKinematics(Mode mode, KinematicsSample start, KinematicsSample end, double end_time)
      : mode_(mode), start_(std::move(start)), end_(std::move(end)), end_time_(end_time) {}

  Mode mode_;
  KinematicsSample start_, end_;
  double end_time_;
};

// Rotation helpers (world frame): exp of a rotation vector, log of a rotation matrix.
Mat3d rotation_from_vector(const V3d& phi);
V3d rotation_vector(const Mat3d& r);
Mat3d multiply(const Mat3d& a, const Mat3d& b);
Mat3d transpose(const Mat3d& a);

}  // namespace pdsim
