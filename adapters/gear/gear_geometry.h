// The spur-gear pair's geometry (scenario.proto GearModel) with its defaults filled in: radii,
// centre distance, the line of action, the contact ratio of full-depth teeth, each gear's holes
// in its body frame, and each gear's mass and inertia (a disk of pitch radius and face width
// minus its holes, unless given).
#pragma once

#include <string>
#include <vector>

#include "dem/physics/vec3.h"
#include "scenario.pb.h"

namespace pdsim {

constexpr double kDefaultPressureAngle = 0.3490658503988659;  // 20 degrees
constexpr double kDefaultGearDensity = 7850;                  // steel, kg/m^3

// One hole of a gear, in the gear's body frame (origin on its axis, axis z).
struct HoleSite {
  V3d center;         // m, the hole's axis crosses the mid-plane here
  double radius = 0;  // m
  int group = 0;      // index into SpurGear.holes
};

struct WheelGeometry {
  std::string name;  // scene body
  unsigned teeth = 0;
  double pitch_radius = 0;  // m, module z / 2
  double base_radius = 0;   // m, pitch radius cos(pressure angle)
  double tip_radius = 0;    // m, pitch radius + module (full-depth teeth)
  double root_radius = 0;   // m, pitch radius - 1.25 module
  double mass = 0;          // kg
  double inertia = 0;       // kg m^2 about the axis
  std::vector<HoleSite> holes;
};

struct PairGeometry {
  double module = 0, pressure_angle = 0, face_width = 0, density = 0;
  WheelGeometry pinion, gear;
  double centre_distance = 0;  // m
  double contact_ratio = 0;    // the mesh's (given or full-depth)
  V3d line_of_action;          // unit, world frame: the direction the pinion pushes the gear
  V3d gear_centre;             // m, world frame (the pinion's is the origin)
};

// Body-frame positions of one entry of SpurGear.holes (count evenly spaced, or angles).
std::vector<HoleSite> hole_sites(const GearHoles& holes, int group);
// The contact ratio of full-depth teeth (addendum = module) of a pair.
double full_depth_contact_ratio(double module, double pressure_angle, unsigned z1, unsigned z2);
// Requires a scenario whose structure.gear has validated teeth, module and face width.
PairGeometry pair_geometry(const GearModel& model);
// The default scene body names.
std::string wheel_name(const SpurGear& wheel, bool pinion);

}  // namespace pdsim
