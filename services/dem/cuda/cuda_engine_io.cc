// The CUDA engine's host views: ledger, snapshot, checkpoint and restore of one scene, through
// a host copy in the CPU backend's layout (the checkpoint file is laid out as the CPU's).
#include "dem/core/checkpoint.h"
#include "dem/core/checkpoint_state.h"
#include "dem/core/particle_ledger.h"
#include "dem/cuda/cuda_engine.h"
#include "dem/cuda/step_kernels.cuh"

namespace pdsim::cuda {

template <class T>
EnergyLedger CudaEngine<T>::accumulated(size_t k) const {
  std::vector<SceneRecord> rec;
  scenes_rec_.download(stream_, &rec, k, 1);
  EnergyLedger l;
  l.set_normal_damping(rec[0].losses[0]);
  l.set_tangential_damping(rec[0].losses[1]);
  l.set_sliding_friction(rec[0].losses[2]);
  l.set_rolling(rec[0].losses[3]);
  l.set_tangential_stiffness(rec[0].losses[4]);
  l.set_wall_work(rec[0].wall_work);
  l.set_initial_total(slots_[k].initial_total);
  l.set_elastic(rec[0].elastic);
  return l;
}

// Scene k's particles, storage order, in the scene's own cavity and material numbering.
template <class T>
void CudaEngine<T>::download(size_t k, ParticleArrays<T>* p, std::vector<V3d>* reference) const {
  const SceneSlot& s = slots_[k];
  const size_t first = static_cast<size_t>(s.first), count = static_cast<size_t>(s.count);
  std::vector<Ball<T>> balls;
  balls_.download(stream_, &balls, first, count);
  from_balls(balls, &p->x, &p->radius);
  v_.download(stream_, &p->v, first, count); w_.download(stream_, &p->w, first, count);
  a_.download(stream_, &p->a, first, count); wdot_.download(stream_, &p->wdot, first, count);
  mass_.download(stream_, &p->mass, first, count);
  inv_mass_.download(stream_, &p->inv_mass, first, count); inv_inertia_.download(stream_, &p->inv_inertia, first, count);
  material_.download(stream_, &p->material, first, count); cavity_.download(stream_, &p->cavity, first, count);
  id_.download(stream_, &p->id, first, count);
  for (int& m : p->material) m -= s.first_material;
  for (int& c : p->cavity) c -= s.first_cavity;
  p->probe.assign(count, 0);
  for (size_t i = 0; i < count; ++i)
    p->probe[i] = s.setup->particles[static_cast<size_t>(p->id[i])].probe ? 1 : 0;
  if (state_.history) {
    const int cur = evaluations_ & 1;
    partner_[cur].download(stream_, &p->partner, first * kHistory, count * kHistory);
    spring_[cur].download(stream_, &p->spring, first * kHistory, count * kHistory);
    spring_energy_[cur].download(stream_, &p->spring_energy, first * kHistory, count * kHistory);
    contacts_[cur].download(stream_, &p->contacts, first, count);
  }
  if (reference) x_ref_.download(stream_, reference, first, count);
}

template <class T>
void CudaEngine<T>::upload(size_t k, const ParticleArrays<T>& p) {
  const SceneSlot& s = slots_[k];
  const size_t first = static_cast<size_t>(s.first);
  std::vector<int> material = p.material, cavity = p.cavity;
  for (int& m : material) m += s.first_material;
  for (int& c : cavity) c += s.first_cavity;
  balls_.upload(stream_, to_balls(p.x, p.radius), first); v_.upload(stream_, p.v, first); w_.upload(stream_, p.w, first);
  a_.upload(stream_, p.a, first); wdot_.upload(stream_, p.wdot, first);
  mass_.upload(stream_, p.mass, first);
  inv_mass_.upload(stream_, p.inv_mass, first); inv_inertia_.upload(stream_, p.inv_inertia, first);
  material_.upload(stream_, material, first); cavity_.upload(stream_, cavity, first); id_.upload(stream_, p.id, first);
  if (state_.history) {
    const int cur = evaluations_ & 1;
    partner_[cur].upload(stream_, p.partner, first * kHistory);
    spring_[cur].upload(stream_, p.spring, first * kHistory);
    spring_energy_[cur].upload(stream_, p.spring_energy, first * kHistory);
    contacts_[cur].upload(stream_, p.contacts, first);
  }
}

template <class T>
EnergyLedger CudaEngine<T>::ledger(size_t k, const KinematicsSource& kinematics) const {
  ParticleArrays<T> p;
  download(k, &p, nullptr);
  const EnergyLedger acc = accumulated(k);
  return particle_ledger(p, *slots_[k].setup, kinematics, time_, acc, primed_ ? acc.elastic() : 0.0);
}

template <class T>
ParticleSnapshot CudaEngine<T>::snapshot(size_t k) const {
  ParticleArrays<T> p;
  download(k, &p, nullptr);
  return particle_snapshot(p);
}

template <class T>
void CudaEngine<T>::checkpoint(size_t k, std::ostream& out) const {
  const SceneSetup& setup = *slots_[k].setup;
  ParticleArrays<T> p;
  std::vector<V3d> reference;
  download(k, &p, &reference);
  CheckpointHeader h;
  h.set_version(kCheckpointFormat);
  h.set_scene_name(setup.scene.name());
  h.set_step(steps_);
  h.set_time(time_);
  h.set_particles(p.size());
  h.set_precision(sizeof(T) == sizeof(double) ? "double" : "float");
  h.set_scene_hash(setup.scene_hash);
  h.set_backend("cuda");
  std::vector<SceneRecord> rec;
  scenes_rec_.download(stream_, &rec, k, 1);
  CheckpointClock clock;
  clock.time = time_;
  clock.elastic = rec[0].elastic;
  clock.wall_power = rec[0].wall_power;
  clock.step = steps_;
  clock.ledger = accumulated(k);
  clock.ledger.clear_elastic();
  body_end_.download(stream_, &clock.wrench, static_cast<size_t>(slots_[k].first_body) * 6, static_cast<size_t>(setup.body_count) * 6);
  const std::vector<V3d>* listed = primed_ ? &reference : nullptr;
  write_checkpoint(
      out, h,
      [&](std::ostream& o) {
        write_clock_blocks(o, clock);
        write_particle_blocks(o, p, listed);
      },
      particle_block_bytes(p, listed));
}

// Checks everything before it uploads anything (core/checkpoint_state.h): a refused file leaves
// the engine as it was.
template <class T>
void CudaEngine<T>::restore(size_t k, std::istream& in) {
  const SceneSetup& setup = *slots_[k].setup;
  const size_t n = static_cast<size_t>(slots_[k].count);
  CheckpointReader file(in);
  check_checkpoint_header(file.header(), setup.scene.name(), setup.scene_hash, n,
                          sizeof(T) == sizeof(double) ? "double" : "float", "cuda", setup.needs_history);
  const CheckpointClock clock = read_clock_blocks(file.state(), static_cast<size_t>(setup.body_count));
  ParticleArrays<T> p;
  std::vector<V3d> reference;
  const bool listed = read_particle_blocks(file.state(), n, state_.history, &p, &reference);
  file.expect_end();
  ParticleArrays<T> scene;
  download(k, &scene, nullptr);
  check_clock(clock, file.header(), setup);
  check_particles(p, scene, setup, state_.history);
  if (listed) check_reference(reference, p, setup);

  steps_ = clock.step;
  time_ = clock.time;
  // The evaluation parity picks the history buffer: restart on the parity the steps imply.
  evaluations_ = static_cast<int>((steps_ + 1) & 1);
  upload(k, p);
  std::vector<SceneRecord> rec;
  scenes_rec_.download(stream_, &rec, 0, scenes_rec_.size());
  SceneRecord& r = rec[k];
  const EnergyLedger& l = clock.ledger;
  r.losses[0] = l.normal_damping(); r.losses[1] = l.tangential_damping();
  r.losses[2] = l.sliding_friction(); r.losses[3] = l.rolling();
  r.losses[4] = l.tangential_stiffness();
  r.wall_work = l.wall_work();
  r.elastic = clock.elastic;
  r.wall_power = clock.wall_power;
  scenes_rec_.upload(stream_, rec);
  body_end_.upload(stream_, clock.wrench, static_cast<size_t>(slots_[k].first_body) * 6);
  slots_[k].initial_total = l.initial_total();
  Control c = read_control();
  c.steps = steps_;
  c.evaluations = evaluations_;
  c.guard_key = kNoGuard;
  c.rebuild[0] = c.rebuild[1] = 0;  // rebuild_from builds the list; no rebuild is pending after it
  control_.upload(stream_, std::vector<Control>{c});
  rebuild_from(listed ? reference : std::vector<V3d>(p.x.begin(), p.x.end()), k);
  primed_ = true;
}

// Rebuilds the neighbour list as it was built: from the positions of its last build (the
// list's order fixes the summation order, so a restart continues bit for bit).
template <class T>
void CudaEngine<T>::rebuild_from(const std::vector<V3d>& reference, size_t k) {
  const size_t first = static_cast<size_t>(slots_[k].first);
  std::vector<Ball<T>> now;
  balls_.download(stream_, &now, first, reference.size());
  std::vector<Ball<T>> listed = now;
  for (size_t i = 0; i < listed.size(); ++i) listed[i].x = V3<T>(reference[i]);
  balls_.upload(stream_, listed, first);
  set_rebuild(true);
  launch_rebuild(state_, 0, stream_);
  set_rebuild(false);
  check(cudaStreamSynchronize(stream_), "rebuilding the neighbour list");
  balls_.upload(stream_, now, first);
}

#define PDSIM_CUDA_ENGINE_IO(T)                                                           \
  template EnergyLedger CudaEngine<T>::accumulated(size_t) const;                         \
  template void CudaEngine<T>::download(size_t, ParticleArrays<T>*, std::vector<V3d>*) const; \
  template void CudaEngine<T>::upload(size_t, const ParticleArrays<T>&);                  \
  template EnergyLedger CudaEngine<T>::ledger(size_t, const KinematicsSource&) const;     \
  template ParticleSnapshot CudaEngine<T>::snapshot(size_t) const;                        \
  template void CudaEngine<T>::checkpoint(size_t, std::ostream&) const;                   \
  template void CudaEngine<T>::restore(size_t, std::istream&);                            \
  template void CudaEngine<T>::rebuild_from(const std::vector<V3d>&, size_t);
PDSIM_CUDA_ENGINE_IO(float)
PDSIM_CUDA_ENGINE_IO(double)

}  // namespace pdsim::cuda
