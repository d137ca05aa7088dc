// Particle state of a backend, structure of arrays, in storage order (re-sorted by cell now and
// then); `id` maps storage back to the scene's order.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <vector>

#include "dem/physics/compensated.h"
#include "dem/physics/vec3.h"

namespace pdsim {

constexpr int kMaxContacts = 16;  // per particle, walls included (Mindlin history slots)

template <class T>
struct ParticleArrays {
  std::vector<V3<T>> x, v, w;        // position, velocity, spin relative to the body
  // Float only (kCarriesLowPart, compensated.h): what x's rounding left out; x + x_low is the
  // position to twice float's precision, and the drift adds to both.
  std::vector<V3<T>> x_low;
  std::vector<V3<T>> a, wdot;        // accelerations at the current step
  // Velocities predicted for the end of the step (v_n + dt a_n): velocity-dependent forces and
  // their losses use them, which keeps the damping and its energy booking second order.
  std::vector<V3<T>> v_pred, w_pred;
  std::vector<T> radius, mass, inv_mass, inv_inertia;
  std::vector<int> material, cavity, id;
  std::vector<uint8_t> probe;
  // Mindlin history: kMaxContacts slots per particle; partner is a particle id or -1 - surface.
  std::vector<int> partner, contacts;
  std::vector<V3<T>> spring;
  std::vector<T> spring_energy;  // J, stored in each slot's spring at the last step

  size_t size() const { return x.size(); }

  // Applies a permutation (new[k] = old[order[k]]) to every per-particle array.
  void permute(const std::vector<int>& order);
};

template <class V>
void permute_vector(std::vector<V>* values, const std::vector<int>& order, int stride) {
  if (values->empty()) return;
  std::vector<V> out(values->size());
  for (size_t k = 0; k < order.size(); ++k)
    for (int s = 0; s < stride; ++s)
      out[k * stride + s] = (*values)[static_cast<size_t>(order[k]) * stride + s];
  values->swap(out);
}

template <class T>
void ParticleArrays<T>::permute(const std::vector<int>& order) {
  for (auto* vec : {&x, &x_low, &v, &w, &a, &wdot, &v_pred, &w_pred}) permute_vector(vec, order, 1);
  for (auto* vec : {&radius, &mass, &inv_mass, &inv_inertia}) permute_vector(vec, order, 1);
  for (auto* vec : {&material, &cavity, &id, &contacts}) permute_vector(vec, order, 1);
  permute_vector(&probe, order, 1);
  permute_vector(&partner, order, kMaxContacts);
  permute_vector(&spring, order, kMaxContacts);
  permute_vector(&spring_energy, order, kMaxContacts);
}

}  // namespace pdsim
