// Checkpoint and restore of the CPU backend: the whole state, storage order included, so that a
// restart continues bit for bit. A restore checks everything first (core/checkpoint_state.h)
// and changes nothing when it refuses the file.
#include "dem/core/checkpoint.h"
#include "dem/core/checkpoint_state.h"
#include "dem/cpu/cpu_solver.h"

namespace pdsim {

template <class T>
void CpuSolver<T>::checkpoint(std::ostream& out) const {
  CheckpointHeader h;
  h.set_version(kCheckpointFormat);
  h.set_scene_name(setup_->scene.name());
  h.set_step(step_);
  h.set_time(time_);
  h.set_particles(p_.size());
  h.set_precision(precision_name());
  h.set_scene_hash(setup_->scene_hash);
  h.set_backend(backend_name());
  CheckpointClock clock;
  clock.time = time_;
  clock.elastic = elastic_;
  clock.wall_power = wall_power_;
  clock.step = step_;
  clock.ledger = accumulated_;
  for (const BodyWrench& w : wrench_) clock.wrench.insert(clock.wrench.end(), {w.force.x, w.force.y, w.force.z, w.moment.x, w.moment.y, w.moment.z});
  const std::vector<V3d>* reference = neighbors_.built() ? &neighbors_.reference() : nullptr;
  write_checkpoint(
      out, h,
      [&](std::ostream& o) {
        write_clock_blocks(o, clock);
        write_particle_blocks(o, p_, reference);
      },
      particle_block_bytes(p_, reference));
}

template <class T>
void CpuSolver<T>::restore(std::istream& in) {
  CheckpointReader file(in);
  check_checkpoint_header(file.header(), setup_->scene.name(), setup_->scene_hash, p_.size(), precision_name(),
                          backend_name(), setup_->needs_history);
  const CheckpointClock clock = read_clock_blocks(file.state(), wrench_.size());
  ParticleArrays<T> p;
  std::vector<V3d> reference;
  const bool listed = read_particle_blocks(file.state(), p_.size(), setup_->needs_history, &p, &reference);
  file.expect_end();
  check_clock(clock, file.header(), *setup_);
  check_particles(p, p_, *setup_, setup_->needs_history);
  if (listed) check_reference(reference, p, *setup_);

  time_ = clock.time;
  elastic_ = clock.elastic;
  wall_power_ = clock.wall_power;
  step_ = clock.step;
  accumulated_ = clock.ledger;
  for (size_t b = 0; b < wrench_.size(); ++b) {
    const double* w = &clock.wrench[b * 6];
    wrench_[b] = BodyWrench{{w[0], w[1], w[2]}, {w[3], w[4], w[5]}};
  }
  p.v_pred.swap(p_.v_pred);
  p.w_pred.swap(p_.w_pred);
  p_ = std::move(p);
  // Rebuild the neighbour list exactly as it was built: from the positions of its last build.
  neighbors_.invalidate();
  if (listed) build_neighbors(std::vector<V3<T>>(reference.begin(), reference.end()));
  primed_ = true;
  stopped_.reset();
}

template void CpuSolver<float>::checkpoint(std::ostream&) const;
template void CpuSolver<double>::checkpoint(std::ostream&) const;
template void CpuSolver<float>::restore(std::istream&);
template void CpuSolver<double>::restore(std::istream&);

}  // namespace pdsim
