// The CUDA backend's whole state as plain pointers into device memory, passed by value to every
// kernel. Host code (cuda_engine.cc) fills it; kernels (step_kernels.cu) read it. Several
// independent scenes (a batch) share one state: each owns a range of particles padded to whole
// reduction blocks, so a block's sums belong to one scene.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/core/grid_geometry.h"
#include "dem/physics/contact.h"
#include "dem/physics/frame.h"
#include "dem/physics/walls.h"

namespace pdsim::cuda {

constexpr int kBlock = 256;          // threads per block = particles per reduction block
constexpr int kHistory = 16;         // Mindlin history slots per particle (as the CPU backend)
constexpr int kLosses = 5;           // normal, tangential damping, sliding, rolling, stiffness
constexpr int kSceneFields = kLosses + 1;  // then elastic; then 6 per body (wall F, M)
constexpr int kMaxBodiesPerScene = 8;
constexpr int kMaxFields = kSceneFields + 6 * kMaxBodiesPerScene;  // per reduction block
constexpr unsigned long long kNoGuard = ~0ull;

// Kernel phases: a guard recorded in an earlier phase stops every later kernel, so the state
// stays at the offending step. Sequence = 8 * completed steps + phase.
enum Phase : int { kPhaseKick = 0, kPhaseDrift = 1, kPhaseForces = 2, kPhaseBook = 3 };

// A particle's centre and radius, aligned so that one vector load fetches both: the force
// kernel gathers every listed neighbour's, one 16-byte load in float instead of four of 4 bytes.
template <class T>
struct alignas(4 * sizeof(T)) Ball {
  V3<T> x;  // m, body frame
  T r;      // m
};

// The host's separate arrays as balls and back (uploads, downloads, checkpoints).
template <class T>
std::vector<Ball<T>> to_balls(const std::vector<V3<T>>& x, const std::vector<T>& r) {
  std::vector<Ball<T>> out(x.size());
  for (size_t i = 0; i < x.size(); ++i) out[i] = Ball<T>{x[i], r[i]};
  return out;
}

template <class T>
void from_balls(const std::vector<Ball<T>>& balls, std::vector<V3<T>>* x, std::vector<T>* r) {
  x->resize(balls.size());
  r->resize(balls.size());
  for (size_t i = 0; i < balls.size(); ++i) {
    (*x)[i] = balls[i].x;
    (*r)[i] = balls[i].r;
  }
}

struct GuardRecord {
  int kind;      // a GuardKind
  int partner;
  double value;
};

// A body's motion at one step: fictitious accelerations for the particles, world-frame motion
// for the wall power and the wrench.
template <class T>
struct StepFrame {
  FrameAcceleration<T> accel;
  Mat3d rotation;  // body -> world
  V3d velocity;    // m/s, world
  V3d omega;       // rad/s, world
};

struct SceneRecord {
  double losses[kLosses];  // J, since the clock started
  double wall_work;        // J
  double elastic;          // J, at the last force evaluation
  double wall_power;       // W, at the last force evaluation
  int first_body, body_count, first_block, block_count;
};

struct Control {
  unsigned long long steps;      // completed steps since the clock started
  unsigned long long guard_key;  // (sequence << 24) | storage index of the first hit; kNoGuard
  int frame;                     // index of the next step's frame
  int evaluations;               // force evaluations: their parity picks the history buffer
  // [evaluation parity]: 1 to rebuild the neighbour list before that evaluation. Two, because
  // a step's forces phase also drifts the next step (which may flag its slot) while the clock's
  // move clears this step's.
  int rebuild[2];
  unsigned int books_done;       // scenes booked in this step (the last one moves the clock)
};

// What a particle's neighbours read of its motion during the forces, double-buffered: a step's
// forces read one buffer while each particle, its own forces done, drifts into the other for the
// next step, so no barrier separates a drift from the forces before it. Buffer 0 holds the
// state between pieces (io, re-sort, checkpoints); a piece that ends in buffer 1 is copied back
// by its closing kick. Only with DeviceState::drift_in_forces; without, buffer 0 is the only one. Without rotation w and w_pred are never written: both buffers share them.
// Float: `low` holds what each position's rounding left out (compensated.h), null in double;
// buffered with the balls because a contact reads its partner's (compensated_offset).
template <class T>
struct Motion {
  Ball<T>* ball;
  V3<T> *v, *w, *v_pred, *w_pred;
  V3<T>* low;
};

template <class T>
struct DeviceState {
  int n = 0, blocks = 0, scenes = 0, bodies = 0, n_materials = 0;
  int n_surfaces = 0, n_cavities = 0;  // the walls of every scene, and their cavities
  ContactConfig config;
  bool generic_laws = false;  // host side: launch the kernels that read `config` at run time
  bool book_aside = true;     // host side: book a one-scene persistent step during the next one
  // Each step after a piece's first drifts in the forces before it, through the two motion
  // buffers (Motion); off: every step drifts in a phase of its own, in buffer 0.
  bool drift_in_forces = false;
  bool rotation = false, history = false;
  // Threads per particle in the force kernel (1, 2, 4 or 8; 1 with Mindlin
  // history, whose slots are filled in contact order). The force grid has blocks * lanes blocks.
  int lanes = 1;
  // particles, storage order; cavity < 0 marks padding
  Motion<T> motion[2];
  V3<T> *a, *wdot;
  T *mass, *inv_mass, *inv_inertia;
  int *material, *cavity, *id;
  // Mindlin history, double-buffered by evaluation parity; partner: particle id or -1 - surface
  int* partner[2];
  int* contacts[2];
  V3<T>* spring[2];
  T* spring_energy[2];
  // materials, walls, cavities
  const PairLaw<T>* laws;
  const WallSurface<T>* surfaces;
  const int *cav_first_surface, *cav_surface_count, *cav_body, *cav_local_body, *cav_wall_material;
  const T *cav_overlap_limit, *cav_speed_limit2;
  const CavityGrid* grids;
  // grid (fixed capacity per cell) and full Verlet list (column-major: nbr[k * n + i])
  int cells = 0, cell_cap = 0, nbr_cap = 0;
  int rebuild_blocks = 1;  // grid cap of the graph path's rebuild kernels (4 per SM)
  int *cell_count, *cell_slots, *nbr, *nbr_count;
  V3d* x_ref;             // positions at the last list build
  double half_skin2 = 0;  // (skin / 2)^2
  double skin = 0;
  // frames of the steps of the current piece: [frame * bodies + body]
  const StepFrame<T>* frames;
  // reductions, in a fixed order
  // [(half * blocks * lanes + force block) * stride + field]: two halves, by the parity of the
  // step within a launch, so that a step's sums can be booked while the next step writes its own
  double* block_sums;
  int stride = 0;         // kSceneFields + 6 * kMaxBodiesPerScene
  const int* block_scene;
  SceneRecord* scenes_rec;
  unsigned* scene_blocks_done;  // [scene]: force blocks (or groups) finished in this step (the last books)
  // A scene of more than kBlock force blocks is summed by groups of kBlock (scene_booking.cuh):
  // [force block of the group's first] its blocks finished, and its total (stride fields).
  unsigned* group_done;
  double* group_sums;
  double* body_end;       // [body * 6]: wall force and moment, world frame, last evaluation
  double* body_impulse;   // [body * 6]: their time integral over the current interval
  GuardRecord* guard;     // per particle, written only on a hit
  Control* ctl;
  // [parity * scenes + scene]: that scene's list is stale. Control::rebuild says whether any is
  // (the rebuild phases then run); a batch rebuilds the list of those scenes only, at the steps
  // each alone would, so a scene's contacts are summed in the order they are alone.
  int* scene_rebuild;
  unsigned long long* phase_clock = nullptr;  // kClockSlots sums and stamps (phase_clock.cuh), or null
  // This state's copy in device memory. Kernels whose device functions keep a reference to the
  // state take it from there: a reference to a kernel parameter would make every thread copy
  // the whole state (about 0.5 KB) to its local memory first.
  const DeviceState* self;
};

}  // namespace pdsim::cuda
