// Case (c): bench/float/spinning-holes.pbtxt scaled down: a steel disk spinning at 50 rad/s about
// its axis with a torsional vibration, its first --rotating-holes holes (60 mm out) each holding
// --rotating-beads steel beads of 0.5 mm, Hertz-Mindlin with the real steel. The solver works in
// the disk's turning frame, so the centrifugal (150 m/s^2 at the holes), Coriolis and Euler terms
// all act. The beads start as a bed poured outward from the axis (at rest on the holes' outer
// walls, where the spin flings them) and the window is whole periods of the vibration, whose
// frequency is raised from the scene's 200 Hz to kVibration so that a period is 1 ms and the
// Euler term (474 m/s^2 at the holes, above the 45 m/s^2 friction can hold) makes the bed slide.
// Measured: the window's wall work, normal damping, sliding friction and tangential damping,
// and the mean wrench (|F| and the moment about the axis); errors against the converged double
// reference at --rotating-reference steps per contact.
#include <algorithm>
#include <cstdio>

#include "bench/accuracy/sweep.h"
#include "bench/pmb_cylinder_scaled.h"
#include "dem/core/format.h"
#include "dem/core/motion.h"
#include "dem/core/precision_check.h"
#include "dem/scene/scene_io.h"

namespace pdsim::accuracy {
namespace {

constexpr double kVibration = 1000;     // Hz, the torsional vibration (the scene's is 200)
constexpr double kPerturbation = 1e-9;  // m, the perturbed bed's displacement per bead

struct Spin {
  bool single = false;
  double steps = 64;  // per contact
  bool perturbed = false;
  std::string family;
};

std::string spin_config(const Spin& s) {
  return strf("rotating/HERTZ-MINDLIN/%s/spc%g%s", s.single ? "float" : "double", s.steps,
              s.perturbed ? "-perturbed" : "");
}

// The file's disk with its first o.rotating_holes holes, o.rotating_beads beads in each, poured
// outward from the spin axis; the file lists one particle set a hole, in the holes' order (as
// spinning-holes.pbtxt). Throws std::invalid_argument when it has too few holes.
Scene scaled_disk(const SweepOptions& o) {
  Scene scene = load_scene_file(o.rotating_scene);
  Body* disk = scene.mutable_body(0);
  if (disk->motion().spin_size() != 1 || disk->motion().rotation_size() != 1)
    throw std::invalid_argument(o.rotating_scene + ": body `" + disk->name() +
                                "` needs one spin and one rotation (a torsional vibration)");
  if (o.rotating_holes > disk->cavity_size() || o.rotating_holes > scene.particles_size())
    throw std::invalid_argument(strf("--rotating-holes %d: %s has %d holes; give 1 to %d", o.rotating_holes,
                                     o.rotating_scene.c_str(), disk->cavity_size(), disk->cavity_size()));
  disk->mutable_cavity()->DeleteSubrange(o.rotating_holes, disk->cavity_size() - o.rotating_holes);
  scene.mutable_particles()->DeleteSubrange(o.rotating_holes, scene.particles_size() - o.rotating_holes);
  disk->mutable_motion()->mutable_rotation(0)->set_frequency(kVibration);
  const Vec3& axis = disk->motion().spin(0).axis();
  for (ParticleSet& set : *scene.mutable_particles()) {
    set.set_count(static_cast<uint32_t>(o.rotating_beads));
    *set.mutable_packing()->mutable_poured()->mutable_spin_axis() = axis;
  }
  scene.clear_outputs();
  return scene;
}

// The poured bed as explicit beads (poured once, in double on the CPU, so that every run, on any
// backend, starts from the same bed), every bead moved by `by` when it is not zero.
Scene with_poured_bed(const Scene& poured, double by) {
  SolverOptions cpu_double;
  cpu_double.force_double = true;
  std::vector<V3d> bed = ParticleSolver::create(poured, cpu_double)->snapshot().position;
  if (by != 0) bed = perturbed_bed(bed, by);
  Scene scene = poured;
  if (bed.size() != static_cast<size_t>(scene.particles_size()) * scene.particles(0).count())
    throw std::invalid_argument(strf("--rotating-beads %u: the holes took %zu beads in all; give fewer",
                                     scene.particles(0).count(), bed.size()));
  size_t from = 0;
  for (int k = 0; k < scene.particles_size(); ++k) {
    const size_t n = scene.particles(k).count();
    scene = bench::with_bed(scene, std::vector<V3d>(bed.begin() + from, bed.begin() + from + n), k);
    from += n;
  }
  return scene;
}

Scene spin_scene(const Scene& bed, const Spin& s, double dt, double window) {
  Scene scene = bed;
  scene.set_precision(s.single ? FLOAT : DOUBLE);
  if (dt > 0) scene.mutable_time_step()->set_absolute(dt);
  else scene.mutable_time_step()->set_fraction_of_contact(1 / s.steps);
  scene.set_duration(window);
  return scene;
}

Row spin_row(const Spin& s) {
  Row r;
  r.case_name = "rotating";
  r.config = spin_config(s);
  r.family = s.family;
  r.role = s.perturbed ? "perturbed" : "sweep";
  r.precision = s.single ? "float" : "double";
  r.normal = "HERTZ";
  r.tangential = "MINDLIN";
  r.steps_per_contact = s.steps;
  return r;
}

// One run of the window from the bed, as a row (errors left to the caller).
Row spin(const Scene& bed, const Spin& s, const SolverOptions& options, double window) {
  Row r = spin_row(s);
  r.dt = step_dividing(window, SceneSetup(spin_scene(bed, s, 0, window)).time_step.dt);
  const Scene scene = spin_scene(bed, s, r.dt, window);
  auto solver = ParticleSolver::create(scene, options);
  const PrescribedMotion motion(scene);
  r.backend = solver->backend_name();
  r.precision = solver->precision_name();
  const Stopwatch clock;
  try {
    const IntervalResult w = solver->advance(window, motion);
    const V3d axis{scene.body(0).motion().spin(0).axis().x(), scene.body(0).motion().spin(0).axis().y(),
                   scene.body(0).motion().spin(0).axis().z()};
    r.value.q[kWallWork] = w.losses.wall_work();
    r.value.q[kNormalDamping] = w.losses.normal_damping();
    r.value.q[kSlidingFriction] = w.losses.sliding_friction();
    r.value.q[kTangentialDamping] = w.losses.tangential_damping();
    r.value.q[kMeanForce] = norm(w.mean[0].force);
    r.value.q[kAxialMoment] = dot(w.mean[0].moment, axis);
  } catch (const GuardError& e) {
    r.status = std::string("guard: ") + e.what();
  }
  r.wall_s = clock.wall();
  r.cpu_s = clock.cpu();
  r.steps = solver->steps();
  std::fprintf(stderr, "  %-40s %9llu steps %8.2f s (cpu %.2f)  W %.4g  D_n %.4g  D_s %.4g  D_t %.4g J  "
               "|F| %.4g N  M %.4g N m  %s\n",
               r.config.c_str(), static_cast<unsigned long long>(r.steps), r.wall_s, r.cpu_s,
               r.value.q[kWallWork], r.value.q[kNormalDamping], r.value.q[kSlidingFriction],
               r.value.q[kTangentialDamping], r.value.q[kMeanForce], r.value.q[kAxialMoment], r.status.c_str());
  return r;
}

}  // namespace

SweepResult run_rotating_case(const SweepOptions& o) {
  const Scene poured = scaled_disk(o);
  const Scene bed = with_poured_bed(poured, 0);
  const double window = o.rotating_periods / kVibration;
  // Float's resolution of the bed's overlaps (the solver's start-up warning is from 0.25), for
  // reading the float rows.
  const PrecisionCheck check = check_float_resolution(SceneSetup(spin_scene(bed, Spin{}, 0, window)));
  std::fprintf(stderr, "  float resolution / overlap %.3g (%s, %s)\n", check.ratio, check.overlap_kind.c_str(),
               check.cavity.c_str());
  SweepResult out;
  Spin ref_spin{false, o.rotating_reference, false, "HERTZ-MINDLIN reference"};
  Row ref = spin(bed, ref_spin, o.solver, window);
  ref.role = "reference";
  out.rows.push_back(ref);
  out.references.push_back(compare("reference", ref, ref,
                                   strf("converged reference over %.4g s (%g periods of the %g Hz vibration)",
                                        window, o.rotating_periods, kVibration)));
  for (bool single : {false, true})
    for (double n : o.steps_per_contact) {
      const Spin s{single, n, false, single ? "HERTZ-MINDLIN float" : "HERTZ-MINDLIN double"};
      if (spin_config(s) == ref.config) continue;  // the reference itself: error 0 by definition
      Row r = spin(bed, s, o.solver, window);
      r.reference = ref.config;
      r.error = relative_difference(r.value, ref.value);
      out.rows.push_back(r);
    }
  if (o.rotating_noise) {
    Spin moved = ref_spin;
    moved.perturbed = true;
    Row p = spin(with_poured_bed(poured, kPerturbation), moved, o.solver, window);
    p.reference = ref.config;
    p.error = relative_difference(p.value, ref.value);
    out.rows.push_back(p);
    out.references.push_back(compare("perturbation_spread", p, ref,
                                     strf("the same bed, every bead moved by %g m", kPerturbation)));
  }
  return out;
}

}  // namespace pdsim::accuracy
