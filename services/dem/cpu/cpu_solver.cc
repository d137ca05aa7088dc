#include "dem/cpu/cpu_solver.h"

#include <cmath>
#include <cstdio>

#include <stdexcept>

#include "dem/core/body_frame.h"
#include "dem/core/format.h"
#include "dem/core/particle_ledger.h"
#include "dem/physics/compensated.h"

namespace pdsim {
namespace {

constexpr size_t kBlock = 256;             // particles per reduction block
constexpr double kSkin = 0.2;              // neighbour-list skin, in largest radii
// Below this many particles a thread team costs more than it saves (measured: one grain took
// 150 us per step with two threads, 8 us with one).
constexpr size_t kParallelMin = 2048;

template <class T>
WallSurface<T> to_precision(const WallSurface<double>& s) {
  return {s.kind, V3<T>(s.origin), V3<T>(s.direction), static_cast<T>(s.radius)};
}


V3d rotate(const Mat3d& r, const V3d& v) { return r.apply(v); }

}  // namespace

template <class T>
CpuSolver<T>::CpuSolver(std::shared_ptr<const SceneSetup> setup, uint64_t resort_every)
    : ParticleSolver(std::move(setup)), config_(setup_->table.config()), resort_every_(resort_every) {
  const SceneSetup& s = *setup_;
  n_materials_ = s.table.size();
  for (int a = 0; a < n_materials_; ++a)
    for (int b = 0; b < n_materials_; ++b) laws_.push_back(PairLaw<T>(s.table.law(a, b)));
  for (const WallSurface<double>& w : s.cavities.surfaces) surfaces_.push_back(to_precision<T>(w));
  for (const CavityModel& c : s.cavities.cavities) {
    if (c.surface_count > 32) throw std::logic_error("cavity `" + c.name + "` has more than 32 surfaces (near_walls_ holds 32)");
    cavity_first_surface_.push_back(c.first_surface);
    cavity_surface_count_.push_back(c.surface_count);
    cavity_body_.push_back(c.body);
  }
  const size_t n = s.particles.size();
  for (size_t i = 0; i < n; ++i) {
    const ParticleInit& q = s.particles[i];
    const double m = s.table.material(q.material).density() * 4.0 / 3.0 * M_PI * std::pow(q.radius, 3);
    p_.x.push_back(V3<T>(q.position));
    if (kCarriesLowPart<T>) p_.x_low.push_back(V3<T>(q.position - V3d(p_.x.back())));
    p_.v.push_back(V3<T>(q.velocity));
    p_.w.push_back(s.needs_rotation ? V3<T>(q.spin) : V3<T>{});
    p_.radius.push_back(static_cast<T>(q.radius));
    p_.mass.push_back(static_cast<T>(m));
    p_.inv_mass.push_back(static_cast<T>(1 / m));
    p_.inv_inertia.push_back(static_cast<T>(1 / (0.4 * m * q.radius * q.radius)));
    p_.material.push_back(q.material);
    p_.cavity.push_back(q.cavity);
    p_.id.push_back(static_cast<int>(i));
    p_.probe.push_back(q.probe ? 1 : 0);
  }
  p_.a.assign(n, V3<T>{});
  p_.wdot.assign(n, V3<T>{});
  p_.v_pred.assign(n, V3<T>{});
  p_.w_pred.assign(n, V3<T>{});
  own_.assign(n, GrainSums{});
  if (s.needs_history) {
    p_.partner.assign(n * kMaxContacts, 0);
    p_.spring.assign(n * kMaxContacts, V3<T>{});
    p_.spring_energy.assign(n * kMaxContacts, T(0));
    p_.contacts.assign(n, 0);
    new_partner_ = p_.partner;
    new_spring_ = p_.spring;
    new_spring_energy_ = p_.spring_energy;
    new_contacts_ = p_.contacts;
  }
  double max_radius = 0;
  for (const ParticleInit& q : s.particles) max_radius = std::max(max_radius, q.radius);
  neighbors_.configure(kSkin * max_radius);
  grid_.configure(s.cavities, s.particles, neighbors_.skin());
  kin_.assign(static_cast<size_t>(s.body_count), BodyKinematics{});
  frame_.assign(static_cast<size_t>(s.body_count), FrameAcceleration<T>{});
  wrench_.assign(static_cast<size_t>(s.body_count), BodyWrench{});
  const size_t blocks = (n + kBlock - 1) / kBlock;
  block_acc_.assign(blocks * (kBodyBase + 6 * static_cast<size_t>(s.body_count)), 0.0);
  block_hit_.assign(blocks, BlockHit{});
}

template <class T>
std::string CpuSolver<T>::precision_name() const {
  return sizeof(T) == sizeof(double) ? "double" : "float";
}

template <class T>
void CpuSolver<T>::update_frames(const KinematicsSource& kinematics, double t) {
  for (size_t b = 0; b < kin_.size(); ++b) {
    kin_[b] = kinematics.at(static_cast<int>(b), t);
    frame_[b] = body_frame<T>(kin_[b], setup_->gravity);
  }
}

template <class T>
V3<T>* CpuSolver<T>::history_slot(size_t i, int partner, BlockHit* hit) {
  if (p_.partner.empty()) return nullptr;
  const size_t base = i * kMaxContacts;
  int& count = new_contacts_[i];
  if (count >= kMaxContacts) {
    if (hit->kind == 0) *hit = {static_cast<int>(i), 3, static_cast<double>(count + 1), partner};
    return nullptr;
  }
  V3<T> carried{};
  for (int k = 0; k < p_.contacts[i]; ++k)
    if (p_.partner[base + k] == partner) { carried = p_.spring[base + k]; break; }
  new_partner_[base + count] = partner;
  new_spring_[base + count] = carried;
  return &new_spring_[base + count++];
}

template <class T>
void CpuSolver<T>::wall_contacts(size_t i, T dt, GrainSums* sums, double* acc, BlockHit* hit) {
  const int c = p_.cavity[i];
  const V3<T> xi = p_.x[i];
  const T ri = p_.radius[i];
  V3<T> fw{}, tw{};
  for (uint32_t near = near_walls_[i]; near != 0; near &= near - 1) {
    const int s = cavity_first_surface_[c] + __builtin_ctz(near);  // ascending: the CUDA backend's order
    ContactGeometry<T> g;
    T d;
    if constexpr (kCarriesLowPart<T>) d = surface_distance(surfaces_[s], xi, p_.x_low[i], &g.n);
    else d = surface_distance(surfaces_[s], xi, &g.n);
    if (d >= ri) continue;
    if (d < T(0) && hit->kind == 0) *hit = {static_cast<int>(i), 2, static_cast<double>(d), s};
    g.delta = ri - d;
    if (g.delta > T(setup_->guards.max_overlap_fraction) * ri && hit->kind == 0)
      *hit = {static_cast<int>(i), 1, static_cast<double>(g.delta / ri), -1 - s};
    g.arm_i = d > T(0) ? d : T(0);
    g.r_eff = ri;
    g.m_eff = p_.mass[i];
    const ContactMotion<T> m{p_.v_pred[i], p_.w_pred[i], V3<T>{}, p_.v[i], p_.w[i], V3<T>{}};
    const int wall_material = setup_->cavities.cavities[c].wall_material;
    const PairLaw<T>& law = laws_[p_.material[i] * n_materials_ + wall_material];
    V3<T>* slot = history_slot(i, -1 - s, hit);
    const ContactResult<T> r = evaluate_contact(config_, law, g, m, slot, dt);
    fw += r.force;
    tw += r.torque;
    sums->damping += r.damping_force;
    book_contact(r, slot, 1.0, acc);
  }
  sums->force += fw;
  sums->torque += tw;
  // The walls get the opposite force and the opposite angular impulse about the body origin.
  double* body = acc + kBodyBase + 6 * cavity_body_[c];
  const V3<T> moment = cross(xi, fw) + tw;
  body[0] -= fw.x; body[1] -= fw.y; body[2] -= fw.z;
  body[3] -= moment.x; body[4] -= moment.y; body[5] -= moment.z;
}

template <class T>
void CpuSolver<T>::particle_contacts(size_t i, T dt, GrainSums* sums, double* acc, BlockHit* hit) {
  const V3<T> xi = p_.x[i];
  const T ri = p_.radius[i];
  const T overlap_limit = T(setup_->guards.max_overlap_fraction);
  for (size_t k = neighbors_.first(i); k < neighbors_.first(i + 1); ++k) {
    const size_t j = neighbors_.partner(k);
    V3<T> d = xi - p_.x[j];
    const T reach = ri + p_.radius[j];
    T dist2 = norm2(d);
    pair_touching_[k] = 0;
    if constexpr (kCarriesLowPart<T>) {
      if (dist2 >= reach * reach * T(kLowPartGate)) continue;
      d = compensated_offset(xi, p_.x_low[i], p_.x[j], p_.x_low[j]);
      dist2 = norm2(d);
    }
    if (dist2 >= reach * reach || dist2 <= T(0)) continue;
    const T dist = std::sqrt(dist2);
    // dist2 < reach^2 does not make reach - dist positive: in float the root often rounds to
    // reach itself, and a contact of zero overlap divided by it (the Hertz stiffness term).
    if (dist >= reach) continue;
    ContactGeometry<T> g;
    g.n = d * (T(1) / dist);
    g.delta = reach - dist;
    const T r_small = ri < p_.radius[j] ? ri : p_.radius[j];
    if (g.delta > overlap_limit * r_small && hit->kind == 0)
      *hit = {static_cast<int>(i), 1, static_cast<double>(g.delta / r_small), p_.id[j]};
    g.arm_i = ri - T(0.5) * g.delta;
    g.arm_j = p_.radius[j] - T(0.5) * g.delta;
    g.r_eff = ri * p_.radius[j] / reach;
    g.m_eff = p_.mass[i] * p_.mass[j] / (p_.mass[i] + p_.mass[j]);
    const ContactMotion<T> m{p_.v_pred[i] - p_.v_pred[j], p_.w_pred[i], p_.w_pred[j],
                             p_.v[i] - p_.v[j], p_.w[i], p_.w[j]};
    const PairLaw<T>& law = laws_[p_.material[i] * n_materials_ + p_.material[j]];
    V3<T>* slot = history_slot(i, p_.id[j], hit);
    const ContactResult<T> r = evaluate_contact(config_, law, g, m, slot, dt);
    sums->force += r.force;
    sums->torque += r.torque;
    sums->damping += r.damping_force;
    pair_force_[k] = r.force;
    pair_torque_[k] = r.torque_j;
    pair_damping_[k] = r.damping_force;
    pair_touching_[k] = 1;
    book_contact(r, slot, 1.0, acc);
  }
}

// acc: the block's sums (losses, then elastic); share: of the contact's energies to book here.
template <class T>
void CpuSolver<T>::book_contact(const ContactResult<T>& r, const V3<T>* slot, double share,
                                double* acc) {
  if (slot) new_spring_energy_[static_cast<size_t>(slot - new_spring_.data())] = r.spring;
  acc[0] += share * r.loss_normal;
  acc[1] += share * r.loss_tangential;
  acc[2] += share * r.loss_sliding;
  acc[3] += share * r.loss_rolling;
  acc[4] += share * r.loss_stiffness;
  acc[kLosses] += share * r.elastic;
}

// A contact that opened since the last step takes its spring's energy with it: the tangential
// traction relaxes as the contact area vanishes. Booked as sliding friction.
template <class T>
void CpuSolver<T>::book_released_springs(size_t i, double* acc) {
  const size_t base = i * kMaxContacts;
  for (int k = 0; k < p_.contacts[i]; ++k) {
    const int partner = p_.partner[base + k];
    bool kept = false;
    for (int q = 0; q < new_contacts_[i] && !kept; ++q) kept = new_partner_[base + q] == partner;
    if (!kept) acc[2] += static_cast<double>(p_.spring_energy[base + k]);
  }
}

template <class T>
void CpuSolver<T>::particle_forces(size_t i, T dt, double* acc, BlockHit* hit) {
  if (!new_contacts_.empty()) new_contacts_[i] = 0;
  GrainSums sums{};
  wall_contacts(i, dt, &sums, acc, hit);
  particle_contacts(i, dt, &sums, acc, hit);
  if (!new_contacts_.empty()) book_released_springs(i, acc);
  own_[i] = sums;
}

// Second pass: the reactions of the pairs i does not own, then i's accelerations. Returns the
// rest of i's normal damping loss (normal_damping_settlement), now that its acceleration is known.
template <class T>
T CpuSolver<T>::gather_reactions(size_t i, T dt) {
  V3<T> f = own_[i].force, tq = own_[i].torque, damping = own_[i].damping;
  for (const int* k = neighbors_.reverse_begin(i); k != neighbors_.reverse_end(i); ++k) {
    const size_t pair = static_cast<size_t>(*k);
    if (!pair_touching_[pair]) continue;  // one byte read, not a zero reaction of 24 or 48
    f -= pair_force_[pair];
    tq += pair_torque_[pair];
    damping -= pair_damping_[pair];
  }
  const FrameAcceleration<T>& fr = frame_[cavity_body_[p_.cavity[i]]];
  const V3<T> a = f * p_.inv_mass[i] + frame_acceleration(fr, p_.x[i], p_.v_pred[i]);
  // p_.v is v(t + dt/2) until the closing half-kick.
  const T settlement = normal_damping_settlement(damping, a, p_.v[i], p_.v_pred[i], dt);
  p_.a[i] = a;
  if (setup_->needs_rotation)
    p_.wdot[i] = tq * p_.inv_inertia[i] + frame_spin_acceleration(fr, p_.w_pred[i]);
  return settlement;
}

template <class T>
typename CpuSolver<T>::StepTotals CpuSolver<T>::compute_forces(T dt) {
  const size_t n = p_.size(), blocks = block_hit_.size();
  const size_t stride = kBodyBase + 6 * kin_.size();
  std::fill(block_acc_.begin(), block_acc_.end(), 0.0);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (size_t b = 0; b < blocks; ++b) {
    block_hit_[b] = BlockHit{};
    for (size_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i)
      particle_forces(i, dt, &block_acc_[b * stride], &block_hit_[b]);
  }
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (size_t b = 0; b < blocks; ++b)
    for (size_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i)
      block_acc_[b * stride] += static_cast<double>(gather_reactions(i, dt));
  for (size_t b = 0; b < blocks; ++b) {
    const BlockHit& h = block_hit_[b];
    if (h.kind != 0) trip(static_cast<GuardKind>(h.kind), static_cast<size_t>(h.particle), h.value, h.partner);
  }
  StepTotals t;
  t.wall.assign(kin_.size(), BodyWrench{});
  for (size_t b = 0; b < blocks; ++b) {
    const double* a = &block_acc_[b * stride];
    for (size_t k = 0; k < kLosses; ++k) t.loss[k] += a[k];
    t.elastic += a[kLosses];
    for (size_t body = 0; body < kin_.size(); ++body) {
      const double* w = a + kBodyBase + 6 * body;
      t.wall[body].force += V3d{w[0], w[1], w[2]};
      t.wall[body].moment += V3d{w[3], w[4], w[5]};
    }
  }
  if (!new_contacts_.empty()) {
    p_.partner.swap(new_partner_);
    p_.spring.swap(new_spring_);
    p_.spring_energy.swap(new_spring_energy_);
    p_.contacts.swap(new_contacts_);
  }
  return t;
}

template <class T>
void CpuSolver<T>::trip(GuardKind kind, size_t i, double value, int partner) {
  stopped_ = guard_event(*setup_, GuardHit{kind, value, partner}, p_.id[i], p_.cavity[i], step_, time_);
  throw GuardError(*stopped_);
}

template <class T>
void CpuSolver<T>::kick(T half_dt) {
  const size_t n = p_.size();
  const bool spin = setup_->needs_rotation;
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (size_t i = 0; i < n; ++i) {
    p_.v[i] += p_.a[i] * half_dt;
    if (spin) p_.w[i] += p_.wdot[i] * half_dt;
  }
}

template <class T>
void CpuSolver<T>::kick_drift_predict(T dt) {
  const size_t n = p_.size();
  const bool spin = setup_->needs_rotation;
  const T half = T(0.5) * dt;
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (size_t i = 0; i < n; ++i) {
    p_.v[i] += p_.a[i] * half;
    if constexpr (kCarriesLowPart<T>) compensated_drift(&p_.x[i], &p_.x_low[i], p_.v[i] * dt);
    else p_.x[i] += p_.v[i] * dt;
    p_.v_pred[i] = p_.v[i] + p_.a[i] * half;
    if (spin) {
      p_.w[i] += p_.wdot[i] * half;
      p_.w_pred[i] = p_.w[i] + p_.wdot[i] * half;
    }
  }
}

template <class T>
void CpuSolver<T>::check_motion_guards() {
  const T limit2 = T(setup_->guards.max_speed * setup_->guards.max_speed);
  for (size_t i = 0; i < p_.size(); ++i) {
    const T s2 = norm2(p_.v[i]);
    if (!std::isfinite(s2) || !std::isfinite(norm2(p_.x[i]))) trip(GuardKind::kNan, i);
    if (s2 > limit2) trip(GuardKind::kSpeed, i, std::sqrt(static_cast<double>(s2)));
  }
}

template <class T>
void CpuSolver<T>::book_step(const StepTotals& totals, double dt) {
  double power = 0;
  for (size_t b = 0; b < kin_.size(); ++b) {
    const BodyKinematics& k = kin_[b];
    BodyWrench w{rotate(k.rotation, totals.wall[b].force), rotate(k.rotation, totals.wall[b].moment)};
    // The walls push the particles with -w; they move with V and spin with omega.
    power -= dot(w.force, k.velocity) + dot(w.moment, k.omega);
    wrench_[b] = w;
  }
  accumulated_.set_wall_work(accumulated_.wall_work() + 0.5 * dt * (wall_power_ + power));
  wall_power_ = power;
  accumulated_.set_normal_damping(accumulated_.normal_damping() + totals.loss[0]);
  accumulated_.set_tangential_damping(accumulated_.tangential_damping() + totals.loss[1]);
  accumulated_.set_sliding_friction(accumulated_.sliding_friction() + totals.loss[2]);
  accumulated_.set_rolling(accumulated_.rolling() + totals.loss[3]);
  accumulated_.set_tangential_stiffness(accumulated_.tangential_stiffness() + totals.loss[4]);
  elastic_ = totals.elastic;
}

template <class T>
void CpuSolver<T>::prime(const KinematicsSource& kinematics) {
  update_frames(kinematics, time_);
  refresh_neighbors();
  p_.v_pred = p_.v;
  p_.w_pred = p_.w;
  const StepTotals t = compute_forces(T(0));
  book_step(t, 0.0);  // dt = 0: sets the wall power and wrench, books nothing
  primed_ = true;
  const EnergyLedger l = ledger(kinematics);
  accumulated_.set_initial_total(l.kinetic_translation() + l.kinetic_rotation() +
                                 l.potential_gravity() + l.elastic());
}

template <class T>
void CpuSolver<T>::step(const KinematicsSource& kinematics) {
  const T dt = static_cast<T>(setup_->time_step.dt), half = T(0.5) * dt;
  kick_drift_predict(dt);
  const double t_new = time_ + setup_->time_step.dt;
  update_frames(kinematics, t_new);
  refresh_neighbors();
  // The clock moves with the positions, so that an overlap or escape guard tripped by the
  // forces names this step (as the nan and speed guards do), not the one before.
  time_ = t_new;
  ++step_;
  const StepTotals totals = compute_forces(dt);
  kick(half);
  book_step(totals, setup_->time_step.dt);
  check_motion_guards();
  if (step_ % resort_every_ == 0) {
    grid_.build(p_.x, p_.cavity);
    if (grid_.order().size() == p_.size()) {
      p_.permute(grid_.order());
      neighbors_.invalidate();  // indices changed
    }
  }
}

template <class T>
void CpuSolver<T>::refresh_neighbors() {
  if (neighbors_.stale(p_.x)) build_neighbors(p_.x);
}

template <class T>
void CpuSolver<T>::build_neighbors(const std::vector<V3<T>>& x) {
  neighbors_.build(x, p_.radius, p_.cavity, p_.id, &grid_);
  pair_force_.resize(neighbors_.pair_count());
  pair_torque_.resize(neighbors_.pair_count());
  pair_damping_.resize(neighbors_.pair_count());
  pair_touching_.resize(neighbors_.pair_count());
  find_near_walls(x);
}

template <class T>
void CpuSolver<T>::find_near_walls(const std::vector<V3<T>>& x) {
  const size_t n = p_.size();
  near_walls_.resize(n);
  const T skin = static_cast<T>(neighbors_.skin());
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (size_t i = 0; i < n; ++i) {
    const int c = p_.cavity[i];
    uint32_t near = 0;
    for (int k = 0; k < cavity_surface_count_[c]; ++k) {
      V3<T> normal;
      if (surface_distance(surfaces_[cavity_first_surface_[c] + k], x[i], &normal) < p_.radius[i] + skin) near |= 1u << k;
    }
    near_walls_[i] = near;
  }
}

template <class T>
IntervalResult CpuSolver<T>::advance(double interval, const KinematicsSource& kinematics) {
  const double dt = setup_->time_step.dt;
  const double count = std::round(interval / dt);
  if (count < 1 || std::fabs(count * dt - interval) > 1e-6 * dt) {
    const std::string msg = strf("advance: interval %.9g s is not a whole number of time steps "
                  "(dt = %.9g s); choose the coupling interval as n * dt", interval, dt);
    throw std::invalid_argument(msg);
  }
  if (stopped_) throw GuardError(*stopped_);
  if (!primed_) prime(kinematics);
  IntervalResult r;
  r.mean.assign(kin_.size(), BodyWrench{});
  const EnergyLedger before = accumulated_;
  for (uint64_t s = 0; s < static_cast<uint64_t>(count); ++s) {
    const std::vector<BodyWrench> previous = wrench_;
    step(kinematics);
    // Trapezoid of the step-end forces: exactly the momentum velocity Verlet hands over.
    for (size_t b = 0; b < kin_.size(); ++b) {
      r.mean[b].force += (previous[b].force + wrench_[b].force) * (0.5 * dt / interval);
      r.mean[b].moment += (previous[b].moment + wrench_[b].moment) * (0.5 * dt / interval);
    }
  }
  r.end = wrench_;
  r.steps = static_cast<uint64_t>(count);
  r.losses.set_wall_work(accumulated_.wall_work() - before.wall_work());
  r.losses.set_normal_damping(accumulated_.normal_damping() - before.normal_damping());
  r.losses.set_tangential_damping(accumulated_.tangential_damping() - before.tangential_damping());
  r.losses.set_sliding_friction(accumulated_.sliding_friction() - before.sliding_friction());
  r.losses.set_rolling(accumulated_.rolling() - before.rolling());
  r.losses.set_tangential_stiffness(accumulated_.tangential_stiffness() - before.tangential_stiffness());
  return r;
}

template <class T>
EnergyLedger CpuSolver<T>::ledger(const KinematicsSource& kinematics) const {
  return particle_ledger(p_, *setup_, kinematics, time_, accumulated_, primed_ ? elastic_ : 0.0);
}

template <class T>
void CpuSolver<T>::reset_clock(const KinematicsSource& kinematics) {
  if (stopped_) throw GuardError(*stopped_);  // a stopped run is not restarted as it is
  time_ = 0;
  step_ = 0;
  accumulated_ = EnergyLedger{};
  primed_ = false;
  wall_power_ = 0;
  prime(kinematics);
}

template <class T>
ParticleSnapshot CpuSolver<T>::snapshot() const {
  return particle_snapshot(p_);
}

template class CpuSolver<float>;
template class CpuSolver<double>;

}  // namespace pdsim
