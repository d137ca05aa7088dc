#include "dem/core/guard_report.h"

#include "dem/core/format.h"

namespace pdsim {

const char* guard_name(GuardKind kind) {
  switch (kind) {
    case GuardKind::kOverlap: return "overlap";
    case GuardKind::kEscape: return "escape";
    case GuardKind::kContacts:
    case GuardKind::kNeighbors:
    case GuardKind::kCellFull: return "contacts";
    case GuardKind::kNan: return "nan";
    case GuardKind::kSpeed: return "speed";
    case GuardKind::kNone: break;
  }
  return "none";
}

namespace {

std::string guard_detail(const SceneSetup& s, const GuardHit& h, int cavity) {
  switch (h.kind) {
    case GuardKind::kOverlap:
      return strf("overlap of %.3g of the radius with %s %d (limit %g): the step is too large for "
                  "these impact speeds or stiffness; reduce time_step or raise "
                  "guards.max_overlap_fraction", h.value, h.partner >= 0 ? "particle" : "wall surface",
                  h.partner >= 0 ? h.partner : -1 - h.partner, s.guards.max_overlap_fraction);
    case GuardKind::kEscape:
      return strf("centre %.3g m outside wall surface %d of cavity `%s`: the particle escaped; "
                  "reduce the time step or check the initial positions", -h.value, h.partner,
                  s.cavities.cavities[static_cast<size_t>(cavity)].name.c_str());
    case GuardKind::kContacts:
      return strf("more than %d simultaneous contacts: the size ratio is too large for the history "
                  "store", static_cast<int>(h.value) - 1);
    case GuardKind::kNeighbors:
      return strf("%d neighbours within reach, more than the CUDA neighbour list holds: the size "
                  "ratio is too large or particles are crushed together; reduce the time step",
                  static_cast<int>(h.value));
    case GuardKind::kCellFull:
      return strf("%d particles in one grid cell, more than the CUDA grid holds: particles are "
                  "crushed together; reduce the time step", static_cast<int>(h.value));
    case GuardKind::kNan:
      return "position or velocity is not finite; reduce the time step";
    case GuardKind::kSpeed:
      return strf("speed %.4g m/s relative to the body exceeds guards.max_speed = %g m/s; reduce "
                  "the time step or raise the limit", h.value, s.guards.max_speed);
    case GuardKind::kNone: break;
  }
  return "no guard";
}

}  // namespace

GuardEvent guard_event(const SceneSetup& setup, const GuardHit& hit, int particle, int cavity,
                       uint64_t step, double time) {
  GuardEvent e;
  e.set_guard(guard_name(hit.kind));
  e.set_step(step);
  e.set_time(time);
  e.set_particle(static_cast<uint32_t>(particle));
  const std::string head = strf("guard `%s` stopped the run at step %llu (t = %.6g s): particle %d: ",
                                guard_name(hit.kind), static_cast<unsigned long long>(step), time,
                                particle);
  e.set_message(head + guard_detail(setup, hit, cavity));
  return e;
}

}  // namespace pdsim
