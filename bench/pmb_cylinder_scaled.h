// scenarios/pmb-cylinder.pbtxt scaled to N particles, for the benchmarks. The physics is the
// scenario's: the same grains (steel, r 1.5 mm), contact model (LSD k_n 1e5, e 0.6, history-free
// COULOMB with gamma_t 2.0 and mu 0.3), gravity, shaking (15 Hz, 9 mm along the axis, from
// phase 0 unless $PDSIM_BENCH_MOTION_PHASE says otherwise), time step (1.6632569898374998e-06 s)
// and guards. Only the cylinder's radius and length are scaled by (N/1000)^(1/3), so the fill
// fraction stays 1/3 and the bed keeps its shape.
//
// Like the scenario (packing.settle), the balls start as a bed settled under gravity, given as
// explicit particles at rest. Settling the scenario's way (0.2 s at its dt, 120 000 steps, with
// a 55 mm fall at N = 1e5) would take far longer than the benchmark, so settled_bed() makes the
// bed faster: the packer's jittered lattice (lowest sites first) falls under 25 g (the container
// accelerated upwards) at 8 dt (5.6 steps per ball-ball contact) until the kinetic energy is
// past its peak and down to half of it, gravity is ramped back to 1 g over 1000 of those steps
// while the bed lands, and the bed rests at 1 g until its kinetic energy is below 1e-5 J/kg, or
// for 2000 steps. The settling uses the tangential spring (MINDLIN, mu 0.3), which is stable at
// 8 dt; the scenario's history-free COULOMB is not (gamma_t dt / (m/7) is 1.7 per contact there,
// and a deep bed heated itself up to 5e-3 J/kg). The overlap guard (20% of r) holds throughout.
// The bed matches the scenario's own: at N = 1000, 4.05 contacts and 6.63 neighbours closer
// than 2.2 r per ball and a bed 37.1 mm high, against 4.35, 6.6 and 37.3 mm after the
// scenario's settling; at N = 1e5, 4.70 contacts and 8.09 neighbours.
//
// The settled positions are cached (text, %.17g, first line the protocol) in
// $PDSIM_BENCH_BED_DIR/pmb-bed-N.txt when that variable is set: at N = 1e5 settling takes two
// to four minutes on two cores. $PDSIM_BENCH_SETTLE_LOG prints its progress.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "dem/core/format.h"
#include "dem/core/solver.h"
#include "dem/scene/scene_io.h"

namespace pdsim::bench {

constexpr double kPmbDt = 1.6632569898374998e-06;  // scenarios/pmb-cylinder.pbtxt: period / 40082

// Phase of the container's motion x = A sin(2 pi f t + phase), rad: 0 (the scenario's) unless
// $PDSIM_BENCH_MOTION_PHASE says otherwise (pi: the container first accelerates upwards and
// presses the bed onto the base, for a contact-rich benchmark window).
inline double motion_phase_from_env() {
  const char* v = std::getenv("PDSIM_BENCH_MOTION_PHASE");
  return v && *v ? std::atof(v) : 0.0;
}

struct CylinderCase {
  int particles = 1000;
  std::string tangential = "COULOMB";  // the scenario's; MINDLIN only for experiments
  double phase = motion_phase_from_env();
  Backend backend = Backend::kCpu;     // where the bed settles
};

inline double cylinder_scale(int particles) { return std::cbrt(particles / 1000.0); }

// The scaled scenario with the packer's random (unsettled) packing and time step dt.
inline Scene pmb_cylinder_unsettled(const CylinderCase& c, double dt = kPmbDt) {
  const double s = cylinder_scale(c.particles);
  const std::string text = strf(R"(
name: "pmb-cylinder-%d"
material { name: "steel" density: 7850 youngs_modulus: 210e9 poisson_ratio: 0.3 }
interaction { material_a: "steel" material_b: "steel" restitution: 0.6 friction: 0.3 }
interaction { material_a: "steel" material_b: "wall" restitution: 0.6 friction: 0.3 }
contact { normal: LSD tangential: %s lsd_stiffness: 1e5 coulomb_viscosity: 2.0 }
gravity { z: -9.81 }
body {
  name: "container"
  motion { translation { axis { z: 1 } amplitude: 0.009 frequency: 15 phase: %.17g } }
  cavity { name: "cylinder"
           cylinder { center { z: %.17g } axis { z: 1 } radius: %.17g length: %.17g } }
}
particles { name: "balls" cavity: "cylinder" material: "steel" radius: 0.0015 count: %d
            packing { seed: 1 } }
time_step { absolute: %.17g min_steps_per_contact: %g }
guards { max_overlap_fraction: 0.2 }
duration: 1.2
)",
                                c.particles, c.tangential.c_str(), c.phase, 0.03 * s, 0.015 * s, 0.06 * s,
                                c.particles, dt, dt > 1.5 * kPmbDt ? 4.0 : 0.0);
  return parse_scene_text(text, "pmb-cylinder-scaled");
}

// Scene `scene` with the balls of particle set `set_index` at rest at `bed` (body frame),
// replacing its packing.
inline Scene with_bed(Scene scene, const std::vector<V3d>& bed, int set_index = 0) {
  ParticleSet* set = scene.mutable_particles(set_index);
  set->clear_count();
  set->clear_packing();
  set->clear_explicit_();
  for (const V3d& x : bed) {
    ExplicitParticle* e = set->add_explicit_();
    e->mutable_position()->set_x(x.x);
    e->mutable_position()->set_y(x.y);
    e->mutable_position()->set_z(x.z);
  }
  return scene;
}

// Settling kinematics: the container at rest but accelerated upwards so that gravity is g_factor
// times the real one, g_factor ramping linearly from `from` to `to` over [t0, t1].
class HeavyGravity : public KinematicsSource {
 public:
  HeavyGravity(double from, double to, double t0, double t1) : a_(from), b_(to), t0_(t0), t1_(t1) {}
  BodyKinematics at(int, double t) const override {
    const double f = t <= t0_ ? a_ : t >= t1_ ? b_ : a_ + (b_ - a_) * (t - t0_) / (t1_ - t0_);
    BodyKinematics k;
    k.acceleration = V3d{0, 0, (f - 1) * 9.81};
    return k;
  }

 private:
  double a_, b_, t0_, t1_;
};

struct SettleProtocol {
  double g_factor = 25;        // gravity while the lattice collapses, in g
  int dt_factor = 8;           // settling step / the scenario's step (5.6 steps per contact)
  int chunk = 250;             // steps between stillness checks
  double collapse_drop = 0.5;  // the heavy phase ends when the kinetic energy is this x its peak
  int collapse_max = 20000;
  int ramp_steps = 1000;       // g_factor -> 1 g, linear
  double rest_still = 1e-5;    // J/kg: ends the rest at 1 g (the scenario's settle ends at 6e-6)
  int rest_max = 2000;
  std::string tangential = "MINDLIN";  // COULOMB is unstable at 8 dt (see above)
  std::string key() const {
    return strf("v4 g%g dt%d c%d d%g m%d r%d s%g m%d %s", g_factor, dt_factor, chunk, collapse_drop,
                collapse_max, ramp_steps, rest_still, rest_max, tangential.c_str());
  }
};

// Settled ball centres (body frame) for case c, by the protocol above; read from / written to
// $PDSIM_BENCH_BED_DIR when set.
inline std::vector<V3d> settled_bed(const CylinderCase& c, const SettleProtocol& p = {}) {
  const char* dir = std::getenv("PDSIM_BENCH_BED_DIR");
  const std::string path =
      dir && *dir ? std::string(dir) + "/pmb-bed-" + std::to_string(c.particles) + ".txt" : "";
  const std::string key = p.key() + " n" + std::to_string(c.particles);
  std::vector<V3d> bed;
  if (!path.empty()) {
    std::ifstream in(path);
    std::string line;
    if (in && std::getline(in, line) && line == key) {
      V3d x;
      while (in >> x.x >> x.y >> x.z) bed.push_back(x);
      if (bed.size() == static_cast<size_t>(c.particles)) return bed;
      bed.clear();
    }
  }
  CylinderCase settle = c;
  settle.tangential = p.tangential;
  const Scene settle_scene = pmb_cylinder_unsettled(settle, p.dt_factor * kPmbDt);
  SolverOptions options;
  options.backend = c.backend;
  auto solver = ParticleSolver::create(settle_scene, options);
  const double dt = solver->dt(), mass = static_cast<double>(c.particles) * 4.0 / 3.0 * M_PI *
                                               std::pow(0.0015, 3) * 7850;
  auto specific_ke = [&](const KinematicsSource& k) {
    return solver->ledger(k).kinetic_translation() / mass;
  };
  const bool log = std::getenv("PDSIM_BENCH_SETTLE_LOG") != nullptr;  // progress on stderr
  const HeavyGravity heavy(p.g_factor, p.g_factor, 0, 0);
  int collapse = 0, rest = 0;
  double peak = 0;
  while (collapse < p.collapse_max) {
    solver->advance(p.chunk * dt, heavy);
    collapse += p.chunk;
    const double ke = specific_ke(heavy);
    if (log) std::fprintf(stderr, "collapse %d %.3g\n", collapse, ke);
    peak = std::max(peak, ke);
    if (ke < p.collapse_drop * peak) break;
  }
  const double t0 = solver->time(), t1 = t0 + p.ramp_steps * dt;
  const HeavyGravity ramp(p.g_factor, 1, t0, t1);
  solver->advance(p.ramp_steps * dt, ramp);
  const HeavyGravity one(1, 1, 0, 0);
  while (rest < p.rest_max) {
    solver->advance(p.chunk * dt, one);
    rest += p.chunk;
    const double ke = specific_ke(one);
    if (log) std::fprintf(stderr, "rest %d %.3g\n", rest, ke);
    if (ke < p.rest_still) break;
  }
  std::fprintf(stderr,
               "pmb-cylinder N=%d: settled in %d + %d + %d steps of %.4g s, "
               "kinetic energy %.3g J/kg\n",
               c.particles, collapse, p.ramp_steps, rest, dt, specific_ke(one));
  const ParticleSnapshot s = solver->snapshot();
  bed = s.position;
  if (!path.empty()) {  // written aside and renamed, so that a reader never sees half a bed
    const std::string part = path + ".part";
    {
      std::ofstream out(part);
      out << key << '\n';
      out.precision(17);
      for (const V3d& x : bed) out << x.x << ' ' << x.y << ' ' << x.z << '\n';
    }
    std::rename(part.c_str(), path.c_str());
  }
  return bed;
}

// The scaled scenario, its balls at rest in the settled bed; the motion starts at c.phase.
inline Scene pmb_cylinder_scene(const CylinderCase& c) {
  return with_bed(pmb_cylinder_unsettled(c), settled_bed(c));
}

}  // namespace pdsim::bench
