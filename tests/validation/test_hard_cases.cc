// Hard cases: the solver stays stable where DEM codes usually break, and refuses or stops
// clearly where it cannot go on.
//
//  * a dense static pile under gravity comes to rest and does not creep;
//  * stiff steel (E = 210 GPa) at the largest step the guard allows (10 steps per contact);
//  * shaking at 50 g with the default step rule;
//  * an unsafe step is refused with a message naming the field, the steps per contact and the fix;
//  * a strongly damped contact gets half its damping time at most, and a given step past it is
//    refused (unless allowed) with the damping time and the fix;
//  * initial overlaps and particles outside their cavity are reported by the scene validation;
//  * the escape, overlap and nan guards stop a run naming the guard, the particle and the step.
//
// Budget: about 4 s in Release on the 2-core machine, most of it the static pile.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "test_backend.h"
#include "dem/core/motion.h"
#include "dem/core/format.h"
#include "dem/core/solver.h"
#include "dem/core/time_step.h"
#include "dem/scene/scene_io.h"
#include "dem/scene/scene_validate.h"
#include "scene_builders.h"

namespace pdsim {
namespace {

using test::advance_steps;
using test::kinetic;
using test::mechanical;

constexpr double kG = 9.81;

std::string problems_text(const Scene& scene) {
  std::string out;
  for (const SceneProblem& p : validate_scene(scene)) out += format_problem(p) + "\n";
  return out;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// ---------------------------------------------------------------------------------------------
// A dense static pile: 200 grains dropped from the packing lattice into a box, friction 0.5.
// MINDLIN: a static pile needs the tangential spring (the history-free COULOMB law is viscous
// below its cap: such a pile still flows at mm/s after 0.8 s). Rolling resistance mu_r = 0.02:
// without it a grain on the flat floor rolls for ever (correct for the model; observed: 2 mm/s).

struct Mover {
  int particle = -1;
  double distance = 0;
};

Mover largest_move(const ParticleSnapshot& a, const ParticleSnapshot& b) {
  Mover m;
  for (size_t i = 0; i < a.position.size(); ++i) {
    const double d = norm(b.position[i] - a.position[i]);
    if (d > m.distance) m = {static_cast<int>(i), d};
  }
  return m;
}

std::string describe(const ParticleSnapshot& s, int i, double floor_z) {
  int touching = 0;
  for (size_t j = 0; j < s.position.size(); ++j)
    if (static_cast<int>(j) != i && norm(s.position[j] - s.position[i]) < s.radius[j] + s.radius[i]) ++touching;
  return strf("particle %d at height %.4g m above the floor, speed %.3g m/s, spin %.3g rad/s, %d grain contacts",
              i, s.position[i].z - floor_z, norm(s.velocity[i]), norm(s.spin[i]), touching);
}

// Rotational energy of the spin about the vertical (gravity along -z), J. A grain alone on the
// floor spinning about the vertical keeps that spin for ever: the laws have no twisting
// resistance (the rolling law resists only the spin normal to the contact normal), so it is
// reported, not counted as motion of the pile.
double twist_energy(const ParticleSnapshot& s, double density) {
  double e = 0;
  for (size_t i = 0; i < s.spin.size(); ++i)
    e += 0.5 * 0.4 * test::particle_mass(density, s.radius[i]) * s.radius[i] * s.radius[i] * s.spin[i].z * s.spin[i].z;
  return e;
}

TEST(HardCases, DenseStaticPileComesToRestAndDoesNotCreep) {
  const double r = 0.002;
  const int count = 200;
  const std::string text =
      test::steel_material() + test::steel_pairs(0.3, 0.5, 0.02) +
      test::box_body(0.015, 0.015, 0.025, "at_rest: true") +
      strf("particles { name: \"pile\" cavity: \"box\" material: \"steel\" radius: %.17g "
           "count: %d packing { seed: 3 } }\n", r, count) +
      // E = 6.3 MPa: overlaps at the bottom of the bed ~2% of the radius; long contacts.
      "contact { normal: HERTZ tangential: MINDLIN rolling: CONSTANT_TORQUE young_scale: 3e-5 }\n"
      "gravity { z: -9.81 }\nduration: 1\n";
  const Scene scene = test::scene_from_text(text);
  ASSERT_EQ(problems_text(scene), "");
  auto solver = test::make_solver(scene);
  const AtRest rest;
  const double floor_z = -0.025;
  const double mass = count * test::particle_mass(7800, r);

  // Settle in chunks of 0.01 s until the kinetic energy (translation, and rotation but for the
  // spin about the vertical) is below 1e-9 of m g h (h: the bed's top above the floor), at most 1 s.
  const uint64_t chunk = static_cast<uint64_t>(std::llround(0.01 / solver->dt()));
  double ke = 0, mgh = 0, twist = 0;
  bool at_rest = false;
  while (solver->time() < 1.0 - 1e-9) {
    advance_steps(*solver, chunk, rest);
    const ParticleSnapshot s = solver->snapshot();
    double top = 0;
    for (size_t i = 0; i < s.position.size(); ++i) top = std::max(top, s.position[i].z + s.radius[i] - floor_z);
    mgh = mass * kG * top;
    twist = twist_energy(s, 7800);
    ke = kinetic(solver->ledger(rest)) - twist;
    if (ke < 1e-9 * mgh) {
      at_rest = true;
      break;
    }
  }
  std::printf("static pile: %d grains, mu = 0.5, mu_r = 0.02, e = 0.3; KE/mgh = %.3e (+ spin about the "
              "vertical %.3e) after %.3f s (%llu steps)\n",
              count, ke / mgh, twist / mgh, solver->time(), static_cast<unsigned long long>(solver->steps()));
  ASSERT_TRUE(at_rest) << "KE/mgh = " << ke / mgh << " after " << solver->time() << " s";

  // No creep over a further 0.2 s. KE < 1e-9 m g h still allows one grain 2.8e-4 m/s (0.03 r in
  // 0.2 s); a pile at rest must do far better: no grain moves more than 1e-2 r (20 um, half the
  // static overlap at the bottom), and what moves slows down (second 0.1 s no more than the first:
  // a settling grain, not a creeping one). The kinetic energy stays at rest level.
  const ParticleSnapshot start = solver->snapshot();
  double ke_max = 0;
  ParticleSnapshot middle;
  for (int k = 0; k < 20; ++k) {
    advance_steps(*solver, chunk, rest);
    const ParticleSnapshot s = solver->snapshot();
    ke_max = std::max(ke_max, kinetic(solver->ledger(rest)) - twist_energy(s, 7800));
    if (k == 9) middle = s;
  }
  const ParticleSnapshot end = solver->snapshot();
  const Mover whole = largest_move(start, end), first = largest_move(start, middle), second = largest_move(middle, end);
  std::printf("  over a further 0.2 s: max displacement %.3e r (%s); first 0.1 s %.3e r, second %.3e r; "
              "max KE/mgh %.3e\n",
              whole.distance / r, describe(end, whole.particle, floor_z).c_str(), first.distance / r,
              second.distance / r, ke_max / mgh);
  EXPECT_LT(whole.distance, 1e-2 * r) << "the pile creeps: " << describe(end, whole.particle, floor_z);
  EXPECT_LE(second.distance, first.distance) << "the motion does not die out: " << describe(end, second.particle, floor_z);
  EXPECT_LT(ke_max, 1e-9 * mgh);
}

// ---------------------------------------------------------------------------------------------
// A shaken damper (50 steel grains in a closed cylinder, gravity, friction): the minimal scene of
// the unit tests, with options. Returns the scene text.

std::string damper_scene(double amplitude, double frequency, const std::string& contact,
                         const std::string& time_step, int count) {
  return test::steel_material() + test::steel_pairs(0.8, 0.3) +
         strf("body { name: \"damper\" motion { %s } cavity { name: \"hole\" cylinder { axis { z: 1 } "
              "radius: 0.01 length: 0.02 } } }\n",
              test::sine_z(amplitude, frequency, M_PI / 2).c_str()) +
         strf("particles { name: \"grains\" cavity: \"hole\" material: \"steel\" radius: 0.0015 "
              "count: %d packing { seed: 11 } }\n",
              count) +
         "contact { " + contact + " }\n" + "time_step { " + time_step + " }\n" +
         "gravity { z: -9.81 }\nduration: 0.1\n";
}

struct ShakeRecord {
  double max_speed = 0;       // m/s, grains relative to the body
  double max_residual = 0;    // max over the run of |residual(t)| / dissipated energy at the end
  double wall_work = 0;       // J, at the end
  double dissipated = 0;      // J, at the end
};

// Runs `periods` periods sampled 20 times a period; a GuardError fails the test with its message.
ShakeRecord shake(ParticleSolver& solver, const Scene& scene, double frequency, int periods) {
  const PrescribedMotion motion(scene);
  ShakeRecord rec;
  const uint64_t per_sample = std::max<uint64_t>(1, std::llround(1.0 / (20 * frequency) / solver.dt()));
  std::vector<double> residuals;
  try {
    for (int s = 0; s < 20 * periods; ++s) {
      advance_steps(solver, per_sample, motion);
      const EnergyLedger l = solver.ledger(motion);
      residuals.push_back(l.residual());
      rec.wall_work = l.wall_work();
      rec.dissipated = test::dissipated(l);
      const ParticleSnapshot snap = solver.snapshot();
      for (const V3d& v : snap.velocity) rec.max_speed = std::max(rec.max_speed, norm(v));
    }
  } catch (const GuardError& e) {
    ADD_FAILURE() << "guard tripped: " << e.what();
  }
  for (double r : residuals) rec.max_residual = std::max(rec.max_residual, std::fabs(r) / rec.dissipated);
  return rec;
}

TEST(HardCases, StiffSteelAtTheLargestStepTheGuardAllows) {
  // Real steel, E = 210 GPa, at 10 steps per contact (fraction 0.1): the guard's own limit
  // (min_steps_per_contact 10) must accept it.
  const double amplitude = 0.001, frequency = 30;
  const Scene scene = test::scene_from_text(
      damper_scene(amplitude, frequency, "normal: HERTZ tangential: MINDLIN", "fraction_of_contact: 0.1", 50));
  ASSERT_EQ(problems_text(scene), "");
  std::unique_ptr<ParticleSolver> solver;
  try {
    solver = test::make_solver(scene);
  } catch (const SceneError& e) {
    FAIL() << "fraction_of_contact 0.1 (exactly the guard's 10 steps per contact) was refused: " << e.what();
  }
  const TimeStepChoice& ts = solver->time_step();
  EXPECT_NEAR(ts.steps_per_contact, 10, 1e-9);
  const ShakeRecord rec = shake(*solver, scene, frequency, 3);
  std::printf("stiff steel, 10 steps/contact (dt = %.3g s, t_c = %.3g s at %.3g m/s): max grain speed "
              "%.3g m/s, wall work %.3e J, dissipated %.3e J, max |residual|/dissipated %.3e\n",
              ts.dt, ts.contact_duration, ts.characteristic_speed, rec.max_speed, rec.wall_work,
              rec.dissipated, rec.max_residual);
  // Bounded energy: the walls feed energy in, no grain gets faster than the characteristic speed
  // (twice the peak wall speed plus a fall across the cavity), and the ledger still balances to a
  // few per cent. The residual is second order: 3.8e-3 of the input at 25 steps per contact
  // (test_energy, COULOMB), so (25/10)^2 * 3.8e-3 = 2.4e-2 at 10; MINDLIN's unbooked
  // stiffness-change term adds ~2.5e-3. 5e-2 leaves a factor 2; an unstable run misses by orders.
  EXPECT_GT(rec.wall_work, 0);
  EXPECT_LT(rec.max_speed, ts.characteristic_speed);
  EXPECT_LT(rec.max_residual, 5e-2);
}

TEST(HardCases, ShakingAtFiftyGWithTheDefaultStep) {
  // 50 g at 100 Hz: X w^2 = 50 g gives X = 1.24 mm, peak wall speed X w = 0.78 m/s.
  const double frequency = 100, w = 2 * M_PI * frequency, amplitude = 50 * kG / (w * w);
  // young_scale 0.01 (E = 2.1 GPa) keeps the run short; overlaps at 2 m/s stay ~5% of r.
  const Scene scene = test::scene_from_text(damper_scene(
      amplitude, frequency, "normal: HERTZ tangential: MINDLIN young_scale: 0.01", "", 30));
  ASSERT_EQ(problems_text(scene), "");
  auto solver = test::make_solver(scene);
  const TimeStepChoice& ts = solver->time_step();
  const double wall_speed = amplitude * w;
  // A free grain meets a wall moving against it at up to twice the wall's peak speed.
  EXPECT_GE(ts.characteristic_speed, 2 * wall_speed) << ts.reason;
  const double default_steps = 1 / kDefaultFractionOfContact;
  EXPECT_NEAR(ts.steps_per_contact, default_steps, 1e-9) << ts.reason;
  const ShakeRecord rec = shake(*solver, scene, frequency, 4);
  // Hertz t_c ~ v^-1/5: the steps per contact the fastest grain seen actually got.
  const double steps_at_max = ts.steps_per_contact * std::pow(ts.characteristic_speed / rec.max_speed, 0.2);
  std::printf("50 g at 100 Hz: wall speed %.3g m/s, characteristic speed %.3g m/s, dt %.3g s; max "
              "grain speed %.3g m/s (%.1f steps per contact at that speed), wall work %.3e J, max "
              "|residual|/dissipated %.3e\n",
              wall_speed, ts.characteristic_speed, ts.dt, rec.max_speed, steps_at_max, rec.wall_work,
              rec.max_residual);
  EXPECT_GT(rec.wall_work, 0);
  // The fastest impact must still get nearly the default's steps: at 90% of them the elastic error
  // per impact is 0.9^-2.7 = 1.3 times the default's (test_energy: < 1e-4). (Grains can outrun
  // 2 X w: each impact adds up to (1 + e) X w, the Fermi pumping of a shaken box.)
  EXPECT_GE(steps_at_max, 0.9 * default_steps) << "grains outran the speed the step was chosen for";
  // At the default step the ledger balances to < 1e-3 of the energy put in (test_energy).
  EXPECT_LT(rec.max_residual, 1e-3);
}

// ---------------------------------------------------------------------------------------------
// An unsafe step is refused, and allowed on request.

TEST(HardCases, UnsafeStepIsRefusedWithTheFix) {
  const Scene scene = test::scene_from_text(
      damper_scene(0.001, 30, "normal: HERTZ", "fraction_of_contact: 0.5", 20));
  try {
    test::make_solver(scene);
    FAIL() << "fraction_of_contact 0.5 (2 steps per contact) was accepted";
  } catch (const SceneError& e) {
    const std::string m = e.what();
    std::printf("refused: %s\n", m.c_str());
    EXPECT_TRUE(contains(m, "field `time_step`")) << m;
    EXPECT_TRUE(contains(m, "gives only 2 steps per contact")) << m;
    EXPECT_TRUE(contains(m, "the guard needs at least 10")) << m;
    EXPECT_TRUE(contains(m, strf("fraction_of_contact: %g", kDefaultFractionOfContact))) << m;  // the fix
    EXPECT_TRUE(contains(m, "time_step.allow_unsafe: true")) << m;   // the override
  }
  Scene unsafe = test::scene_from_text(
      damper_scene(0.001, 30, "normal: HERTZ", "fraction_of_contact: 0.5 allow_unsafe: true", 20));
  std::unique_ptr<ParticleSolver> solver;
  ASSERT_NO_THROW(solver = test::make_solver(unsafe));
  EXPECT_NEAR(solver->time_step().steps_per_contact, 2, 1e-9);
  // It runs (grains dropping onto the floor of the shaken cylinder, 0.01 s).
  const PrescribedMotion motion(unsafe);
  EXPECT_NO_THROW(advance_steps(*solver, static_cast<uint64_t>(std::llround(0.01 / solver->dt())), motion));
}

// One steel grain in a box at rest, Hertz with `tangential`, restitution e, friction 0.3, the
// characteristic speed given (1 m/s): its only contact is the wall's.
std::string damped_grain_scene(double e, const std::string& tangential,
                               const std::string& time_step) {
  return test::steel_material() + test::steel_pairs(e, 0.3) +
         test::box_body(0.01, 0.01, 0.01, "at_rest: true") +
         "particles { name: \"grain\" cavity: \"box\" material: \"steel\" radius: 0.002 "
         "explicit { position { z: 0 } } }\n" +
         "contact { normal: HERTZ tangential: " + tangential + " }\n" +
         "time_step { characteristic_speed: 1 " + time_step + " }\nduration: 0.001\n";
}

std::unique_ptr<ParticleSolver> damped_grain(double e, const std::string& tangential,
                                             const std::string& time_step = "") {
  return test::make_solver(test::scene_from_text(damped_grain_scene(e, tangential, time_step)));
}

// The damping time the step rule uses, from the pair's coefficients: Hertz-Mindlin's tangential
// damping c_t = g sqrt(2/3) sqrt(k_t m*), k_t = 8 G* sqrt(R* delta), against the tangential mass
// m_t = 2/7 m*, at the deepest overlap of an elastic impact at v, (15 m* v^2 / (16 E* sqrt(R*)))^2/5.
double tangential_damping_time(const PairLaw<double>& law, double m, double r, double v) {
  const double delta = std::pow(15 * m * v * v / (16 * law.e_star * std::sqrt(r)), 0.4);
  const double kt = 8 * law.g_star * std::sqrt(r * delta);
  return 2.0 / 7.0 * m / (law.damping * std::sqrt(2.0 / 3.0) * std::sqrt(kt * m));
}

TEST(HardCases, StronglyDampedStepIsShortenedOrRefused) {
  // e = 0.02: g = 7.4, and Mindlin's tangential damping time is 1/154 of the contact duration.
  auto solver = damped_grain(0.02, "MINDLIN");
  const SceneSetup& setup = solver->setup();
  const PairLaw<double>& law =
      setup.table.law(setup.particles[0].material, setup.cavities.cavities[0].wall_material);
  const double m = test::particle_mass(7800, 0.002), tau = tangential_damping_time(law, m, 0.002, 1.0);
  const TimeStepChoice& ts = solver->time_step();
  std::printf("e = 0.02, MINDLIN: %s\n", ts.reason.c_str());
  EXPECT_NEAR(ts.damping_time / tau, 1, 1e-12);
  EXPECT_NEAR(ts.dt / (kDampingStepFraction * tau), 1, 1e-12);
  EXPECT_GT(ts.steps_per_contact, 150);
  EXPECT_TRUE(contains(ts.reason, strf("shortened to 0.5 of the damping time m/c = %.4g s "
                                       "(tangential damping of steel-wall): a strongly damped "
                                       "contact needs it to stay stable",
                                       tau)))
      << ts.reason;
  // COULOMB has no tangential spring: the normal damping time, here long enough for 1/64.
  auto coulomb = damped_grain(0.02, "COULOMB");
  EXPECT_NEAR(coulomb->time_step().steps_per_contact, 1 / kDefaultFractionOfContact, 1e-9);
  EXPECT_GT(coulomb->time_step().damping_time, 2 * coulomb->time_step().dt);
  // A given step under the damping time runs; past it, it is refused with the limit and the fix.
  EXPECT_NO_THROW(damped_grain(0.02, "MINDLIN", strf("absolute: %.17g", 0.8 * tau)));
  const std::string too_long = strf("absolute: %.17g", 1.2 * tau);
  try {
    damped_grain(0.02, "MINDLIN", too_long);
    FAIL() << "a step of 1.2 damping times was accepted";
  } catch (const SceneError& e) {
    const std::string msg = e.what();
    std::printf("refused: %s\n", msg.c_str());
    EXPECT_TRUE(contains(msg, strf("field `time_step`: dt = %g s is longer than the damping time "
                                   "m/c = %.4g s (tangential damping of steel-wall, at 1 m/s): "
                                   "damping evaluated at the predicted velocity is unstable past "
                                   "c dt/m = 1 (here 1.2)",
                                   1.2 * tau, tau)))
        << msg;
    EXPECT_TRUE(contains(msg, strf("Use a step of at most %.4g s", tau))) << msg;
    EXPECT_TRUE(contains(msg, "time_step.allow_unsafe: true")) << msg;
  }
  std::unique_ptr<ParticleSolver> allowed;
  ASSERT_NO_THROW(allowed = damped_grain(0.02, "MINDLIN", too_long + " allow_unsafe: true"));
  EXPECT_EQ(allowed->dt(), 1.2 * tau);
}

// ---------------------------------------------------------------------------------------------
// Explicit particles: initial overlaps and particles outside the cavity, through the scene file.

std::string explicit_scene(const std::vector<V3d>& positions, const std::vector<V3d>& velocities,
                           const std::string& time_step) {
  std::string grains;
  for (size_t i = 0; i < positions.size(); ++i)
    grains += test::explicit_particle(positions[i], velocities[i]) + "\n";
  return test::steel_material() + test::steel_pairs(0.8, 0.0) +
         test::box_body(0.01, 0.01, 0.01, "at_rest: true") +
         "particles { name: \"grains\" cavity: \"box\" material: \"steel\" radius: 0.001\n" + grains +
         "}\ncontact { normal: HERTZ }\ntime_step { " + time_step + " }\nduration: 0.01\n";
}

TEST(HardCases, InitialOverlapAndParticleOutsideAreReported) {
  // explicit[1] overlaps explicit[0] (centres 1.5 mm apart, radii 1 mm); explicit[2] sits 0.5 mm
  // from the +x wall, closer than its radius.
  const std::string text = explicit_scene({{0, 0, 0}, {0.0015, 0, 0}, {0.0095, 0.005, 0}},
                                          {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, "");
  char path[] = "/tmp/pdsim_hard_cases_XXXXXX.pbtxt";
  const int fd = mkstemps(path, 6);
  ASSERT_GE(fd, 0);
  close(fd);
  { std::ofstream(path) << text; }
  std::string m;
  try {
    load_scene_file(path);
    ADD_FAILURE() << "a scene with overlapping and outside particles loaded";
  } catch (const SceneError& e) {
    m = e.what();
  }
  std::remove(path);
  std::printf("%s\n", m.c_str());
  const std::string prefix = std::string(path) + ": field `particles[0].explicit[";
  EXPECT_TRUE(contains(m, prefix + "1].position` = { x: 0.0015 y: 0 z: 0 }: overlaps "
                                   "particles[0].explicit[0] at { x: 0 y: 0 z: 0 }")) << m;
  EXPECT_TRUE(contains(m, "less than the radii's sum 0.002 m; move them at least 0.002 m apart")) << m;
  EXPECT_TRUE(contains(m, prefix + "2].position` = { x: 0.0095 y: 0.005 z: 0 }: a particle of "
                                   "radius 0.001 there is not inside cavity `box`")) << m;
  EXPECT_TRUE(contains(m, "move it inside")) << m;
  EXPECT_EQ(validate_scene(test::scene_from_text(text)).size(), 2u) << problems_text(test::scene_from_text(text));

  // The solver does not validate; given the scene anyway, its guards stop it at once. An overlap
  // of 0.5 r is over the overlap guard's 0.1 r (the first step's forces, before anything moved far).
  auto solver = test::make_solver(test::scene_from_text(text));
  try {
    advance_steps(*solver, 1, AtRest());
    ADD_FAILURE() << "the initial overlap ran";
  } catch (const GuardError& e) {
    EXPECT_EQ(e.event().guard(), "overlap") << e.what();
    EXPECT_LE(e.event().particle(), 1u) << e.what();
    // The overlap is there before any step: the priming evaluation reports it, at step 0, t = 0.
    EXPECT_EQ(e.event().step(), 0u) << e.what();
    EXPECT_EQ(e.event().time(), 0.0) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// Guards during a run: a step far too large (allow_unsafe) moves a grain through a wall or deep
// into a wall in one step. Grain 2 flies at +x towards the wall at x = 10 mm (wall surface 1);
// grains 0 and 1 rest far from everything. dt = 0.4 ms: grain 2 moves 2 mm a step.

constexpr double kBigStep = 4e-4;

std::unique_ptr<ParticleSolver> flying_grain(double x0) {
  const Scene scene = test::scene_from_text(
      explicit_scene({{-0.005, -0.005, 0}, {-0.005, 0.005, 0}, {x0, 0, 0}},
                     {{0, 0, 0}, {0, 0, 0}, {5, 0, 0}},
                     strf("absolute: %.17g allow_unsafe: true", kBigStep)));
  EXPECT_EQ(problems_text(scene), "");
  return test::make_solver(scene);
}

// The same on the CUDA backend with the drift in the forces and the path given ("1": the
// persistent kernel, "0": graphs); the CPU backend ignores both variables.
std::unique_ptr<ParticleSolver> flying_grain_drifting_in_forces(double x0, const char* persistent) {
  setenv("PDSIM_CUDA_DRIFT_IN_FORCES", "1", 1);
  setenv("PDSIM_CUDA_PERSISTENT", persistent, 1);
  auto solver = flying_grain(x0);  // both variables are read when the solver is made
  unsetenv("PDSIM_CUDA_DRIFT_IN_FORCES");
  unsetenv("PDSIM_CUDA_PERSISTENT");
  return solver;
}

// The message of the guard that stops `steps` steps at rest ("" and a failure if none does).
std::string guard_message(ParticleSolver& solver, int steps) {
  try {
    advance_steps(solver, steps, AtRest());
  } catch (const GuardError& e) {
    return e.what();
  }
  ADD_FAILURE() << "the grain went through the wall unnoticed";
  return "";
}

TEST(HardCases, GrainPushedOutsideTripsEscapeGuard) {
  // At x0 = 7.5 mm + 1 mm the grain is 1.5 mm (> r) from the wall; after 1 step its centre is
  // 0.5 mm beyond it; the step before it had no contact at all.
  auto solver = flying_grain(0.0085);
  try {
    advance_steps(*solver, 3, AtRest());
    FAIL() << "the grain went through the wall unnoticed";
  } catch (const GuardError& e) {
    const std::string m = e.what();
    std::printf("%s\n", m.c_str());
    EXPECT_EQ(e.event().guard(), "escape");
    EXPECT_EQ(e.event().particle(), 2u);
    // The offending positions are those after step 1 (t = dt), as the nan and speed guards report.
    EXPECT_EQ(e.event().step(), 1u);
    EXPECT_NEAR(e.event().time(), kBigStep, 1e-12);
    EXPECT_TRUE(contains(m, "guard `escape` stopped the run at step 1 ")) << m;
    EXPECT_TRUE(contains(m, "particle 2: centre 0.0005 m outside wall surface 1 of cavity `box`")) << m;
  }
}

TEST(HardCases, StoppedRunKeepsTheOffendingStepsPositions) {
  // At x0 = 6.5 mm the grain is at 8.5 mm after step 1 (1.5 mm from the wall, no contact) and
  // 0.5 mm beyond it after step 2. The state stays at the offending step: the grain at 10.5 mm,
  // the others where they were. Step 2 is the second of the piece: on the CUDA backend, with the
  // drift in the forces (switched on here; the CPU backend ignores the variable), its state is in
  // the second motion buffer, which the piece's end must copy back (piece_end_buffer). On both
  // CUDA paths: the persistent kernel and graphs (PDSIM_CUDA_PERSISTENT=0).
  for (const char* persistent : {"1", "0"}) {
    SCOPED_TRACE(std::string("PDSIM_CUDA_PERSISTENT=") + persistent);
    auto solver = flying_grain_drifting_in_forces(0.0065, persistent);
    try {
      advance_steps(*solver, 3, AtRest());
      FAIL() << "the grain went through the wall unnoticed";
    } catch (const GuardError& e) {
      EXPECT_EQ(e.event().guard(), "escape") << e.what();
      EXPECT_EQ(e.event().step(), 2u) << e.what();
    }
    const ParticleSnapshot s = solver->snapshot();
    ASSERT_EQ(s.position.size(), 3u);
    // 1e-12 m: two drifts of 2 mm in double, a few ulps of 1e-2 m.
    EXPECT_NEAR(s.position[2].x, 0.0065 + 2 * 5 * kBigStep, 1e-12);
    EXPECT_NEAR(s.position[0].x, -0.005, 1e-12);
    EXPECT_NEAR(s.position[1].y, 0.005, 1e-12);
  }
}

TEST(HardCases, AdvanceAfterAGuardThrowsItAgain) {
  // A stopped run stays stopped: the next advance (or reset_clock) throws the same guard and
  // moves nothing (on CUDA the guard word stays set; the CPU keeps the event), until a restore
  // puts back a state from before it. Step 1 is sound (the grain at 8.5 mm), step 2 escapes (10.5 mm). On CUDA with
  // the drift in the forces, on both paths: the first stopped advance asks for 3 steps and a
  // retry for 1, so that the retry's piece starts an odd number of steps after the guard's (its
  // closing kick must not take the second motion buffer, which the guard's step never wrote).
  for (const char* persistent : {"1", "0"}) {
    SCOPED_TRACE(std::string("PDSIM_CUDA_PERSISTENT=") + persistent);
    auto solver = flying_grain_drifting_in_forces(0.0065, persistent);
    advance_steps(*solver, 1, AtRest());
    std::stringstream sound;
    solver->checkpoint(sound);
    const std::string first = guard_message(*solver, 3);
    const ParticleSnapshot stopped = solver->snapshot();
    for (int retry : {1, 2}) {
      try {
        advance_steps(*solver, retry, AtRest());
        ADD_FAILURE() << "a stopped run stepped on " << retry << " step(s)";
      } catch (const GuardError& e) {
        EXPECT_EQ(std::string(e.what()), first);
        EXPECT_EQ(e.event().step(), 2u) << e.what();
      }
      EXPECT_EQ(solver->steps(), 2u);
      const ParticleSnapshot now = solver->snapshot();
      for (size_t i = 0; i < now.position.size(); ++i)  // exactly: no step ran
        EXPECT_EQ(now.position[i].x, stopped.position[i].x) << "grain " << i << " after a retry of " << retry;
    }
    try {  // nor is it restarted by starting the clock afresh
      solver->reset_clock(AtRest());
      ADD_FAILURE() << "a stopped run's clock was started afresh";
    } catch (const GuardError& e) {
      EXPECT_EQ(std::string(e.what()), first);
    }
    EXPECT_EQ(solver->steps(), 2u);
    solver->restore(sound);
    EXPECT_EQ(solver->steps(), 1u);
    // 1e-12 m: a drift of 2 mm in double, a few ulps of 1e-2 m.
    EXPECT_NEAR(solver->snapshot().position[2].x, 0.0065 + 5 * kBigStep, 1e-12);
    try {
      advance_steps(*solver, 2, AtRest());
      ADD_FAILURE() << "the restored run went through the wall unnoticed";
    } catch (const GuardError& e) {
      EXPECT_EQ(std::string(e.what()), first);  // the same step again, deterministically
    }
    EXPECT_NEAR(solver->snapshot().position[2].x, stopped.position[2].x, 1e-12);
  }
}

TEST(HardCases, AGuardInABatchIsReportedAsInItsSceneAlone) {
  // The flying grain escapes at step 1 in the second scene of a batch, after a scene of grains at
  // rest in a box of its own (6 more wall surfaces before the flyer's in a CUDA batch's tables):
  // the report is the one the flyer's scene gives alone, its wall numbered in that scene.
  const std::string expected = guard_message(*flying_grain(0.0085), 3);
  const std::string step = strf("absolute: %.17g allow_unsafe: true", kBigStep);
  const std::vector<Scene> scenes = {
      test::scene_from_text(explicit_scene({{-0.005, -0.005, 0}, {0.005, 0.005, 0}, {0, 0, 0}}, {{}, {}, {}}, step)),
      test::scene_from_text(explicit_scene({{-0.005, -0.005, 0}, {-0.005, 0.005, 0}, {0.0085, 0, 0}},
                                           {{0, 0, 0}, {0, 0, 0}, {5, 0, 0}}, step))};
  auto batch = SolverBatch::create(scenes, test::test_options());
  const AtRest rest;
  const std::vector<const KinematicsSource*> kinematics = {&rest, &rest};
  try {
    for (int k = 0; k < 3; ++k) batch->advance(kBigStep, kinematics);
    FAIL() << "the grain went through the wall unnoticed in the batch";
  } catch (const GuardError& e) {
    EXPECT_EQ(std::string(e.what()), expected);
    EXPECT_TRUE(contains(e.what(), "outside wall surface 1 of cavity `box`")) << e.what();
  }
}

TEST(HardCases, TooLargeStepTripsOverlapGuard) {
  // At x0 = 7.5 mm the grain is 1.5 mm from the wall; after 1 step it is 0.5 mm from it: an
  // overlap of 0.5 r where the guard allows 0.1 r.
  auto solver = flying_grain(0.0075);
  try {
    advance_steps(*solver, 3, AtRest());
    FAIL() << "a 0.5 r overlap went unnoticed";
  } catch (const GuardError& e) {
    const std::string m = e.what();
    std::printf("%s\n", m.c_str());
    EXPECT_EQ(e.event().guard(), "overlap");
    EXPECT_EQ(e.event().particle(), 2u);
    EXPECT_EQ(e.event().step(), 1u);
    EXPECT_TRUE(contains(m, "particle 2: overlap of 0.5 of the radius with wall surface 1 (limit 0.1)")) << m;
    EXPECT_TRUE(contains(m, "reduce time_step")) << m;
  }
}

TEST(HardCases, TooLargeStepBetweenGrainsNamesBoth) {
  // Grains 0 and 1 fly at each other at 2.5 m/s each (1 mm a step): centres 5.2 mm apart, then
  // 3.2 mm, then 1.2 mm: an overlap of 0.8 r at step 2.
  const Scene scene = test::scene_from_text(
      explicit_scene({{-0.0026, 0, 0}, {0.0026, 0, 0}, {0, 0.006, 0}}, {{2.5, 0, 0}, {-2.5, 0, 0}, {0, 0, 0}},
                     strf("absolute: %.17g allow_unsafe: true", kBigStep)));
  auto solver = test::make_solver(scene);
  try {
    advance_steps(*solver, 4, AtRest());
    FAIL() << "a 0.8 r overlap went unnoticed";
  } catch (const GuardError& e) {
    const std::string m = e.what();
    std::printf("%s\n", m.c_str());
    EXPECT_EQ(e.event().guard(), "overlap");
    EXPECT_EQ(e.event().step(), 2u);
    const bool named = contains(m, "particle 0: overlap of 0.8 of the radius with particle 1") ||
                       contains(m, "particle 1: overlap of 0.8 of the radius with particle 0");
    EXPECT_TRUE(named) << m;
  }
}

// ---------------------------------------------------------------------------------------------
// NaN guard: the body's kinematics (a coupled structure gone wrong) turn NaN at t >= t_bad.

class NanAfter : public KinematicsSource {
 public:
  explicit NanAfter(double t_bad) : t_bad_(t_bad) {}
  BodyKinematics at(int, double t) const override {
    BodyKinematics k;
    if (t >= t_bad_) k.acceleration = V3d{std::numeric_limits<double>::quiet_NaN(), 0, 0};
    return k;
  }

 private:
  double t_bad_;
};

TEST(HardCases, NanKinematicsTripNanGuard) {
  const Scene scene = test::scene_from_text(explicit_scene(
      {{-0.005, -0.005, 0}, {-0.005, 0.005, 0}, {0.005, 0, 0}}, {{0, 0, 0}, {0, 0, 0}, {0.1, 0, 0}}, ""));
  auto solver = test::make_solver(scene);
  const uint64_t bad_step = 7;
  const NanAfter kinematics((static_cast<double>(bad_step) - 0.5) * solver->dt());
  try {
    advance_steps(*solver, 20, kinematics);
    FAIL() << "NaN accelerations ran on";
  } catch (const GuardError& e) {
    const std::string m = e.what();
    std::printf("%s\n", m.c_str());
    EXPECT_EQ(e.event().guard(), "nan");
    EXPECT_EQ(e.event().step(), bad_step);
    EXPECT_LT(e.event().particle(), 3u);
    EXPECT_TRUE(contains(m, "position or velocity is not finite")) << m;
  }
}

TEST(HardCases, NanInitialVelocityIsRefusedAndGuarded) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::string text = explicit_scene({{-0.005, -0.005, 0}, {-0.005, 0.005, 0}, {0.005, 0, 0}},
                                          {{0, 0, 0}, {0, 0, 0}, {nan, 0, 0}}, "characteristic_speed: 1");
  const Scene scene = test::scene_from_text(text);
  const std::string problems = problems_text(scene);
  EXPECT_TRUE(contains(problems, "field `particles[0].explicit[2].velocity`")) << problems;
  EXPECT_TRUE(contains(problems, "must have finite components")) << problems;
  // Past the validation (the library does not re-validate), the nan guard stops the first step.
  auto solver = test::make_solver(scene);
  try {
    advance_steps(*solver, 5, AtRest());
    FAIL() << "a NaN velocity ran on";
  } catch (const GuardError& e) {
    EXPECT_EQ(e.event().guard(), "nan") << e.what();
    EXPECT_EQ(e.event().particle(), 2u) << e.what();
    EXPECT_EQ(e.event().step(), 1u) << e.what();
  }
}

}  // namespace
}  // namespace pdsim
