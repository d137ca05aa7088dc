// Prescribed body motion of a standalone scene: sums of sine translations plus a rotation
// angle theta(t) = rate t + A sin(2 pi f t + phase) about one fixed axis through the origin.
#pragma once

#include <vector>

#include "dem/core/kinematics.h"
#include "scene.pb.h"

namespace pdsim {

class PrescribedMotion : public KinematicsSource {
 public:
  explicit PrescribedMotion(const Scene& scene);  // throws SceneError for rotations on two axes
  BodyKinematics at(int body, double t) const override;
  // Largest speed of any point within `extent` of the origin, for the time-step estimate.
  double peak_speed(int body, double extent) const;

 private:
  struct BodyMotion {
    std::vector<SineTranslation> translations;
    V3d axis{0, 0, 1};
    double spin_rate = 0;
    std::vector<SineRotation> rotations;
  };
  std::vector<BodyMotion> bodies_;
};

Mat3d axis_angle(const V3d& axis, double angle);

}  // namespace pdsim
