// The contact laws a force kernel is compiled for. Each scene's laws (normal x tangential x
// rolling, one of each registered in physics/law_list.h) get their own kernels, so the switches
// of evaluate_contact fold away and a scene computes, and holds registers for, only the laws it
// uses: with LSD + COULOMB the force kernel needs 100 registers in float instead of 128 (ptxas).
// SceneLaws reads the scene's laws at run time instead, in one kernel for all
// (PDSIM_CUDA_GENERIC_LAWS=1, for benchmarks). Host code only besides the kernels' Laws types,
// so that a unit test can check the dispatch without a card.
#pragma once

#include "dem/physics/contact_law.h"

#if defined(__CUDACC__)
#define PDSIM_LAWS_HD __host__ __device__
#else
#define PDSIM_LAWS_HD
#endif

namespace pdsim::cuda {

template <NormalLaw N, TangentialLaw Tg, RollingLaw R>
struct FixedLaws {
  PDSIM_LAWS_HD static constexpr ContactConfig config(const ContactConfig&) { return {N, Tg, R}; }
};

struct SceneLaws {
  PDSIM_LAWS_HD static ContactConfig config(const ContactConfig& scene) { return scene; }
};

// Calls launch(Laws{}) with the Laws type the scene's laws `c` are compiled as (SceneLaws when
// `generic`); the kernel launched is launch's template instance for that type. Every
// combination of registered laws has its instance: the nesting below expands the law lists.
template <class Launch>
void with_laws(const ContactConfig& c, bool generic, Launch&& launch) {
  if (generic) return launch(SceneLaws{});
  on_normal_law(c.normal, [&](auto n) {
    on_tangential_law(c.tangential, [&](auto t) {
      on_rolling_law(c.rolling, [&](auto r) {
        launch(FixedLaws<decltype(n)::value, decltype(t)::value, decltype(r)::value>{});
      });
    });
  });
}

}  // namespace pdsim::cuda

#undef PDSIM_LAWS_HD
