// The start-up check of float's resolution (dem/core/precision_check.h): none on steel beads
// pressed on the holes of a disk spinning 60 mm from its axis and on the shipped scenes and
// scenarios; the warning's numbers and fix on a stiff bed at rest (0.15 m from the origin: its
// place does not matter) and on one in a wide drum.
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

// Steel beads of 0.5 mm at rest on the wall of a drum of 0.1 m radius, its axis along x.
Scene wide_drum() {
  return parse_scene_text(
      kSteel +
          "body { name: \"drum\" cavity { name: \"drum\" cylinder { axis { x: 1 } radius: 0.1 "
          "length: 0.01 } } }\n"
          "particles { name: \"b\" cavity: \"drum\" material: \"steel\" radius: 0.0005 " +
          bead_at(0, 0, -0.0995) + " }\ngravity { z: -9.81 }\nduration: 0.001\nprecision: FLOAT\n",
      "wide drum");
}

std::string scenario_path(const char* name) {
  return std::string(PDSIM_SOURCE_DIR) + "/scenarios/" + name + ".pbtxt";
}

void expect_has(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "`" << part << "` missing from: " << text;
}

// The contact geometry is taken from the hole's centre, 4 mm from the bead at most across the
// axis, not from the body origin 64 mm away: a float resolves 2^-31 m there, 0.21 of the overlap.
TEST(PrecisionCheck, SpinningHoleFarFromTheAxisIsWithinFloatsResolution) {
  const PrecisionCheck c = check_float_resolution(SceneSetup(spinning_hole()));
  EXPECT_DOUBLE_EQ(c.resolution, std::ldexp(1.0, -31));
  EXPECT_NEAR(c.span, 0.004, 1e-12);
  // Pressed by |g| + Omega^2 rho (rho: the hole's bounding box corner farthest from the axis,
  // (0.064, 0.004)) on the rigid wall (E* = E/(1-nu^2)): delta = (3 m a / (4 E* sqrt(r)))^(2/3).
  const double m = 7800 * 4.0 / 3.0 * M_PI * std::pow(0.0005, 3);
  const double a = 9.81 + 50.0 * 50.0 * std::hypot(0.064, 0.004);
  const double delta = std::pow(3 * m * a / (4 * 2.1e11 / 0.91 * std::sqrt(0.0005)), 2.0 / 3);
  EXPECT_NEAR(c.overlap, delta, 1e-6 * delta);
  EXPECT_NEAR(c.ratio, std::ldexp(1.0, -31) / delta, 1e-9);
  EXPECT_EQ(float_resolution_warning(c), "");
}

// A box's walls are planes along the axes: a grain's distance to one is its offset along the
// normal alone, and to a grain their offset, both the grains' own size wherever the box sits:
// 0.36 of the resting overlap, as for the same bed at the origin.
TEST(PrecisionCheck, BedFarFromTheOriginIsJudgedByItsGrainsNotItsPlace) {
  const PrecisionCheck c = check_float_resolution(SceneSetup(far_bed()));
  EXPECT_NEAR(c.span, 0.001, 1e-12);
  EXPECT_DOUBLE_EQ(c.resolution, std::ldexp(1.0, -33));
  const std::string w = float_resolution_warning(c);
  std::printf("%s\n", w.c_str());
  for (const char* part : {"in cavity `box`", "offsets of up to 0.001 m", "resolves 1.16e-10 m",
                           "0.36 times", "3.24e-10 m, steel on the wall resting under 1 g",
                           "the limit is 0.25", "damping and sliding", "precision: DOUBLE"})
    expect_has(w, part);
  EXPECT_EQ(w.find("normal damping"), std::string::npos) << w;
}

// Steel beads of 0.5 mm at rest in a drum of 0.1 m radius: across its axis the offsets reach
// 0.1 m, where a float resolves 7.45e-9 m, 23 times the resting overlap.
TEST(PrecisionCheck, StiffBedInAWideDrumLosesTheNormalDampingToo) {
  const PrecisionCheck c = check_float_resolution(SceneSetup(wide_drum()));
  const std::string w = float_resolution_warning(c);
  std::printf("%s\n", w.c_str());
  for (const char* part : {"in cavity `drum`", "offsets of up to 0.1 m", "resolves 7.45e-09 m",
                           "23 times", "3.24e-10 m, steel on the wall resting under 1 g",
                           "the limit is 0.25", "damping and sliding", "normal damping",
                           "precision: DOUBLE"})
    expect_has(w, part);
}

// The warning comes from a float solver only.
TEST(PrecisionCheck, OnlyAFloatSolverWarns) {
  Scene s = wide_drum();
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
                c.span, c.overlap, c.overlap_kind.c_str());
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
