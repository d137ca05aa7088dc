// The start-up check of float's position resolution (dem/core/precision_check.h): the warning's
// numbers and fix on the scenes where float cannot split the losses (steel beads pressed on the
// holes of a disk spinning 60 mm from its axis; a steel bed at rest 0.15 m from the origin), and
// none on the shipped scenes and scenarios.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "coupling/scenario_io.h"
#include "dem/core/format.h"
#include "dem/core/precision_check.h"
#include "dem/core/solver.h"
#include "dem/scene/scene_io.h"

namespace pdsim {
namespace {

const std::string kSteel =
    "material { name: \"steel\" density: 7800 youngs_modulus: 2.1e11 poisson_ratio: 0.3 }\n"
    "interaction { material_a: \"steel\" material_b: \"steel\" restitution: 0.7 friction: 0.3 }\n"
    "interaction { material_a: \"steel\" material_b: \"wall\" restitution: 0.7 friction: 0.3 }\n"
    "contact { normal: HERTZ tangential: MINDLIN }\n";

std::string bead_at(double x, double y, double z) {
  return strf("explicit { position { x: %.17g y: %.17g z: %.17g } }", x, y, z);
}

// One bead of 0.5 mm pressed on the outer wall of a hole 60 mm from the axis of a disk spinning
// at 50 rad/s (15.3 g there), as the parity test's scene.
Scene spinning_hole() {
  return parse_scene_text(
      kSteel +
          "body { name: \"disk\" motion { spin { axis { z: 1 } rate: 50 } } cavity { name: \"hole\" "
          "cylinder { center { x: 0.06 } axis { z: 1 } radius: 0.004 length: 0.004 } } }\n"
          "particles { name: \"b\" cavity: \"hole\" material: \"steel\" radius: 0.0005 " +
          bead_at(0.0635, 0, 0) + " }\ngravity { y: -9.81 }\nduration: 0.001\nprecision: FLOAT\n",
      "spinning hole");
}

// Steel beads of 0.5 mm at rest on the floor of a box 0.15 m above the origin.
Scene far_bed() {
  return parse_scene_text(
      kSteel +
          "body { name: \"box\" cavity { name: \"box\" box { center { z: 0.15 } half_extents { x: "
          "0.0035 y: 0.0035 z: 0.0035 } } } }\n"
          "particles { name: \"b\" cavity: \"box\" material: \"steel\" radius: 0.0005 " +
          bead_at(0, 0, 0.1470005) + " }\ngravity { z: -9.81 }\nduration: 0.001\nprecision: FLOAT\n",
      "far bed");
}

std::string scenario_path(const char* name) {
  return std::string(PDSIM_SOURCE_DIR) + "/scenarios/" + name + ".pbtxt";
}

void expect_has(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "`" << part << "` missing from: " << text;
}

TEST(PrecisionCheck, SpinningHoleFarFromTheAxisIsBelowFloatsResolution) {
  const PrecisionCheck c = check_float_resolution(SceneSetup(spinning_hole()));
  // 0.064 m (the hole's far side) lies in [2^-4, 2^-3): a float there resolves 2^-27 m.
  EXPECT_DOUBLE_EQ(c.resolution, std::ldexp(1.0, -27));
  EXPECT_NEAR(c.coordinate, 0.064, 1e-12);
  // Pressed by |g| + Omega^2 rho (rho: the hole's bounding box corner farthest from the axis,
  // (0.064, 0.004)) on the rigid wall (E* = E/(1-nu^2)): delta = (3 m a / (4 E* sqrt(r)))^(2/3).
  const double m = 7800 * 4.0 / 3.0 * M_PI * std::pow(0.0005, 3);
  const double a = 9.81 + 50.0 * 50.0 * std::hypot(0.064, 0.004);
  const double delta = std::pow(3 * m * a / (4 * 2.1e11 / 0.91 * std::sqrt(0.0005)), 2.0 / 3);
  EXPECT_NEAR(c.overlap, delta, 1e-6 * delta);
  const std::string w = float_resolution_warning(c);
  std::printf("%s\n", w.c_str());
  for (const char* part : {"cavity `hole` reaches 0.064 m", "resolves 7.45e-09 m", "3.44 times",
                           "2.17e-09 m, steel on the wall resting under 17.3 g", "the limit is 0.5",
                           "damping and sliding", "precision: DOUBLE", "the cavity cannot move"})
    expect_has(w, part);
  EXPECT_EQ(w.find("normal damping"), std::string::npos) << w;
}

TEST(PrecisionCheck, StiffBedFarFromTheOriginLosesTheNormalDampingToo) {
  const PrecisionCheck c = check_float_resolution(SceneSetup(far_bed()));
  const std::string w = float_resolution_warning(c);
  std::printf("%s\n", w.c_str());
  for (const char* part : {"cavity `box` reaches 0.153 m", "resolves 1.49e-08 m", "46 times",
                           "3.24e-10 m, steel on the wall resting under 1 g", "normal damping",
                           "precision: DOUBLE", "no placement helps"})
    expect_has(w, part);
}

// The warning comes from a float solver only.
TEST(PrecisionCheck, OnlyAFloatSolverWarns) {
  Scene s = far_bed();
  EXPECT_FALSE(precision_warning(*ParticleSolver::create(s, SolverOptions{})).empty());
  s.set_precision(DOUBLE);
  EXPECT_EQ(precision_warning(*ParticleSolver::create(s, SolverOptions{})), "");
}

// Run in float, none of them warns: PMB's soft LSD beds (0.34 at most, where float's wrench and
// power agree with double to 1e-6) and the Hertz impacts.
TEST(PrecisionCheck, ShippedScenesAndScenariosAreWithinFloatsResolution) {
  auto check = [](const char* name, Scene scene) {
    scene.set_precision(FLOAT);
    const PrecisionCheck c = check_float_resolution(SceneSetup(scene));
    std::printf("%s: %.3g (%.3g m at %.3g m against %.3g m, %s)\n", name, c.ratio, c.resolution,
                c.coordinate, c.overlap, c.overlap_kind.c_str());
    EXPECT_LE(c.ratio, kFloatResolutionLimit) << name;
    EXPECT_EQ(float_resolution_warning(c), "") << name;
  };
  for (const char* name : {"hertz-steel-bead", "pmb-cylinder"})
    check(name, load_scene_file(scenario_path(name)));
  for (const char* name : {"pmb-beam", "prescribed-cylinder", "saeki-horizontal-short",
                           "saeki-horizontal", "sdof-damper", "sdof-impact-damper", "sdof-linear"})
    check(name, load_case_scenario(scenario_path(name), 0).scene());
}

}  // namespace
}  // namespace pdsim
