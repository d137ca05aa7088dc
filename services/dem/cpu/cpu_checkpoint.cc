// Checkpoint and restore of the CPU backend: the whole state, storage order included, so that a
// restart continues bit for bit.
#include "dem/core/checkpoint.h"
#include "dem/cpu/cpu_solver.h"

namespace pdsim {

template <class T>
void CpuSolver<T>::checkpoint(std::ostream& out) const {
  CheckpointHeader h;
  h.set_version(1);
  h.set_scene_name(setup_->scene.name());
  h.set_step(step_);
  h.set_time(time_);
  h.set_particles(p_.size());
  h.set_precision(precision_name());
  h.set_scene_hash(setup_->scene_hash);
  h.set_backend(backend_name());
  write_checkpoint_header(out, h);
  const double clock[3] = {time_, elastic_, wall_power_};
  write_block(out, clock, sizeof clock);
  write_block(out, &step_, sizeof step_);
  const std::string ledger = accumulated_.SerializeAsString();
  write_block(out, ledger.data(), ledger.size());
  write_vector(out, wrench_);
  for (const auto* v : {&p_.x, &p_.v, &p_.w, &p_.a, &p_.wdot, &p_.spring}) write_vector(out, *v);
  for (const auto* v : {&p_.radius, &p_.mass, &p_.inv_mass, &p_.inv_inertia}) write_vector(out, *v);
  for (const auto* v : {&p_.material, &p_.cavity, &p_.id, &p_.partner, &p_.contacts}) write_vector(out, *v);
  write_vector(out, p_.probe);
  write_vector(out, p_.spring_energy);
  if (kCarriesLowPart<T>) write_vector(out, p_.x_low);
  const uint8_t listed = neighbors_.built() ? 1 : 0;
  write_block(out, &listed, 1);
  if (listed) write_vector(out, neighbors_.reference());
}

template <class T>
void CpuSolver<T>::restore(std::istream& in) {
  const CheckpointHeader h = read_checkpoint_header(in);
  check_checkpoint_header(h, setup_->scene_hash, p_.size(), precision_name(), backend_name(),
                          setup_->needs_history);
  double clock[3];
  read_block(in, clock, sizeof clock, "clock");
  time_ = clock[0]; elastic_ = clock[1]; wall_power_ = clock[2];
  read_block(in, &step_, sizeof step_, "step");
  uint64_t size = 0;
  in.read(reinterpret_cast<char*>(&size), sizeof size);
  if (!in || size > (1u << 16)) throw std::runtime_error("checkpoint: ledger block is corrupt");
  std::string ledger(size, '\0');
  in.read(ledger.data(), static_cast<std::streamsize>(size));
  if (!in || !accumulated_.ParseFromString(ledger)) throw std::runtime_error("checkpoint: ledger is corrupt");
  read_vector(in, &wrench_, "wrench");
  for (auto* v : {&p_.x, &p_.v, &p_.w, &p_.a, &p_.wdot, &p_.spring}) read_vector(in, v, "particle vectors");
  for (auto* v : {&p_.radius, &p_.mass, &p_.inv_mass, &p_.inv_inertia}) read_vector(in, v, "particle scalars");
  for (auto* v : {&p_.material, &p_.cavity, &p_.id, &p_.partner, &p_.contacts}) read_vector(in, v, "particle ids");
  read_vector(in, &p_.probe, "probes");
  read_vector(in, &p_.spring_energy, "spring energies");
  if (kCarriesLowPart<T>) read_vector(in, &p_.x_low, "position low parts");
  // Rebuild the neighbour list exactly as it was built: from the positions of its last build.
  uint8_t listed = 0;
  read_block(in, &listed, 1, "neighbour list flag");
  neighbors_.invalidate();
  if (listed) {
    std::vector<V3d> reference(p_.size());
    read_vector(in, &reference, "neighbour list reference");
    std::vector<V3<T>> at_build(reference.begin(), reference.end());
    build_neighbors(at_build);
  }
  primed_ = true;
  stopped_.reset();
}

template void CpuSolver<float>::checkpoint(std::ostream&) const;
template void CpuSolver<double>::checkpoint(std::ostream&) const;
template void CpuSolver<float>::restore(std::istream&);
template void CpuSolver<double>::restore(std::istream&);

}  // namespace pdsim
