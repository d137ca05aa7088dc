// Energy conservation and the energy ledger.
//
// Elastic, frictionless grains: the energy error per collision, relative to the energy in play, at
// three step sizes (twice the default, the default, half of it), for a ball bouncing
// under gravity and a closed box of grains. The default step was chosen (time_step.h) so that
// this error stays below 1e-4 per impact; the test asserts exactly that promise.
//
// Dissipative runs (restitution < 1, friction, rolling resistance) in a shaken box: the ledger's
// balance residual relative to the work the walls put in, below 1e-3 at the default step and
// shrinking with the step; and the split into losses is sensible.
//
// Budget: about 8 s in Release on the 2-core machine (softened stiffness keeps contacts long).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "test_backend.h"
#include "dem/core/ledger_check.h"
#include "dem/core/motion.h"
#include "dem/core/solver.h"
#include "dem/core/time_step.h"
#include "dem/physics/normal_contact.h"
#include "dem/scene/scene_validate.h"
#include "scene_builders.h"

namespace pdsim {
namespace {

using test::advance_steps;
using test::dissipated;
using test::mechanical;

constexpr double kG = 9.81;
const double kFractions[3] = {2 * kDefaultFractionOfContact, kDefaultFractionOfContact,
                              0.5 * kDefaultFractionOfContact};

std::string problems_text(const Scene& scene) {
  std::string out;
  for (const SceneProblem& p : validate_scene(scene)) out += format_problem(p) + "\n";
  return out;
}

// ---------------------------------------------------------------------------------------------
// Ball bouncing under gravity on the floor of a box (rigid wall, Hertz, restitution 1, mu = 0).

struct BounceResult {
  int collisions = 0;
  double worst = 0;   // max |dE| of one collision / (m g h)
  double mean = 0;    // mean dE per collision / (m g h) (signed)
  double steps_per_contact = 0;
};

BounceResult bounce(double fraction, int wanted_collisions) {
  const double r = 0.002, h = 0.005, floor_z = -0.02;
  const double v_impact = std::sqrt(2 * kG * h);
  // young_scale 0.01 (E = 2.1 GPa): contacts 2.5x longer than steel's; the error per collision
  // depends only on the steps per contact (the contact is short beside the flight: g t_c << v).
  const std::string text =
      test::steel_material() + test::steel_pairs(1.0, 0.0) +
      test::box_body(0.01, 0.01, 0.02, "at_rest: true") +
      "particles { name: \"ball\" cavity: \"box\" material: \"steel\" radius: 0.002 " +
      test::explicit_particle({0, 0, floor_z + r + h}, {0, 0, 0}) + " }\n" +
      "contact { normal: HERTZ young_scale: 0.01 }\n" +
      strf("time_step { fraction_of_contact: %.17g characteristic_speed: %.17g }\n", fraction,
           v_impact) +
      "gravity { z: -9.81 }\nduration: 1\n";
  const Scene scene = test::scene_from_text(text);
  EXPECT_EQ(problems_text(scene), "");
  auto solver = test::make_solver(scene);
  const AtRest rest;
  const double mgh = test::particle_mass(7800, r) * kG * h;

  BounceResult out;
  out.steps_per_contact = solver->time_step().steps_per_contact;
  // Sample every quarter contact: a contact is seen as elastic energy > 0 at a sample.
  const uint64_t chunk = std::max<uint64_t>(1, static_cast<uint64_t>(0.25 / fraction));
  double before = mechanical(solver->ledger(rest));
  bool in_contact = false;
  double sum = 0;
  const uint64_t max_steps = static_cast<uint64_t>(wanted_collisions * 1.2 * 2 * v_impact / kG / solver->dt());
  while (out.collisions < wanted_collisions && solver->steps() < max_steps) {
    advance_steps(*solver, chunk, rest);
    const EnergyLedger l = solver->ledger(rest);
    const bool touching = l.elastic() > 0;
    if (in_contact && !touching) {
      // Free flight again: under constant gravity velocity Verlet is exact, so this energy holds
      // until the next contact.
      const double e = mechanical(l);
      const double de = (e - before) / mgh;
      out.worst = std::max(out.worst, std::fabs(de));
      sum += de;
      before = e;
      ++out.collisions;
    }
    in_contact = touching;
  }
  out.mean = out.collisions > 0 ? sum / out.collisions : 0;
  return out;
}

TEST(ElasticEnergy, BallBouncingUnderGravity) {
  std::printf("ball bouncing on the floor, Hertz, e = 1, mu = 0; energy error per collision / (m g h)\n");
  std::printf("  fraction  steps/contact  collisions  worst |dE|   mean dE\n");
  BounceResult res[3];
  for (int k = 0; k < 3; ++k) {
    res[k] = bounce(kFractions[k], 4);
    std::printf("  %8.3f  %13.1f  %10d  %10.3e  %10.3e\n", kFractions[k], res[k].steps_per_contact,
                res[k].collisions, res[k].worst, res[k].mean);
    EXPECT_EQ(res[k].collisions, 4) << "fraction " << kFractions[k];
  }
  // The promise of the default step (time_step.h): elastic energy error < 1e-4 per impact.
  EXPECT_LT(res[1].worst, 1e-4);
  // A second-order integrator: halving the step must cut the error (by about 4; ask for 2 so
  // that round-off at the smallest step cannot fail it).
  EXPECT_LT(res[1].worst, res[0].worst / 2);
  EXPECT_LT(res[2].worst, res[1].worst / 2);
}

// ---------------------------------------------------------------------------------------------
// A closed box of elastic frictionless grains, no gravity, random initial velocities.

struct BoxResult {
  int collisions = 0;
  double drift = 0;        // (E_end - E_0) / E_0
  double per_collision = 0;
  double worst = 0;        // max |E(t) - E_0| / E_0 over the samples
  double steps_per_contact = 0;
};

BoxResult elastic_box(double fraction, double duration) {
  const double r = 0.002, half = 0.015, v0 = 0.5;
  std::mt19937_64 rng(12345);
  std::normal_distribution<double> gauss(0, 1);
  std::string grains;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) {
        const V3d x{0.006 * (i - 2), 0.006 * (j - 2), 0.006 * (k - 2)};
        V3d d{gauss(rng), gauss(rng), gauss(rng)};
        d = d * (v0 / norm(d));
        grains += test::explicit_particle(x, d) + "\n";
      }
  // Pairs meet at up to twice a grain's speed; speeds spread out from v0 as grains collide.
  // The characteristic speed 2 v0 covers both (Hertz t_c ~ v^-1/5).
  const std::string text =
      test::steel_material() + test::steel_pairs(1.0, 0.0) +
      test::box_body(half, half, half, "at_rest: true") +
      strf("particles { name: \"grains\" cavity: \"box\" material: \"steel\" radius: %.17g\n", r) + grains +
      "}\ncontact { normal: HERTZ young_scale: 0.001 }\n" +
      strf("time_step { fraction_of_contact: %.17g characteristic_speed: %.17g }\n", fraction, 2 * v0) +
      "duration: 1\n";
  const Scene scene = test::scene_from_text(text);
  EXPECT_EQ(problems_text(scene), "");
  auto solver = test::make_solver(scene);
  const AtRest rest;
  BoxResult out;
  out.steps_per_contact = solver->time_step().steps_per_contact;
  const double e0 = mechanical(solver->ledger(rest));

  // Count collisions from snapshots every quarter contact (no contact is shorter than t_c at the
  // characteristic speed; slower ones last longer): a pair or a grain-wall contact that is
  // present now and was not at the last sample is a new collision.
  const uint64_t chunk = std::max<uint64_t>(1, static_cast<uint64_t>(0.25 / fraction));
  const uint64_t total = static_cast<uint64_t>(std::llround(duration / solver->dt()));
  const size_t n = solver->particle_count();
  std::vector<char> was(n * n + 6 * n, 0), now(n * n + 6 * n, 0);
  while (solver->steps() + chunk <= total) {
    advance_steps(*solver, chunk, rest);
    const ParticleSnapshot s = solver->snapshot();
    std::fill(now.begin(), now.end(), 0);
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = i + 1; j < n; ++j)
        if (norm2(s.position[i] - s.position[j]) < std::pow(s.radius[i] + s.radius[j], 2)) now[i * n + j] = 1;
      const double c[3] = {s.position[i].x, s.position[i].y, s.position[i].z};
      for (int a = 0; a < 3; ++a) {
        if (c[a] - s.radius[i] < -half) now[n * n + 6 * i + 2 * a] = 1;
        if (c[a] + s.radius[i] > half) now[n * n + 6 * i + 2 * a + 1] = 1;
      }
    }
    for (size_t k = 0; k < now.size(); ++k)
      if (now[k] && !was[k]) ++out.collisions;
    std::swap(was, now);
    out.worst = std::max(out.worst, std::fabs(mechanical(solver->ledger(rest)) - e0) / e0);
  }
  out.drift = (mechanical(solver->ledger(rest)) - e0) / e0;
  out.per_collision = out.collisions > 0 ? std::fabs(out.drift) / out.collisions : 0;
  return out;
}

TEST(ElasticEnergy, ClosedBoxOfGrains) {
  std::printf("125 grains in a closed box, Hertz, e = 1, mu = 0, no gravity; energy / E_total\n");
  std::printf("  fraction  steps/contact  collisions  drift        |drift|/coll  x N/2 (pair)  worst |dE(t)|\n");
  BoxResult res[3];
  for (int k = 0; k < 3; ++k) {
    res[k] = elastic_box(kFractions[k], 0.05);
    std::printf("  %8.3f  %13.1f  %10d  %11.3e  %11.3e  %12.3e  %11.3e\n", kFractions[k],
                res[k].steps_per_contact, res[k].collisions, res[k].drift, res[k].per_collision,
                res[k].per_collision * 125 / 2, res[k].worst);
    EXPECT_GT(res[k].collisions, 300) << "the box must see many collisions";
  }
  // The measure, the drift per collision relative to the total energy, and a stricter
  // one: relative to the energy of the colliding pair (2/125 of the total on average). Both must
  // be < 1e-4 at the default step, as for the single ball.
  EXPECT_LT(res[1].per_collision, 1e-4);
  EXPECT_LT(res[1].per_collision * 125 / 2, 1e-4);
  // The energy seen mid-contact (kinetic + elastic) is off by O(dt^2): it must shrink with the step.
  EXPECT_LT(res[1].worst, res[0].worst);
  EXPECT_LT(res[2].worst, res[1].worst);
}

// ---------------------------------------------------------------------------------------------
// Dissipative runs in a shaken box: the ledger's balance.

struct LedgerRun {
  double residual = 0;      // |residual| / wall_work at the end
  double worst = 0;         // max over the run of |residual(t)| / wall_work(end)
  double wall_work = 0;
  EnergyLedger end;
  EnergyLedger summed;      // the losses of every interval added up
  double steps_per_contact = 0;
  double dt = 0;
  bool negative_loss = false;
};

// `time_step`: the body of the scene's time_step block.
LedgerRun shaken_box(const std::string& contact, double rolling, const std::string& time_step,
                     double restitution = 0.5) {
  const std::string text =
      test::steel_material() + test::steel_pairs(restitution, 0.3, rolling) +
      test::box_body(0.01, 0.01, 0.015, test::sine_z(0.0015, 30)) +
      "particles { name: \"grains\" cavity: \"box\" material: \"steel\" radius: 0.002 count: 40 "
      "packing { seed: 7 } }\n" +
      "contact { " + contact + " young_scale: 0.001 }\n" +
      "time_step { " + time_step + " }\n" + "gravity { z: -9.81 }\nduration: 0.1\n";
  const Scene scene = test::scene_from_text(text);
  EXPECT_EQ(problems_text(scene), "");
  auto solver = test::make_solver(scene);
  const PrescribedMotion motion(scene);
  LedgerRun out;
  out.steps_per_contact = solver->time_step().steps_per_contact;
  out.dt = solver->dt();
  // Three periods of 1/30 s, read every 1/300 s (each a whole number of steps).
  const uint64_t per_sample = static_cast<uint64_t>(std::llround(1.0 / 300 / solver->dt()));
  std::vector<double> residuals;
  for (int s = 0; s < 30; ++s) {
    const IntervalResult r = advance_steps(*solver, per_sample, motion);
    const EnergyLedger& d = r.losses;
    if (d.normal_damping() < 0 || d.tangential_damping() < 0 || d.sliding_friction() < 0 || d.rolling() < 0)
      out.negative_loss = true;
    out.summed.set_wall_work(out.summed.wall_work() + d.wall_work());
    out.summed.set_normal_damping(out.summed.normal_damping() + d.normal_damping());
    out.summed.set_tangential_damping(out.summed.tangential_damping() + d.tangential_damping());
    out.summed.set_sliding_friction(out.summed.sliding_friction() + d.sliding_friction());
    out.summed.set_rolling(out.summed.rolling() + d.rolling());
    residuals.push_back(solver->ledger(motion).residual());
  }
  out.end = solver->ledger(motion);
  out.wall_work = out.end.wall_work();
  out.residual = std::fabs(out.end.residual()) / out.wall_work;
  for (double r : residuals) out.worst = std::max(out.worst, std::fabs(r) / out.wall_work);
  return out;
}

void check_ledger(const char* name, const std::string& contact, double rolling) {
  std::printf("%s: 40 grains, e = 0.5, mu = 0.3%s, box shaken 1.5 mm at 30 Hz, 3 periods\n", name,
              rolling > 0 ? ", mu_r = 0.05" : "");
  std::printf("  fraction  steps/contact  wall work W (J)  residual/W   max_t |res|/W  normal/W tang./W  slide/W  roll/W\n");
  LedgerRun res[3];
  for (int k = 0; k < 3; ++k) {
    res[k] = shaken_box(contact, rolling, strf("fraction_of_contact: %.17g", kFractions[k]));
    const EnergyLedger& e = res[k].end;
    const double w = res[k].wall_work;
    std::printf("  %8.3f  %13.1f  %15.4e  %10.3e  %13.3e  %7.4f  %7.4f  %7.4f  %7.4f\n", kFractions[k],
                res[k].steps_per_contact, w, e.residual() / w, res[k].worst, e.normal_damping() / w,
                e.tangential_damping() / w, e.sliding_friction() / w, e.rolling() / w);

    // The split: every loss >= 0 in every interval; the intervals add up to the ledger; the
    // mechanisms the scene asks for are the ones that dissipate.
    EXPECT_FALSE(res[k].negative_loss) << name << ": a loss went negative in some interval";
    EXPECT_GT(w, 0);
    EXPECT_GT(e.normal_damping(), 0);
    EXPECT_GT(e.tangential_damping() + e.sliding_friction(), 0) << name << ": friction dissipates nothing";
    EXPECT_GT(e.sliding_friction(), 0);
    if (rolling > 0) {
      EXPECT_GT(e.rolling(), 0);
    } else {
      EXPECT_EQ(e.rolling(), 0);
    }
    const double tol = 1e-9 * w;  // sums of the same numbers in another order
    EXPECT_NEAR(res[k].summed.wall_work(), e.wall_work(), tol);
    EXPECT_NEAR(res[k].summed.normal_damping(), e.normal_damping(), tol);
    EXPECT_NEAR(res[k].summed.tangential_damping(), e.tangential_damping(), tol);
    EXPECT_NEAR(res[k].summed.sliding_friction(), e.sliding_friction(), tol);
    EXPECT_NEAR(res[k].summed.rolling(), e.rolling(), tol);
    // The balance itself: what came in went somewhere.
    EXPECT_NEAR(mechanical(e) + dissipated(e) - e.wall_work() - e.initial_total(), e.residual(), tol);
  }
  // The promise: residual < 1e-3 of the energy put in (the walls' work) at the default step, at
  // the end of the run; the max over the run is printed, not asserted (early on the grains'
  // initial drop from the packing lattice is a large share of the input). With the normal damping
  // booked as the work it does in the update (normal_damping_settlement), what is left is the
  // integrator's second-order error on the elastic energy: 2.2e-4 of W at the default step
  // (COULOMB; 5.5e-4 when the damping was booked at the predicted velocity).
  EXPECT_LT(res[1].residual, 1e-3) << name << " at the default step";
  EXPECT_LT(res[1].residual, res[0].residual) << name << ": the residual must shrink with the step";
  // MINDLIN's residual has a part of its own, of the other sign and shrinking far more slowly,
  // from its tangential spring (whose energy follows k_t(delta) ~ sqrt(delta), booked as
  // tangential_stiffness): measured -3.8e-4, -1.1e-5, +3.6e-5, +3.0e-5 of W at 32, 64, 128, 256
  // steps per contact. The two cancel near the default step, so there the convergence is
  // asserted against the coarse step; the finer pair is asserted for the other laws.
  const bool mindlin = contact.find("MINDLIN") != std::string::npos;
  EXPECT_LT(res[2].residual, mindlin ? res[0].residual : res[1].residual)
      << name << ": the residual must shrink with the step";
}

TEST(LedgerBalance, ShakenBoxCoulomb) { check_ledger("COULOMB", "normal: HERTZ tangential: COULOMB", 0); }
TEST(LedgerBalance, ShakenBoxMindlin) { check_ledger("MINDLIN", "normal: HERTZ tangential: MINDLIN", 0); }
// Rolling resistance once, with COULOMB so that its booking is seen apart from MINDLIN's gap.
TEST(LedgerBalance, ShakenBoxCoulombRolling) {
  check_ledger("COULOMB + CONSTANT_TORQUE", "normal: HERTZ tangential: COULOMB rolling: CONSTANT_TORQUE", 0.05);
}

// ---------------------------------------------------------------------------------------------
// The normal damping booked is the work the damping force did in the velocity-Verlet update, at
// any step: a ball shot at the floor of a box (no gravity, Hertz), the exact discrete work
// summed from outside the solver, step by step, as sum_k (F_k - F_el(delta_k)) v_k dt: F_k the
// normal force the floor reports, F_el the law's elastic part at the overlap, v_k the velocity
// after the step's closing half-kick (velocity Verlet hands a step's force over as F . v_k dt of
// kinetic energy). At the default step, at 16 steps per contact, and (e = 0.02) at 16 steps per
// contact past the damping rule, which the scene allows: booked at the predicted velocity alone,
// the loss missed that work by up to 1%.

struct BookedDamping {
  double booked = 0, exact = 0;  // J
  double lost = 0;               // J, the ball's kinetic energy before minus after
  double steps_per_contact = 0;
};

// `time_step`: the body of the scene's time_step block, besides the characteristic speed.
BookedDamping damped_impact(double restitution, const std::string& time_step) {
  const double r = 0.002, floor_z = -0.01, speed = 0.5;
  const std::string text =
      test::steel_material() + test::steel_pairs(restitution, 0.0) +
      test::box_body(0.01, 0.01, 0.01, "at_rest: true") +
      "particles { name: \"ball\" cavity: \"box\" material: \"steel\" radius: 0.002 " +
      test::explicit_particle({0, 0, floor_z + r + 2e-5}, {0, 0, -speed}) + " }\n" +
      "contact { normal: HERTZ }\n" +
      strf("time_step { %s characteristic_speed: %.17g }\n", time_step.c_str(), speed) +
      "duration: 1\n";
  const Scene scene = test::scene_from_text(text);
  EXPECT_EQ(problems_text(scene), "");
  auto solver = test::make_solver(scene);
  const AtRest rest;
  const SceneSetup& setup = solver->setup();
  const PairLaw<double>& law =
      setup.table.law(setup.particles[0].material, setup.cavities.cavities[0].wall_material);
  const double m = test::particle_mass(7800, r), dt = solver->dt();
  BookedDamping out;
  out.steps_per_contact = solver->time_step().steps_per_contact;
  const double kinetic0 = 0.5 * m * speed * speed;
  bool touched = false;
  for (int k = 0; k < 100000; ++k) {
    const IntervalResult step = solver->advance(dt, rest);
    const ParticleSnapshot s = solver->snapshot();
    const double delta = r - (s.position[0].z - floor_z);
    if (delta > 0) {
      touched = true;
      const double force = -step.end[0].force.z;  // on the ball, along the floor's normal +z
      const double elastic = normal_force(NormalLaw::kHertz, law, delta, 0.0, m, r).elastic;
      out.exact -= (force - elastic) * s.velocity[0].z * dt;
    } else if (touched) {
      out.lost = kinetic0 - 0.5 * m * norm2(s.velocity[0]);
      break;
    }
  }
  out.booked = solver->ledger(rest).normal_damping();
  return out;
}

TEST(LedgerBalance, NormalDampingIsTheWorkItDidAtAnyStep) {
  std::printf("ball shot at a flat at 0.5 m/s, Hertz: booked normal damping, discrete work\n");
  std::printf("  e      steps/contact  booked (J)    booked/work - 1  booked/(KE lost) - 1\n");
  // Hertz steel at 0.5 m/s on a rigid wall: t_c = 1.97e-5 s (time_step.cc's formula).
  const double tc = 2.8683 * std::pow(std::pow(test::particle_mass(7800, 0.002), 2) /
                                          (0.002 * std::pow(2.1e11 / 0.91, 2) * 0.5),
                                      0.2);
  const std::vector<std::pair<double, std::string>> cases = {
      {0.02, ""},
      {0.02, "fraction_of_contact: 0.0625"},
      {0.02, strf("absolute: %.17g allow_unsafe: true", tc / 16)},
      {0.5, ""},
      {0.5, "fraction_of_contact: 0.0625"}};
  for (const auto& [e, time_step] : cases) {
    const BookedDamping b = damped_impact(e, time_step);
    std::printf("  %.2f  %13.1f  %.6e  %+.3e       %+.3e\n", e, b.steps_per_contact, b.booked,
                b.booked / b.exact - 1, b.booked / b.lost - 1);
    ASSERT_GT(b.exact, 0) << "the ball never touched the floor";
    // Round-off: a few hundred steps of sums in double.
    EXPECT_NEAR(b.booked / b.exact, 1.0, 1e-10) << "e = " << e << ", time_step { " << time_step << " }";
  }
}

// ---------------------------------------------------------------------------------------------
// Strongly damped Hertz-Mindlin contacts, e = 0.02 (g = 7.4): the tangential damping time
// m_t/c_t (m_t = 2/7 m*) is a third of the normal one, and damping evaluated at the predicted
// velocity is stable only while c dt/m < 1. The default step keeps half the shortest damping
// time (time_step.h: here 154 steps per contact instead of 64). The shaken box above at e = 0.02,
// at that step and at half of it: the losses by mechanism must agree and the ledger close. At
// 64 steps per contact (c_t dt/m_t = 1.2) the tangential damping ran away: sliding friction 45%
// above the finer run's, tangential damping 4 times, residual 1.6e-2 of the dissipation.
// Tolerances: 40 grains after three periods at two steps follow different paths; over steps of
// 80 to 256 per contact the losses spread by 0.1% (normal), 0.5% (sliding) and 3% (tangential
// damping, a 0.3% share of the input): 0.5%, 2% and 10%.
TEST(LedgerBalance, StronglyDampedMindlinAtTheDefaultStep) {
  const std::string contact = "normal: HERTZ tangential: MINDLIN";
  const LedgerRun coarse = shaken_box(contact, 0, "", 0.02);
  const LedgerRun fine = shaken_box(contact, 0, strf("absolute: %.17g", coarse.dt / 2), 0.02);
  std::printf("MINDLIN, e = 0.02, mu = 0.3, shaken box: the default step and half of it\n");
  std::printf("  steps/contact  residual/dissipated  normal/W  tang./W  slide/W\n");
  for (const LedgerRun* r : {&coarse, &fine})
    std::printf("  %13.1f  %19.3e  %8.5f  %7.5f  %7.5f\n", r->steps_per_contact,
                r->end.residual() / dissipated(r->end), r->end.normal_damping() / r->wall_work,
                r->end.tangential_damping() / r->wall_work, r->end.sliding_friction() / r->wall_work);
  EXPECT_GT(coarse.steps_per_contact, 1.5 / kDefaultFractionOfContact) << "the damping rule did not act";
  EXPECT_LT(std::fabs(coarse.end.residual()), kLedgerResidualLimit * dissipated(coarse.end));
  EXPECT_NEAR(coarse.end.normal_damping() / fine.end.normal_damping(), 1.0, 5e-3);
  EXPECT_NEAR(coarse.end.sliding_friction() / fine.end.sliding_friction(), 1.0, 2e-2);
  EXPECT_NEAR(coarse.end.tangential_damping() / fine.end.tangential_damping(), 1.0, 0.1);
}

}  // namespace
}  // namespace pdsim
