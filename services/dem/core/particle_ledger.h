// Views of a particle state that every backend (the CUDA one on its host copy) derives the same
// way: the energy ledger (kinetic and potential energy need the body's motion at the instant;
// losses and wall work come accumulated from the backend) and the snapshot in scene order.
#pragma once

#include "dem/core/kinematics.h"
#include "dem/core/ledger_check.h"
#include "dem/core/scene_setup.h"
#include "dem/core/solver.h"
#include "dem/cpu/particle_arrays.h"
#include "results.pb.h"

namespace pdsim {

template <class T>
EnergyLedger particle_ledger(const ParticleArrays<T>& p, const SceneSetup& setup,
                             const KinematicsSource& kinematics, double time,
                             const EnergyLedger& accumulated, double elastic) {
  EnergyLedger l = accumulated;
  double kt = 0, kr = 0, pot = 0, own = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const int body = setup.cavities.cavities[static_cast<size_t>(p.cavity[i])].body;
    const BodyKinematics k = kinematics.at(body, time);
    const V3d omega = k.rotation.apply_transpose(k.omega);
    const V3d r(p.x[i]);
    const V3d v = k.rotation.apply_transpose(k.velocity) + cross(omega, r) + V3d(p.v[i]);
    const double m = static_cast<double>(p.mass[i]);
    kt += 0.5 * m * norm2(v);
    own += 0.5 * m * norm2(V3d(p.v[i]));
    if (setup.needs_rotation) {
      kr += 0.5 / static_cast<double>(p.inv_inertia[i]) * norm2(V3d(p.w[i]) + omega);
      own += 0.5 / static_cast<double>(p.inv_inertia[i]) * norm2(V3d(p.w[i]));
    }
    pot -= m * dot(setup.gravity, k.position + k.rotation.apply(r));
  }
  l.set_kinetic_translation(kt);
  l.set_kinetic_rotation(kr);
  l.set_kinetic_relative(own);
  l.set_potential_gravity(pot);
  l.set_elastic(elastic);
  l.set_residual(kt + kr + pot + l.elastic() + total_dissipation(l) - l.wall_work() -
                 l.initial_total());
  return l;
}

template <class T>
ParticleSnapshot particle_snapshot(const ParticleArrays<T>& p) {
  const size_t n = p.size();
  ParticleSnapshot s;
  s.position.resize(n); s.velocity.resize(n); s.spin.resize(n);
  s.radius.resize(n); s.cavity.resize(n); s.probe.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const size_t k = static_cast<size_t>(p.id[i]);
    s.position[k] = V3d(p.x[i]);
    s.velocity[k] = V3d(p.v[i]);
    s.spin[k] = V3d(p.w[i]);
    s.radius[k] = static_cast<double>(p.radius[i]);
    s.cavity[k] = p.cavity[i];
    s.probe[k] = p.probe[i] != 0;
  }
  return s;
}

}  // namespace pdsim
