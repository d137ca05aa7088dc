// Every validation rule, fed one mistake at a time: the exact message a user reads (field path,
// value as written, what is wrong and how to fix it), and only that one message.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "dem/scene/scene_io.h"
#include "dem/scene/scene_validate.h"
#include "minimal_scene.h"

namespace pdsim {
namespace {

std::string all_lines(const std::vector<SceneProblem>& problems) {
  std::string lines;
  for (const SceneProblem& p : problems) lines += format_problem(p) + "\n";
  return lines;
}

class SceneErrors : public ::testing::Test {
 protected:
  // The one problem the test's change caused, as the user reads it.
  std::string only_problem() const {
    const std::vector<SceneProblem> problems = validate_scene(scene);
    EXPECT_EQ(problems.size(), 1u) << all_lines(problems);
    return problems.empty() ? "" : format_problem(problems.front());
  }

  ParticleSet& grains() { return *scene.mutable_particles(0); }
  Cavity& hole() { return *scene.mutable_body(0)->mutable_cavity(0); }

  void place(double x, double y, double z) {
    Vec3* p = grains().add_explicit_()->mutable_position();
    p->set_x(x);
    p->set_y(y);
    p->set_z(z);
  }

  void add_material(const std::string& name) {
    Material* m = scene.add_material();
    m->set_name(name);
    m->set_density(2500);
    m->set_youngs_modulus(6e10);
    m->set_poisson_ratio(0.2);
  }

  void add_pair(const std::string& a, const std::string& b) {
    InteractionPair* p = scene.add_interaction();
    p->set_material_a(a);
    p->set_material_b(b);
    p->set_restitution(0.8);
    p->set_friction(0.3);
  }

  Scene scene = parse_scene_text(kMinimalScene, "minimal");
};

TEST_F(SceneErrors, MinimalSceneHasNoProblems) {
  EXPECT_TRUE(validate_scene(scene).empty()) << all_lines(validate_scene(scene));
}

TEST_F(SceneErrors, EmptySceneNamesEachMissingSection) {
  scene = Scene();
  const std::vector<SceneProblem> problems = validate_scene(scene);
  ASSERT_EQ(problems.size(), 4u) << all_lines(problems);
  EXPECT_EQ(problems[0].field, "material");
  EXPECT_EQ(problems[1].field, "body");
  EXPECT_EQ(problems[2].field, "particles");
  EXPECT_EQ(format_problem(problems[3]),
            "field `duration` = 0: duration must be in (0, 10000]; give the simulated time in s, "
            "e.g. duration: 1");
}

// ---- Particle sets ---------------------------------------------------------------------------

TEST_F(SceneErrors, NegativeRadius) {
  grains().set_radius(-0.001);
  EXPECT_EQ(only_problem(),
            "field `particles[0].radius` = -0.001: radius must be in [1e-6, 1]; give the grain "
            "radius in metres, e.g. radius: 0.0015");
}

TEST_F(SceneErrors, NotANumberRadius) {
  grains().set_radius(std::nan(""));
  EXPECT_EQ(only_problem(),
            "field `particles[0].radius` = nan: radius must be a finite number in [1e-6, 1]; give "
            "the grain radius in metres, e.g. radius: 0.0015");
}

TEST_F(SceneErrors, RadiusAndRadiusRangeTogether) {
  grains().set_radius_min(0.001);
  grains().set_radius_max(0.002);
  EXPECT_EQ(only_problem(),
            "field `particles[0].radius` = 0.0015: give either radius or radius_min/radius_max, "
            "not both; remove one of them");
}

TEST_F(SceneErrors, RadiusRangeReversed) {
  grains().clear_radius();
  grains().set_radius_min(0.002);
  grains().set_radius_max(0.001);
  EXPECT_EQ(only_problem(),
            "field `particles[0].radius_max` = 0.001: radius_max must be >= radius_min (0.002); "
            "swap them or correct one");
}

TEST_F(SceneErrors, UnknownMaterialListsTheKnownOnes) {
  add_material("glass");
  grains().set_material("steeel");
  EXPECT_EQ(only_problem(),
            "field `particles[0].material` = \"steeel\": no material is named `steeel`; known "
            "materials: `steel`, `glass`");
}

TEST_F(SceneErrors, UnknownCavityListsTheKnownOnes) {
  grains().set_cavity("hoel");
  EXPECT_EQ(only_problem(),
            "field `particles[0].cavity` = \"hoel\": no cavity is named `hoel`; use one of: "
            "`hole`");
}

TEST_F(SceneErrors, NoAmount) {
  grains().clear_count();
  EXPECT_EQ(
      only_problem(),
      "field `particles[0].count` = (unset): a particle set needs an amount; give count: 100, "
      "fill_fraction: 0.3 or explicit { position { ... } } entries");
}

TEST_F(SceneErrors, CountAndExplicitTogether) {
  place(0, 0, 0);
  EXPECT_EQ(only_problem(),
            "field `particles[0].count` = 50: count and explicit entries exclude each other; "
            "remove count to place the 1 explicit particles, or remove the explicit entries");
}

TEST_F(SceneErrors, FillFractionOutOfRange) {
  grains().set_fill_fraction(0.7);
  EXPECT_EQ(only_problem(),
            "field `particles[0].fill_fraction` = 0.7: fill_fraction must be in (0, 0.6]; give the "
            "solid volume / cavity volume, e.g. fill_fraction: 0.3");
}

TEST_F(SceneErrors, ParticlesThatCannotFit) {
  // 400 grains of 1.41e-8 m^3 in a 6.28e-6 m^3 cylinder: 0.9 of its volume.
  grains().set_count(400);
  EXPECT_EQ(only_problem(),
            "field `particles[0].count` = 400: 400 particles of radius 0.0015 fill 0.9 of cavity "
            "`hole` (6.3e-6 m^3); a random packing fits at most 0.45: use fewer particles (at most "
            "200), a smaller radius or a bigger cavity");
}

TEST_F(SceneErrors, FillFractionThatCannotFit) {
  grains().set_fill_fraction(0.55);
  EXPECT_EQ(only_problem(),
            "field `particles[0].fill_fraction` = 0.55: fill_fraction 0.55 fills 0.55 of cavity "
            "`hole` (6.3e-6 m^3); a random packing fits at most 0.45: use fill_fraction <= 0.45 or a "
            "bigger cavity");
}

TEST_F(SceneErrors, SetsThatCannotFitTogether) {
  grains().set_count(160);  // 0.36 of the cavity each, 0.72 together
  *scene.add_particles() = grains();
  EXPECT_EQ(only_problem(),
            "field `particles[1].packing` = (shared cavity): together the random sets "
            "particles[0], particles[1] fill 0.72 of cavity `hole`; a random packing fits at most "
            "0.45: use fewer or smaller particles, or a bigger cavity");
}

TEST_F(SceneErrors, RandomPackingInAPlaneNeedsARegion) {
  hole().mutable_plane()->mutable_normal()->set_z(1);
  EXPECT_EQ(only_problem(),
            "field `particles[0].packing` = (no region): cavity `hole` is a plane, which is "
            "unbounded, so a random packing needs a region; give packing { region_min { ... } "
            "region_max { ... } }");
}

TEST_F(SceneErrors, ProbeBeyondTheCount) {
  grains().add_probes(49);
  grains().add_probes(50);
  EXPECT_EQ(only_problem(),
            "field `particles[0].probes[1]` = 50: probe index must be < 50 (the set's particle "
            "count; indices start at 0); use a smaller index or remove it");
}

// ---- Explicit placement ----------------------------------------------------------------------

TEST_F(SceneErrors, ExplicitParticleOutsideItsCavity) {
  grains().clear_count();
  place(0, 0, 0);
  place(0.009, 0, 0);  // 0.0085 is the farthest a 0.0015 grain fits from the axis
  EXPECT_EQ(only_problem(),
            "field `particles[0].explicit[1].position` = { x: 0.009 y: 0 z: 0 }: a particle of "
            "radius 0.0015 there is not inside cavity `hole` with its radius of clearance to every "
            "wall; move it inside (within { x: -0.01 y: -0.01 z: -0.01 } .. { x: 0.01 y: 0.01 z: "
            "0.01 }, at least 0.0015 from the walls) or make it smaller");
}

TEST_F(SceneErrors, ExplicitParticleTouchingTheWallIsInside) {
  grains().clear_count();
  place(0.0085, 0, 0.0085);
  EXPECT_TRUE(validate_scene(scene).empty()) << all_lines(validate_scene(scene));
}

TEST_F(SceneErrors, OverlappingExplicitParticles) {
  grains().clear_count();
  place(0, 0, 0);
  place(0.005, 0, 0);
  place(0.002, 0, 0);
  EXPECT_EQ(only_problem(),
            "field `particles[0].explicit[2].position` = { x: 0.002 y: 0 z: 0 }: overlaps "
            "particles[0].explicit[0] at { x: 0 y: 0 z: 0 }: the centres are 0.002 m apart, less "
            "than the radii's sum 0.003 m; move them at least 0.003 m apart");
}

TEST_F(SceneErrors, TouchingExplicitParticlesDoNotOverlap) {
  grains().clear_count();
  place(0, 0, 0);
  place(0.003, 0, 0);
  place(0, 0.003, 0);
  EXPECT_TRUE(validate_scene(scene).empty()) << all_lines(validate_scene(scene));
}

TEST_F(SceneErrors, OverlapsAcrossSetsInOneCavity) {
  grains().clear_count();
  place(0, 0, 0);
  ParticleSet* other = scene.add_particles();
  *other = grains();
  other->mutable_explicit_(0)->mutable_position()->set_z(0.001);
  EXPECT_EQ(only_problem(),
            "field `particles[1].explicit[0].position` = { x: 0 y: 0 z: 0.001 }: overlaps "
            "particles[0].explicit[0] at { x: 0 y: 0 z: 0 }: the centres are 0.001 m apart, less "
            "than the radii's sum 0.003 m; move them at least 0.003 m apart");
}

// ---- Materials and contact -------------------------------------------------------------------

TEST_F(SceneErrors, HertzNeedsYoungsModulus) {
  scene.mutable_material(0)->clear_youngs_modulus();
  EXPECT_EQ(only_problem(),
            "field `material[0].youngs_modulus` = 0: youngs_modulus must be in [1000, 1e13]; "
            "Hertz contact (contact.normal: HERTZ, the default) needs Young's modulus in Pa, e.g. "
            "youngs_modulus: 2.1e11, or set contact.normal: LSD");
}

TEST_F(SceneErrors, HertzPoissonRatioBelowAHalf) {
  scene.mutable_material(0)->set_poisson_ratio(0.5);
  EXPECT_EQ(only_problem(),
            "field `material[0].poisson_ratio` = 0.5: poisson_ratio must be in [0, 0.5); Hertz "
            "contact (contact.normal: HERTZ, the default) needs Poisson's ratio, e.g. "
            "poisson_ratio: 0.3");
}

TEST_F(SceneErrors, UnusedMaterialNeedsNoElasticConstants) {
  scene.add_material()->set_name("lead");
  scene.mutable_material(1)->set_density(11340);
  EXPECT_TRUE(validate_scene(scene).empty()) << all_lines(validate_scene(scene));
}

TEST_F(SceneErrors, LsdNeedsStiffness) {
  scene.mutable_contact()->set_normal(LSD);
  EXPECT_EQ(only_problem(),
            "field `contact.lsd_stiffness` = 0: contact.lsd_stiffness must be in [0.001, 1e12]; "
            "LSD contact needs the normal stiffness k_n in N/m, e.g. lsd_stiffness: 1e5");
}

TEST_F(SceneErrors, DuplicateMaterialName) {
  add_material("steel");
  EXPECT_EQ(only_problem(),
            "field `material[1].name` = \"steel\": `steel` is already the name of material[0]; "
            "give each material its own name");
}

TEST_F(SceneErrors, ValuesAreWrittenAsTyped) {
  scene.mutable_material(0)->set_density(-7.8e3);
  scene.mutable_time_step()->set_absolute(-1e-6);
  const std::vector<SceneProblem> problems = validate_scene(scene);
  ASSERT_EQ(problems.size(), 2u) << all_lines(problems);
  EXPECT_EQ(problems[0].value, "-7800");
  EXPECT_EQ(problems[1].value, "-1e-6");
}

TEST_F(SceneErrors, YoungScaleAboveOne) {
  scene.mutable_contact()->set_young_scale(2);
  EXPECT_EQ(only_problem(),
            "field `contact.young_scale` = 2: young_scale must be in [1e-6, 1] (0 or unset means "
            "1); give the softening factor, e.g. young_scale: 0.01");
}

// ---- Interaction pairs -----------------------------------------------------------------------

TEST_F(SceneErrors, MissingWallPair) {
  scene.mutable_interaction()->DeleteSubrange(1, 1);
  EXPECT_EQ(only_problem(),
            "field `interaction` = (no steel/wall entry): particles of `steel` (particles[0]) "
            "touch the rigid walls of cavity `hole`, but no interaction entry gives their "
            "coefficients; add interaction { material_a: \"steel\" material_b: \"wall\" "
            "restitution: 0.8 friction: 0.3 } with your values");
}

TEST_F(SceneErrors, MissingPairBetweenSetsSharingACavity) {
  add_material("glass");
  add_pair("glass", "glass");
  add_pair("glass", "wall");
  *scene.add_particles() = grains();
  scene.mutable_particles(1)->set_material("glass");
  scene.mutable_particles(1)->set_count(10);
  EXPECT_EQ(only_problem(),
            "field `interaction` = (no steel/glass entry): particles of `steel` (particles[0]) "
            "share cavity `hole` with particles[1] (`glass`), but no interaction entry gives their "
            "coefficients; add interaction { material_a: \"steel\" material_b: \"glass\" "
            "restitution: 0.8 friction: 0.3 } with your values");
}

TEST_F(SceneErrors, WallMaterialNeedsItsOwnPair) {
  add_material("glass");
  hole().set_wall_material("glass");
  EXPECT_EQ(only_problem(),
            "field `interaction` = (no steel/glass entry): particles of `steel` (particles[0]) "
            "touch the `glass` walls of cavity `hole`, but no interaction entry gives their "
            "coefficients; add interaction { material_a: \"steel\" material_b: \"glass\" "
            "restitution: 0.8 friction: 0.3 } with your values");
}

TEST_F(SceneErrors, ASingleParticleNeedsNoSelfPair) {
  grains().set_count(1);
  scene.mutable_interaction()->DeleteSubrange(0, 1);
  EXPECT_TRUE(validate_scene(scene).empty()) << all_lines(validate_scene(scene));
}

TEST_F(SceneErrors, DuplicatePairInEitherOrder) {
  add_pair("wall", "steel");
  EXPECT_EQ(only_problem(),
            "field `interaction[2]` = { material_a: \"wall\" material_b: \"steel\" }: the pair "
            "wall/steel is already given by interaction[1] (the order of a pair does not matter); "
            "keep one entry");
}

TEST_F(SceneErrors, PairWithUnknownMaterial) {
  scene.mutable_interaction(0)->set_material_b("stel");
  const std::vector<SceneProblem> problems = validate_scene(scene);
  ASSERT_EQ(problems.size(), 2u) << all_lines(problems);  // the typo, and steel/steel missing
  EXPECT_EQ(format_problem(problems[0]),
            "field `interaction[0].material_b` = \"stel\": no material is named `stel`; use one of "
            "the known materials: `steel`, or \"wall\" for the rigid wall");
}

TEST_F(SceneErrors, RestitutionOfZero) {
  scene.mutable_interaction(0)->clear_restitution();
  EXPECT_EQ(
      only_problem(),
      "field `interaction[0].restitution` = 0: restitution must be in [0.001, 1]; give the normal "
      "coefficient of restitution, e.g. restitution: 0.8 (0.001: a plastic impact)");
}

TEST_F(SceneErrors, RollingFrictionWithoutARollingModel) {
  scene.mutable_interaction(0)->set_rolling_friction(0.02);
  EXPECT_EQ(only_problem(),
            "field `interaction[0].rolling_friction` = 0.02: rolling_friction is given but "
            "contact.rolling is ROLLING_NONE, so it would be ignored; set contact.rolling: "
            "CONSTANT_TORQUE, or remove rolling_friction");
}

// ---- Bodies and cavities ---------------------------------------------------------------------

TEST_F(SceneErrors, MissingMotion) {
  scene.mutable_body(0)->clear_motion();
  EXPECT_EQ(only_problem(),
            "field `body[0].motion` = (unset): body `damper` has no motion; add motion { at_rest: "
            "true } for a body at rest, or a term such as motion { translation { axis { z: 1 } "
            "amplitude: 0.001 frequency: 30 } }");
}

TEST_F(SceneErrors, AtRestIsAMotion) {
  scene.mutable_body(0)->mutable_motion()->clear_translation();
  scene.mutable_body(0)->mutable_motion()->set_at_rest(true);
  EXPECT_TRUE(validate_scene(scene).empty()) << all_lines(validate_scene(scene));
}

TEST_F(SceneErrors, SineWithoutFrequency) {
  scene.mutable_body(0)->mutable_motion()->mutable_translation(0)->clear_frequency();
  EXPECT_EQ(only_problem(),
            "field `body[0].motion.translation[0].frequency` = 0: frequency must be in [0.001, "
            "100000]; give the frequency in Hz, e.g. frequency: 30");
}

TEST_F(SceneErrors, SineWithZeroAxis) {
  scene.mutable_body(0)->mutable_motion()->mutable_translation(0)->clear_axis();
  EXPECT_EQ(only_problem(),
            "field `body[0].motion.translation[0].axis` = { x: 0 y: 0 z: 0 }: axis must be "
            "non-zero; give the direction of the motion, e.g. axis { z: 1 }");
}

TEST_F(SceneErrors, CavityWithoutShape) {
  hole().clear_cylinder();
  EXPECT_EQ(only_problem(),
            "field `body[0].cavity[0]` = (no shape): a cavity needs one shape: plane, cylinder, "
            "box or sphere; add one, e.g. cylinder { axis { z: 1 } radius: 0.01 length: 0.02 }");
}

TEST_F(SceneErrors, CylinderRadiusMustBePositive) {
  hole().mutable_cylinder()->set_radius(-0.01);
  EXPECT_EQ(only_problem(),
            "field `body[0].cavity[0].cylinder.radius` = -0.01: cylinder.radius must be in [1e-5, "
            "10]; give the inner radius in m, e.g. radius: 0.01");
}

TEST_F(SceneErrors, CavityNamesAreUniqueAcrossBodies) {
  Body* other = scene.add_body();
  *other = scene.body(0);
  other->set_name("second");
  EXPECT_EQ(only_problem(),
            "field `body[1].cavity[0].name` = \"hole\": `hole` is already the name of "
            "body[0].cavity[0]; give each cavity its own name");
}

TEST_F(SceneErrors, UnknownWallMaterial) {
  hole().set_wall_material("brass");
  EXPECT_EQ(only_problem(),
            "field `body[0].cavity[0].wall_material` = \"brass\": no material is named `brass`; "
            "use one of the known materials: `steel`, or leave wall_material empty for a rigid "
            "wall");
}

// ---- Time step, guards, outputs, gravity -----------------------------------------------------

TEST_F(SceneErrors, FractionOfContactAboveOne) {
  scene.mutable_time_step()->set_fraction_of_contact(1.5);
  EXPECT_EQ(only_problem(),
            "field `time_step.fraction_of_contact` = 1.5: time_step.fraction_of_contact must be "
            "in [0.0001, 1]; give the step as a fraction of the shortest contact duration, e.g. "
            "fraction_of_contact: 0.02");
}

TEST_F(SceneErrors, OverlapGuardBelowOne) {
  scene.mutable_guards()->set_max_overlap_fraction(1);
  EXPECT_EQ(only_problem(),
            "field `guards.max_overlap_fraction` = 1: guards.max_overlap_fraction must be in [0, "
            "1); give the largest overlap as a fraction of the smaller radius, e.g. "
            "max_overlap_fraction: 0.1 (0: the default)");
}

TEST_F(SceneErrors, NegativeOutputInterval) {
  scene.mutable_outputs()->set_vtk_interval(-0.01);
  EXPECT_EQ(only_problem(),
            "field `outputs.vtk_interval` = -0.01: outputs.vtk_interval must be in [0, 10000]; "
            "give the interval in s (0: no snapshots)");
}

TEST_F(SceneErrors, InfiniteGravity) {
  scene.mutable_gravity()->set_z(-std::numeric_limits<double>::infinity());
  EXPECT_EQ(only_problem(),
            "field `gravity` = { x: 0 y: 0 z: -inf }: gravity must have finite components; give "
            "the gravity in m/s^2, e.g. gravity { z: -9.81 }");
}

// ---- Poured packings ---------------------------------------------------------------------------

TEST_F(SceneErrors, PouredAlongAZeroDirection) {
  grains().mutable_packing()->mutable_poured()->mutable_direction();
  EXPECT_EQ(only_problem(),
            "field `particles[0].packing.poured.direction` = { x: 0 y: 0 z: 0 }: "
            "packing.poured.direction must be non-zero; give the direction the grains fall along, "
            "e.g. direction { z: -1 }");
}

// A length normalising would overflow, on an explicit set too (it settles by the same packing).
TEST_F(SceneErrors, PouredAwayFromAHugeAxis) {
  grains().clear_count();
  place(0, 0, 0);
  grains().mutable_packing()->mutable_poured()->mutable_spin_axis()->set_z(1e300);
  EXPECT_EQ(only_problem(),
            "field `particles[0].packing.poured.spin_axis` = { x: 0 y: 0 z: 1e300 }: "
            "packing.poured.spin_axis must have a length in [1e-6, 1e6] (it has 1e300); give the "
            "axis the grains fall away "
            "from, e.g. spin_axis { z: 1 }");
}

TEST_F(SceneErrors, PouredWithoutAFieldOrGravity) {
  scene.clear_gravity();
  grains().mutable_packing()->mutable_poured();
  EXPECT_EQ(only_problem(),
            "field `particles[0].packing.poured` = { }: without gravity the grains need a field to "
            "fall along; give poured { direction { z: -1 } } or poured { spin_axis { z: 1 } }, or "
            "set the scene's gravity");
}

TEST_F(SceneErrors, PouredDenserThanARandomBed) {
  grains().set_count(1000);  // 1000 grains of 1.5 mm: 2.25 times the 20 mm cylinder's volume
  grains().mutable_packing()->mutable_poured();
  EXPECT_EQ(only_problem(),
            "field `particles[0].count` = 1000: the grains would fill 2.25 of cavity `hole`, more "
            "than a random bed holds (0.64); use fewer or smaller grains");
}

}  // namespace
}  // namespace pdsim
