// The contact laws a force kernel is compiled for. Each scene's laws (normal x tangential x
// rolling: 12 sets) get their own kernels, so the switches of evaluate_contact fold away and a
// scene computes, and holds registers for, only the laws it uses: with LSD + COULOMB the force
// kernel needs 100 registers in float instead of 128 (ptxas). SceneLaws reads the scene's laws
// at run time instead, in one kernel for all (PDSIM_CUDA_GENERIC_LAWS=1, for benchmarks).
#pragma once

#include "dem/physics/contact_law.h"

namespace pdsim::cuda {

template <NormalLaw N, TangentialLaw Tg, RollingLaw R>
struct FixedLaws {
  __host__ __device__ static constexpr ContactConfig config(const ContactConfig&) { return {N, Tg, R}; }
};

struct SceneLaws {
  __host__ __device__ static ContactConfig config(const ContactConfig& scene) { return scene; }
};

namespace detail {

template <NormalLaw N, TangentialLaw Tg, class Launch>
void with_rolling(RollingLaw r, Launch& launch) {
  if (r == RollingLaw::kConstantTorque) launch(FixedLaws<N, Tg, RollingLaw::kConstantTorque>{});
  else launch(FixedLaws<N, Tg, RollingLaw::kNone>{});
}

template <NormalLaw N, class Launch>
void with_tangential(const ContactConfig& c, Launch& launch) {
  switch (c.tangential) {
    case TangentialLaw::kCoulomb: return with_rolling<N, TangentialLaw::kCoulomb>(c.rolling, launch);
    case TangentialLaw::kMindlin: return with_rolling<N, TangentialLaw::kMindlin>(c.rolling, launch);
    default: return with_rolling<N, TangentialLaw::kNone>(c.rolling, launch);
  }
}

}  // namespace detail

// Calls launch(Laws{}) with the Laws type the scene's laws `c` are compiled as (SceneLaws when
// `generic`); the kernel launched is launch's template instance for that type.
template <class Launch>
void with_laws(const ContactConfig& c, bool generic, Launch&& launch) {
  if (generic) return launch(SceneLaws{});
  if (c.normal == NormalLaw::kLsd) return detail::with_tangential<NormalLaw::kLsd>(c, launch);
  detail::with_tangential<NormalLaw::kHertz>(c, launch);
}

}  // namespace pdsim::cuda
