// --backend: uses pdsim::parse_backend(const std::string&) when solver.h declares it (the CUDA
// backend adds it with Backend::kAuto and kCuda); until then only "cpu" is accepted. The
// detection needs no edit when parse_backend lands: the call below is looked up at
// instantiation (a dependent name), and a failed lookup only removes the overload.
#pragma once

#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "dem/core/solver.h"

namespace pdsim::accuracy {
namespace backend_detail {

// Unqualified lookup from here reaches namespace pdsim, so pdsim::parse_backend is found when
// solver.h declares it.
template <class S, class = void>
struct HasParse : std::false_type {};
template <class S>
struct HasParse<S, std::void_t<decltype(parse_backend(std::declval<const S&>()))>>
    : std::true_type {};

template <class S>
auto call_parse(const S& s) {
  return parse_backend(s);
}

// parse_backend may return the Backend (throwing on a bad name) or an optional-like value.
inline Backend unwrap(Backend b, const std::string&) { return b; }
template <class Optional>
Backend unwrap(const Optional& b, const std::string& name) {
  if (!b) throw std::invalid_argument("--backend " + name + ": unknown backend");
  return *b;
}

}  // namespace backend_detail

// A template so that the branch for the missing function is never instantiated.
template <class S = std::string>
Backend backend_from_flag(const S& name) {
  if constexpr (backend_detail::HasParse<S>::value) {
    return backend_detail::unwrap(backend_detail::call_parse(name), name);
  } else {
    if (name != "cpu")
      throw std::invalid_argument("--backend " + name +
                                  ": this build has only the CPU backend; use --backend cpu");
    return Backend::kCpu;
  }
}

}  // namespace pdsim::accuracy
