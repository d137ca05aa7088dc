// Body kinematics in the world frame: what the structure (or a prescribed motion) tells the
// particle solver at each instant.
#pragma once

#include "dem/physics/vec3.h"

namespace pdsim {

struct BodyKinematics {
  V3d position;      // m, body reference point
  V3d velocity;      // m/s
  V3d acceleration;  // m/s^2
  Mat3d rotation;    // body -> world
  V3d omega;         // rad/s, world frame
  V3d alpha;         // rad/s^2, world frame
};

class KinematicsSource {
 public:
  virtual ~KinematicsSource() = default;
  virtual BodyKinematics at(int body, double t) const = 0;
};

// Every body at rest at the origin (settling, tests).
class AtRest : public KinematicsSource {
 public:
  BodyKinematics at(int, double) const override { return {}; }
};

}  // namespace pdsim
