// Float against double where float's resolution is tight, on steel (Hertz-Mindlin, E = 210 GPa):
// beads in holes of a disk spinning 60 mm from its axis, where a float position resolves 3.7e-9
// m while a step moves a slow bead by less and a bead pressed on the wall overlaps it by 2.2e-9
// m (a disk spinning at 50 rad/s with a torsional vibration at 1 kHz, four holes, a layer of
// beads just off each hole's outer wall, pressed on it at 15 g and sliding to and fro); a stiff
// bed shaken near the origin and one 0.15 m from it.
//
// Tolerances, each entry its own, as a share of its scale (the entry itself; half the mean
// wrench's largest component for each of its components; the dissipation for the signed
// stiffness term): 10 times float's difference from double as measured, rounded up, never under
// 1e-5 and never over 1% (the precision's goal); 1% where float's own error is near that (the
// runs are short enough that the trajectories have not parted: double against double at a step
// 1e-6 longer agrees to 0.03% on every entry, so what float gives is its own error). Measured on
// the CPU backend (Debian 12, 2 cores of an AMD EPYC, Release; the same with 1, 2 and 4 threads);
// the near bed's also in a build with fused multiply-adds (-march=native -ffp-contract=fast),
// which rounds float otherwise, as a card does, the larger of the two setting the tolerance (they
// differ by up to 4 times). Each run prints every entry beside its tolerance. The CUDA copies of
// these tests hold the same tolerances.
//
// What float needs here (compensated.h, walls.h): the drift carries each position's low part, and
// a contact's geometry is taken from offsets (to the wall's origin, to the partner) with the low
// parts added, so an overlap resolves to a float's spacing at the offset, not at the position.
// Before the drift carried them, float's ledger residual was NaN on such scenes and its normal
// damping up to twice double's; before the contacts used them, the spinning holes' split of the
// tangential loss was 33% and 18% off and the far bed's normal damping 87%.
//
// Budget: about 4 s a backend in Release on the 2-core machine.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "dem/core/format.h"
#include "dem/core/motion.h"
#include "dem/core/precision_check.h"
#include "dem/core/scene_setup.h"
#include "dem/core/solver.h"
#include "scene_builders.h"
#include "test_backend.h"

namespace pdsim {
namespace {

constexpr double kBead = 0.0005;  // m

// Beads on a cylinder of radius `rho` about the hole's axis, just off its outer wall: a patch of
// `arcs` x `levels` at spacing 2.2 radii, centred on the direction away from the disk's axis.
std::string wall_layer(double cx, double cy, double rho, int arcs, int levels) {
  std::string out;
  const double away = std::atan2(cy, cx), step = 2.2 * kBead / rho;
  for (int a = 0; a < arcs; ++a)
    for (int l = 0; l < levels; ++l) {
      const double phi = away + (a - 0.5 * (arcs - 1)) * step;
      const V3d x{cx + rho * std::cos(phi), cy + rho * std::sin(phi),
                  (l - 0.5 * (levels - 1)) * 2.2 * kBead};
      out += test::explicit_particle(x, V3d{}) + " ";
    }
  return out;
}

std::string spinning_holes(const std::string& precision) {
  const double centre = 0.06, hole = 0.004;
  std::string s = "name: \"spinning holes\"\n" + test::steel_material() +
                  test::steel_pairs(0.7, 0.3) + "contact { normal: HERTZ tangential: MINDLIN }\n" +
                  "body { name: \"disk\" motion { spin { axis { z: 1 } rate: 50 } "
                  "rotation { axis { z: 1 } amplitude: 2e-5 frequency: 1000 } }\n";
  std::string sets;
  for (int k = 0; k < 4; ++k) {
    const double cx = centre * std::cos(k * M_PI / 2), cy = centre * std::sin(k * M_PI / 2);
    s += strf(
        "  cavity { name: \"hole%d\" cylinder { center { x: %.17g y: %.17g } axis { z: 1 } "
        "radius: %.17g length: 0.004 } }\n",
        k, cx, cy, hole);
    // 20 um off the wall: the first impacts are at about 0.08 m/s.
    sets += strf(
        "particles { name: \"beads%d\" cavity: \"hole%d\" material: \"steel\" radius: %.17g %s}\n",
        k, k, kBead, wall_layer(cx, cy, hole - kBead - 2e-5, 5, 3).c_str());
  }
  return s + "}\n" + sets + "gravity { y: -9.81 }\nduration: 0.001\nprecision: " + precision + "\n";
}

struct Outcome {
  EnergyLedger ledger;
  BodyWrench mean;  // over the run
};

Outcome run(const std::string& text) {
  const Scene scene = test::scene_from_text(text);
  auto solver = ParticleSolver::create(scene, test::test_options());
  const PrescribedMotion motion(scene);
  const IntervalResult r = test::advance_steps(
      *solver, static_cast<uint64_t>(std::round(scene.duration() / solver->dt())), motion);
  return {solver->ledger(motion), r.mean[0]};
}

// |f - d| <= tolerance x scale; prints the share measured beside the tolerance.
void expect_close(const char* what, double f, double d, double scale, double tolerance) {
  std::printf("  %-26s float %-13.7g double %-13.7g off by %.2e of its scale (tolerance %.0e)\n",
              what, f, d, std::fabs(f - d) / scale, tolerance);
  EXPECT_TRUE(std::isfinite(f)) << what << " is " << f << " in float";
  EXPECT_LE(std::fabs(f - d), tolerance * scale) << what << ": float " << f << ", double " << d;
}

// Each entry's tolerance, a share of its scale (the header says which).
struct Tolerances {
  double wall_work, normal_damping, kinetic, stiffness_term;
  V3d force, moment;  // per component
};

void print(const Outcome& f, const Outcome& d) {
  const EnergyLedger &a = f.ledger, &b = d.ledger;
  std::printf(
      "ledger (float / double): wall work %.6g / %.6g J, normal damping %.6g / %.6g J, tangential "
      "damping %.6g / %.6g J, sliding %.6g / %.6g J, stiffness term %.6g / %.6g J, residual %.3g / "
      "%.3g J\n",
      a.wall_work(), b.wall_work(), a.normal_damping(), b.normal_damping(), a.tangential_damping(),
      b.tangential_damping(), a.sliding_friction(), b.sliding_friction(), a.tangential_stiffness(),
      b.tangential_stiffness(), a.residual(), b.residual());
  const V3d fa = f.mean.force, fb = d.mean.force, ma = f.mean.moment, mb = d.mean.moment;
  std::printf(
      "mean wrench (float / double): F (%.6g %.6g %.6g) / (%.6g %.6g %.6g) N, M (%.6g %.6g %.6g) / "
      "(%.6g %.6g %.6g) N m\n",
      fa.x, fa.y, fa.z, fb.x, fb.y, fb.z, ma.x, ma.y, ma.z, mb.x, mb.y, mb.z);
}

// The wall work, the normal damping, the kinetic energy and the mean wrench; the ledger finite.
void compare_normal(const Outcome& f, const Outcome& d, const Tolerances& tol) {
  const EnergyLedger &a = f.ledger, &b = d.ledger;
  expect_close("wall work", a.wall_work(), b.wall_work(), std::fabs(b.wall_work()), tol.wall_work);
  expect_close("normal damping", a.normal_damping(), b.normal_damping(), b.normal_damping(),
               tol.normal_damping);
  expect_close("kinetic energy", test::kinetic(a), test::kinetic(b), test::kinetic(b), tol.kinetic);
  // Signed and small beside the losses: judged against the whole dissipation.
  expect_close("tangential stiffness term", a.tangential_stiffness(), b.tangential_stiffness(),
               test::dissipated(b), tol.stiffness_term);
  EXPECT_TRUE(std::isfinite(a.residual())) << "the float ledger's residual is " << a.residual();
  const V3d fa = f.mean.force, fb = d.mean.force, ma = f.mean.moment, mb = d.mean.moment;
  const double f_scale = 0.5 * std::max({std::fabs(fb.x), std::fabs(fb.y), std::fabs(fb.z)});
  const double m_scale = 0.5 * std::max({std::fabs(mb.x), std::fabs(mb.y), std::fabs(mb.z)});
  expect_close("mean force x", fa.x, fb.x, f_scale, tol.force.x);
  expect_close("mean force y", fa.y, fb.y, f_scale, tol.force.y);
  expect_close("mean force z", fa.z, fb.z, f_scale, tol.force.z);
  expect_close("mean moment x", ma.x, mb.x, m_scale, tol.moment.x);
  expect_close("mean moment y", ma.y, mb.y, m_scale, tol.moment.y);
  expect_close("mean moment z", ma.z, mb.z, m_scale, tol.moment.z);
}

// The tangential loss's split between damping and sliding, and the ledger's residual.
void compare_tangential(const Outcome& f, const Outcome& d, double tolerance) {
  const EnergyLedger &a = f.ledger, &b = d.ledger;
  expect_close("tangential damping", a.tangential_damping(), b.tangential_damping(),
               b.tangential_damping(), tolerance);
  expect_close("sliding friction", a.sliding_friction(), b.sliding_friction(), b.sliding_friction(),
               tolerance);
  // The residual against double's own (the spinning holes' is 8.7e-4 of the dissipation in
  // double), within the ledger's warning level, 1e-3 of the dissipation.
  expect_close("ledger residual", a.residual(), b.residual(), test::dissipated(b), 1e-3);
}

// Steel beads (three layers of a square patch at spacing 2.2 radii) at rest on the floor of a box
// of half size 3.5 mm centred `height` above the body origin, in a field `g` along -z, the box
// shaken at half the field vertically and at the field horizontally: the grains press, stick and
// slide on the floor and on each other.
std::string shaken_bed(const std::string& precision, double bead, double g, double height) {
  const double half = 0.0035, lift = 0.5 * g / std::pow(2 * M_PI * 300, 2),
               sway = g / std::pow(2 * M_PI * 700, 2);
  std::string s = "name: \"bed\"\n" + test::steel_material() + test::steel_pairs(0.7, 0.3) +
                  "contact { normal: HERTZ tangential: MINDLIN }\n" +
                  strf(
                      "body { name: \"box\" motion { %s translation { axis { x: 1 } amplitude: "
                      "%.17g frequency: 700 } } cavity { name: \"box\" box { center { z: %.17g } "
                      "half_extents { x: %.17g y: %.17g z: %.17g } } } }\n",
                      test::sine_z(lift, 300, M_PI / 2).c_str(), sway, height, half, half, half);
  std::string beads;
  const double spacing = 2.2 * bead;
  const int n = static_cast<int>(2 * (half - bead) / spacing) + 1;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < 3; ++k)  // layers 0.5 um apart, odd ones shifted: they settle at once
        beads +=
            test::explicit_particle(V3d{-half + 1.05 * bead + i * spacing + 0.1 * bead * (k % 2),
                                        -half + 1.05 * bead + j * spacing,
                                        height - half + 1.001 * bead + k * 2.0005 * bead},
                                    V3d{}) +
            " ";
  return s +
         strf("particles { name: \"beads\" cavity: \"box\" material: \"steel\" radius: %.17g %s}\n",
              bead, beads.c_str()) +
         strf("gravity { z: %.17g }\nduration: 0.003\nprecision: ", -g) + precision + "\n";
}

// Measured: wall work 1.9e-4, normal damping 2.4e-5, kinetic energy 6.3e-7, stiffness term
// 5.7e-6 of the dissipation, force x 2.4e-4, y 6.3e-4, moment z 3.7e-4 of their scales; force z
// and moments x, y zero by the layers' symmetry in float and 2e-19 of the scale or less in
// double; the tangential split float's own error near 1% (damping 8.4e-3, sliding 4.3e-3).
TEST(FloatParity, SpinningHolesFarFromTheAxis) {
  const Outcome f = run(spinning_holes("FLOAT")), d = run(spinning_holes("DOUBLE"));
  print(f, d);
  // wall work, normal damping, kinetic energy, stiffness term, force x y z, moment x y z
  compare_normal(f, d, {2e-3, 3e-4, 1e-5, 6e-5, {3e-3, 7e-3, 1e-5}, {1e-5, 1e-5, 4e-3}});
  compare_tangential(f, d, 0.01);
}

double resolution_ratio(const std::string& text) {
  return check_float_resolution(SceneSetup(test::scene_from_text(text))).ratio;
}

// The start-up check (dem/core/precision_check.h): 0.21, within float's resolution.
TEST(FloatParity, SpinningHolesAreWithinFloatsResolution) {
  EXPECT_LE(resolution_ratio(spinning_holes("FLOAT")), kFloatResolutionLimit);
}

// A stiff bed 0.15 m from the origin (0.5 mm beads under 1 g), where a float position resolves
// 1.49e-8 m: the contacts' offsets resolve the resting overlaps of 3.2e-10 m to 1.2e-10 m, as at
// the origin, where the same bed gives the same errors. Measured: wall work 6.7e-4, normal
// damping 2.7e-4, kinetic energy 2.1e-3, stiffness term 1.3e-5 of the dissipation, force x
// 1.2e-5, z 5.3e-4, moment x 4.5e-5, y 7.3e-4, z 1.1e-6 of their scales (force y zero by
// symmetry). The split of the tangential loss is beyond float at that resolution (damping 5.7%,
// sliding 9.8% off, the ledger's residual 1.9e-3 of the dissipation): the start-up check flags it.
TEST(FloatParity, StiffHertzBedFarFromTheOrigin) {
  const std::string f_text = shaken_bed("FLOAT", 0.0005, 9.81, 0.15);
  EXPECT_GT(resolution_ratio(f_text), kFloatResolutionLimit);
  const Outcome f = run(f_text), d = run(shaken_bed("DOUBLE", 0.0005, 9.81, 0.15));
  print(f, d);
  // wall work, normal damping, kinetic energy, stiffness term, force x y z, moment x y z
  compare_normal(f, d, {7e-3, 3e-3, 0.01, 2e-4, {2e-4, 1e-5, 6e-3}, {5e-4, 8e-3, 2e-5}});
}

// Where float resolves a stiff bed (1 mm beads at 20 g near the origin: resting overlaps of
// 7.6e-9 m, 0.03 of float's resolution), float matches double on every entry. Measured, default
// build / fused multiply-adds: wall work 4.3e-5 / 9.4e-5, normal damping 2.2e-4 / 3.3e-4,
// kinetic energy 6.2e-6 / 2.4e-5, stiffness term 1.9e-5 / 2.1e-6 of the dissipation, the mean
// force x 6.2e-7 / 4.8e-7, y 0 / 0, z 3.9e-6 / 1.1e-5 and moment x 4.1e-6 / 1.1e-5, y 1.8e-5 /
// 1.8e-5, z 6.2e-7 / 4.7e-7 of their scales; the tangential loss's split is float's own error
// near 1% (damping 8.0e-3 / 6.5e-3, sliding 5.1e-3 / 4.0e-3), which keeps 1%.
TEST(FloatParity, StiffHertzBedNearTheOrigin) {
  const std::string f_text = shaken_bed("FLOAT", 0.001, 196.2, 0);
  EXPECT_LE(resolution_ratio(f_text), kFloatResolutionLimit);
  const Outcome f = run(f_text), d = run(shaken_bed("DOUBLE", 0.001, 196.2, 0));
  print(f, d);
  // wall work, normal damping, kinetic energy, stiffness term, force x y z, moment x y z
  compare_normal(f, d, {1e-3, 4e-3, 3e-4, 2e-4, {1e-5, 1e-5, 2e-4}, {2e-4, 2e-4, 1e-5}});
  compare_tangential(f, d, 0.01);
}

}  // namespace
}  // namespace pdsim
