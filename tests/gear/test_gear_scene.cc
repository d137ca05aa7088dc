// The gear pair's scene, generated from its description (the one source of truth): bodies,
// holes and poured fills; the cases a scenario makes (the baseline without particles, speed
// studies); masses and inertias from the geometry; the kinematics each body gets; checkpoints.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "adapters/gear/gear_geometry.h"
#include "adapters/gear/gear_scene.h"
#include "adapters/gear/gear_structure.h"
#include "control/case_list.h"
#include "coupling/scenario_io.h"
#include "dem/core/motion.h"
#include "dem/core/scene_setup.h"
#include "gear_fixture.h"
#include "model_restore.h"
#include "structure/registry.h"

namespace pdsim {
namespace {

constexpr double kPi = 3.14159265358979323846;

const std::string kHoles =
    "holes { radius: 0.0055 distance: 0.035 count: 4 first_angle: 0.3 "
    "fill { material: \"steel\" particle_radius: 0.0015 bulk_fraction: 0.7 seed: 3 } }";

Scenario scenario(const std::string& pinion_holes, const std::string& gear_holes,
                  const std::string& more = "", const std::string& extra = "",
                  const std::string& scene_extra = "") {
  return prepared_scenario(
      parse_scenario_text(
          test::gear_scenario(test::gear_text(pinion_holes, gear_holes, more), extra, scene_extra),
          "gear test"),
      "gear test");
}

TEST(GearScene, BodiesHolesAndFillsComeFromTheGear) {
  const Scenario s = scenario(kHoles, "");
  ASSERT_EQ(s.scene().body_size(), 2);
  const Body& pinion = s.scene().body(0);
  EXPECT_EQ(pinion.name(), "pinion");
  EXPECT_EQ(s.scene().body(1).name(), "gear");
  EXPECT_EQ(s.scene().body(1).cavity_size(), 0);
  ASSERT_EQ(pinion.cavity_size(), 4);
  for (int k = 0; k < 4; ++k) {
    const CylinderWall& c = pinion.cavity(k).cylinder();
    EXPECT_EQ(pinion.cavity(k).name(), "pinion.hole" + std::to_string(k));
    EXPECT_NEAR(c.center().x(), 0.035 * std::cos(0.3 + kPi / 2 * k), 1e-15);
    EXPECT_NEAR(c.center().y(), 0.035 * std::sin(0.3 + kPi / 2 * k), 1e-15);
    EXPECT_EQ(c.axis().z(), 1);
    EXPECT_EQ(c.radius(), 0.0055);
    EXPECT_EQ(c.length(), 0.02);
  }
  ASSERT_EQ(s.scene().particles_size(), 4);
  const GearHoles& holes = s.structure().gear().pinion().holes(0);
  const uint32_t capacity = hole_capacity(holes, 0.02);
  std::printf("a poured 5.5 mm hole holds %u grains of 1.5 mm (solid fraction %.3f of the hole)\n",
              capacity, capacity * 4.0 / 3.0 * std::pow(0.0015, 3) / (0.0055 * 0.0055 * 0.02));
  for (int k = 0; k < 4; ++k) {
    const ParticleSet& p = s.scene().particles(k);
    EXPECT_EQ(p.cavity(), "pinion.hole" + std::to_string(k));
    EXPECT_EQ(p.count(), static_cast<uint32_t>(std::lround(0.7 * capacity)));
    EXPECT_EQ(p.packing().seed(), 3u + k);
    EXPECT_TRUE(p.packing().poured().has_spin_axis());
  }
  // Generating again changes nothing (the scenario may be prepared several times).
  EXPECT_EQ(with_model_scene(s).SerializeAsString(), s.SerializeAsString());
}

TEST(GearScene, SolidFractionGivenSetsTheCount) {
  const Scenario s = scenario(
      "holes { radius: 0.0055 distance: 0.035 count: 2 fill { material: \"steel\" particle_radius: "
      "0.0015 "
      "bulk_fraction: 0.6 solid_fraction: 0.5 } }",
      "");
  const double grains =
      0.6 * 0.5 * kPi * 0.0055 * 0.0055 * 0.02 / (4.0 / 3.0 * kPi * std::pow(0.0015, 3));
  EXPECT_EQ(s.scene().particles(0).count(), static_cast<uint32_t>(std::lround(grains)));
}

// Mass and inertia of a steel disk of pitch radius and face width, minus the holes.
TEST(GearScene, MassAndInertiaFromTheGeometry) {
  const Scenario s = scenario(kHoles, "");
  const PairGeometry g = pair_geometry(s.structure().gear());
  const double rho = 7850, b = 0.02, r = 0.06, rh = 0.0055, d = 0.035;
  const double disk = rho * kPi * r * r * b, hole = rho * kPi * rh * rh * b;
  EXPECT_NEAR(g.pinion.mass, disk - 4 * hole, 1e-12);
  EXPECT_NEAR(g.pinion.inertia, 0.5 * disk * r * r - 4 * hole * (0.5 * rh * rh + d * d), 1e-15);
  EXPECT_NEAR(g.gear.inertia, 0.5 * disk * r * r, 1e-15);
  EXPECT_NEAR(g.pinion.base_radius, r * std::cos(20 * kPi / 180), 1e-15);
  EXPECT_NEAR(g.centre_distance, 0.12, 1e-15);
  // Full-depth teeth, 40/40, module 3 mm, 20 degrees: (2 sqrt(63^2 - 56.38^2) - 120 sin 20) / (pi 3
  // cos 20).
  const double rb = 60 * std::cos(20 * kPi / 180);
  const double eps = (2 * std::sqrt(63.0 * 63.0 - rb * rb) - 120 * std::sin(20 * kPi / 180)) /
                     (kPi * 3 * std::cos(20 * kPi / 180));
  EXPECT_NEAR(full_depth_contact_ratio(0.003, 20 * kPi / 180, 40, 40), eps, 1e-12);
  EXPECT_NEAR(eps, 1.7135, 1e-4);
}

// A pinion with filled holes gets one case without particles, last; with a speed study, one
// per speed. The baseline's holes stay empty with the filled case's particle time step.
TEST(GearScene, TheCaseWithoutParticlesComesWithTheScenario) {
  const Scenario s = scenario(kHoles, "");
  const std::vector<CaseSpec> cases = case_specs(s);
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_FALSE(cases[0].baseline);
  EXPECT_TRUE(cases[1].baseline);
  EXPECT_EQ(cases[1].label, "no particles");
  const Scenario with = case_scenario(s, 0), without = case_scenario(s, 1);
  EXPECT_EQ(with.scene().particles_size(), 4);
  EXPECT_EQ(without.scene().particles_size(), 0);
  EXPECT_EQ(without.scene().body(0).cavity_size(), 4);  // the same holes
  EXPECT_EQ(without.scene().time_step().absolute(), SceneSetup(with.scene()).time_step.dt);
  EXPECT_EQ(case_specs(scenario("", "", "", "", "time_step { absolute: 1e-6 }")).size(),
            1u);  // nothing to compare
}

TEST(GearScene, SpeedStudyHasABaselinePerSpeed) {
  const Scenario s = scenario(
      kHoles, "", "", "control { study { parameter: OPERATING_SPEED values: [500, 2000] } }");
  const std::vector<CaseSpec> cases = case_specs(s);
  ASSERT_EQ(cases.size(), 4u);
  EXPECT_EQ(cases[0].label, "speed 500");
  EXPECT_EQ(cases[2].label, "speed 500, no particles");
  EXPECT_EQ(cases[3].label, "speed 2000, no particles");
  EXPECT_EQ(case_scenario(s, 1).structure().gear().speed(), 2000);
  EXPECT_EQ(case_scenario(s, 3).structure().gear().speed(), 2000);
  EXPECT_EQ(case_scenario(s, 3).scene().particles_size(), 0);
}

TEST(GearScene, RadiusAndFillStudiesChangeTheHolesFill) {
  const Scenario r =
      scenario(kHoles, "", "", "control { study { parameter: PARTICLE_RADIUS values: [0.001] } }");
  const Scenario c = case_scenario(r, 0);
  EXPECT_EQ(c.structure().gear().pinion().holes(0).fill().particle_radius(), 0.001);
  EXPECT_EQ(c.scene().particles(0).radius(), 0.001);
  const Scenario f =
      scenario(kHoles, "", "", "control { study { parameter: FILL_FRACTION values: [0.9] } }");
  EXPECT_EQ(case_scenario(f, 0).scene().particles(0).count(),
            static_cast<uint32_t>(
                std::lround(0.9 * hole_capacity(f.structure().gear().pinion().holes(0), 0.02))));
}

// Each body's frame turns with its gear (the pinion counter-clockwise by theta_1, the gear
// clockwise by theta_2) about its centre, which moves along the line of action.
TEST(GearScene, KinematicsAreEachGearsRigidMotion) {
  const Scenario s = scenario(kHoles, "");
  GearStructure model(s);
  GearState st = model.state();
  st.q[0] = 0.01, st.q[1] = -0.02, st.q[2] = 1e-6, st.q[3] = -2e-6, st.v[0] = 3, st.v[3] = 0.1,
  st.t = 0.0123;
  model.set_state(st);
  const std::vector<BodyKinematics> k = model.kinematics();
  const double omega = 1000 * 2 * kPi / 60, a = 20 * kPi / 180;
  const double t1 = omega * 0.0123 + 0.01, t2 = omega * 0.0123 - 0.02;
  const Mat3d r1 = axis_angle({0, 0, 1}, t1), r2 = axis_angle({0, 0, 1}, -t2);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(k[0].rotation.m[i][j], r1.m[i][j], 1e-15);
      EXPECT_NEAR(k[1].rotation.m[i][j], r2.m[i][j], 1e-15);
    }
  EXPECT_NEAR(k[0].omega.z, omega + 3, 1e-12);
  EXPECT_NEAR(k[1].omega.z, -omega, 1e-12);
  EXPECT_NEAR(k[0].position.x, 1e-6 * std::sin(a), 1e-20);
  EXPECT_NEAR(k[0].position.y, 1e-6 * std::cos(a), 1e-20);
  EXPECT_NEAR(k[1].position.x, 0.12 - 2e-6 * std::sin(a), 1e-17);
  EXPECT_NEAR(k[1].velocity.y, 0.1 * std::cos(a), 1e-15);
  EXPECT_EQ(model.bodies()[0].scene_body, 0);
  EXPECT_EQ(model.bodies()[1].scene_body, 1);
}

// The wrench as the equations take it: moment about the axis in each gear's sense of turning,
// force along the line of action.
TEST(GearScene, WrenchEntersAsTorqueAndBearingForce) {
  GearStructure model(scenario(kHoles, ""));
  const double a = 20 * kPi / 180;
  std::vector<BodyWrench> w(2);
  w[0].force = {3, 4, 0};
  w[0].moment = {0, 0, 0.5};
  w[1].force = {-1, 2, 0};
  w[1].moment = {0, 0, 0.25};
  const GearLoads l = model.loads(w);
  EXPECT_EQ(l.moment1, 0.5);
  EXPECT_EQ(l.moment2, -0.25);
  EXPECT_NEAR(l.force1, 3 * std::sin(a) + 4 * std::cos(a), 1e-15);
  EXPECT_NEAR(l.force2, -std::sin(a) + 2 * std::cos(a), 1e-15);
}

TEST(GearScene, CheckpointContinuesBitForBit) {
  const Scenario s = scenario(
      kHoles, "",
      "transmission_error { order: 1 amplitude: 5e-6 } mesh { stiffness: 3e8 backlash: 1e-5 }");
  GearStructure a(s), b(s);
  std::vector<BodyWrench> w(2);
  w[0].moment = {0, 0, 0.01};
  for (int i = 0; i < 10; ++i) a.advance(1e-5, w);
  std::stringstream state;
  a.checkpoint(state);
  b.restore(state);
  for (int i = 0; i < 10; ++i) {
    a.advance(1e-5, w);
    b.advance(1e-5, w);
  }
  EXPECT_EQ(a.measured(), b.measured());
  EXPECT_EQ(a.energy().stored, b.energy().stored);
  std::stringstream foreign("pdsim-sdof-checkpoint-1");
  EXPECT_THROW(b.restore(foreign), std::runtime_error);
}

// The checkpoint layout restart files already hold: the header (magic and its NUL), the state,
// the last interval's loads, the transmission error's scale; restored, written back unchanged.
TEST(GearScene, CheckpointLayoutIsTheHeaderThenTheStateAndRefusesAForeignOne) {
  const Scenario s = scenario(kHoles, "", "transmission_error { order: 1 amplitude: 5e-6 }");
  GearStructure a(s), b(s);
  std::vector<BodyWrench> w(2);
  w[0].moment = {0, 0, 0.01};
  for (int i = 0; i < 10; ++i) a.advance(1e-5, w);
  a.set_excitation(1e-5, a.excitation().frequency);
  std::stringstream file;
  a.checkpoint(file);
  const std::string bytes = file.str();
  EXPECT_EQ(bytes.substr(0, 24), std::string("pdsim-gear-checkpoint-1", 24));
  EXPECT_EQ(bytes.size(), 24 + sizeof(GearState) + sizeof(GearLoads) + sizeof(double));
  double scale = 0;
  std::memcpy(&scale, bytes.data() + bytes.size() - sizeof scale, sizeof scale);
  EXPECT_EQ(scale, 2);
  b.restore(file);
  std::stringstream again;
  b.checkpoint(again);
  EXPECT_EQ(again.str(), bytes);
  EXPECT_EQ(test::restore_error(&b, std::string("pdsim-modal-checkpoint-1", 25)),
            "gear restore: not a gear checkpoint (expected header `pdsim-gear-checkpoint-1`)");
}

}  // namespace
}  // namespace pdsim
