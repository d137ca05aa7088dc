// The state blocks of a particle-solver checkpoint, one layout for both backends, and what a
// restore checks before it trusts them: every index in range, every value finite, what the
// scene fixes (radius, mass, material, cavity, probes) equal to the scene's, positions inside
// their cavity, speeds within the guards. A failed check throws BadFileError("checkpoint",
// "particle 17's cavity index -1 is out of range 0..1") and the solver keeps its state.
#pragma once

#include <cstdint>
#include <istream>
#include <ostream>
#include <vector>

#include "dem/core/checkpoint.h"
#include "dem/core/scene_setup.h"
#include "dem/cpu/particle_arrays.h"

namespace pdsim {

// The clock and books that come with the particles.
struct CheckpointClock {
  double time = 0, elastic = 0, wall_power = 0;
  uint64_t step = 0;
  EnergyLedger ledger;
  std::vector<double> wrench;  // 6 per body: the last step's wrench (force, moment)
};

void write_clock_blocks(std::ostream& out, const CheckpointClock& c);
// `bodies`: the scene's, which sizes the wrench block.
CheckpointClock read_clock_blocks(std::istream& in, size_t bodies);

template <class T>
void write_particle_blocks(std::ostream& out, const ParticleArrays<T>& p, const std::vector<V3d>* reference);
// The bytes write_particle_blocks writes (the size hint of write_checkpoint).
template <class T>
size_t particle_block_bytes(const ParticleArrays<T>& p, const std::vector<V3d>* reference);
// Reads into `p` as sized for `n` particles (with history: its slots); `reference` gets the
// neighbour list's build positions when the file has them (returns whether it did).
template <class T>
bool read_particle_blocks(std::istream& in, size_t n, bool history, ParticleArrays<T>* p, std::vector<V3d>* reference);

// The checks of a restore. `scene` is the solver's own state (any storage order: matched by id)
// for the values the scene fixes.
void check_clock(const CheckpointClock& c, const CheckpointHeader& h, const SceneSetup& setup);
template <class T>
void check_particles(const ParticleArrays<T>& restored, const ParticleArrays<T>& scene, const SceneSetup& setup,
                     bool history);
template <class T>
void check_reference(const std::vector<V3d>& reference, const ParticleArrays<T>& restored, const SceneSetup& setup);

}  // namespace pdsim
