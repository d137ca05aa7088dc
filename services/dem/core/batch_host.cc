#include "dem/core/batch_host.h"

#include <algorithm>
#include <exception>
#include <optional>
#include <stdexcept>

#include "dem/core/format.h"
#include "dem/scene/scene_io.h"

namespace pdsim {

// The meeting point of one batch's members. A member that left (its case ended or failed) no
// longer takes part: its scene advances at rest with the others, its result unread.
class Lockstep {
 public:
  Lockstep(std::unique_ptr<SolverBatch> batch, std::vector<uint32_t> cases)
      : batch_(std::move(batch)), cases_(std::move(cases)), arrived_(cases_.size()), active_(cases_.size(), true) {}

  IntervalResult advance(size_t k, double interval, const KinematicsSource& kinematics) {
    return meet(k, Arrival{Op::kAdvance, interval, &kinematics}).at(k);
  }
  void reset_clock(size_t k, const KinematicsSource& kinematics) {
    meet(k, Arrival{Op::kResetClock, 0, &kinematics});
  }
  void leave(size_t k) {
    std::unique_lock<std::mutex> lock(mutex_);
    active_[k] = false;
    arrived_[k].reset();
    run_if_all_arrived();  // the others may all be waiting for this member only
  }
  // The member's own calls, one at a time and never during a meeting's advance.
  template <class F>
  auto alone(F&& f) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return f(*batch_);
  }
  const std::vector<uint32_t>& cases() const { return cases_; }
  const SolverBatch& batch() const { return *batch_; }

 private:
  enum class Op { kAdvance, kResetClock };
  struct Arrival {
    Op op;
    double interval;
    const KinematicsSource* kinematics;
  };
  struct Outcome {
    std::vector<IntervalResult> results;
    std::exception_ptr error;
  };

  const std::vector<IntervalResult>& meet(size_t k, const Arrival& a) {
    std::unique_lock<std::mutex> lock(mutex_);
    arrived_[k] = a;
    const uint64_t meeting = meetings_;
    run_if_all_arrived();
    all_done_.wait(lock, [&] { return meetings_ != meeting; });
    if (outcome_.error) std::rethrow_exception(outcome_.error);
    return outcome_.results;
  }

  // Under mutex_: when every active member has arrived, the one that came last (or left last)
  // runs the meeting's operation for all. Members disagreeing on it would silently desynchronise
  // the cases' clocks: that is an error for all of them, naming who wanted what.
  void run_if_all_arrived() {
    std::optional<size_t> first;
    for (size_t k = 0; k < arrived_.size(); ++k) {
      if (!active_[k]) continue;
      if (!arrived_[k]) return;
      if (!first) first = k;
    }
    if (!first) return;  // no one left
    outcome_ = Outcome{};
    try {
      check_agreement(*first);
      const Arrival& op = *arrived_[*first];
      std::vector<const KinematicsSource*> kinematics;
      for (size_t k = 0; k < arrived_.size(); ++k)
        kinematics.push_back(active_[k] ? arrived_[k]->kinematics : &rest_);
      if (op.op == Op::kAdvance)
        outcome_.results = batch_->advance(op.interval, kinematics);
      else
        batch_->reset_clock(kinematics);
    } catch (...) {
      outcome_.error = std::current_exception();
    }
    for (auto& a : arrived_) a.reset();
    ++meetings_;
    all_done_.notify_all();
  }

  void check_agreement(size_t first_k) const {
    const Arrival& first = *arrived_[first_k];
    for (size_t k = 0; k < arrived_.size(); ++k) {
      if (!active_[k]) continue;
      const Arrival& a = *arrived_[k];
      if (a.op != first.op || a.interval != first.interval)
        throw std::logic_error(strf(
            "batched particle solvers: case %u asks to %s while case %u asks to %s: the cases of a "
            "batch must advance in step (same time step, exchange interval and settling); run them "
            "unbatched (pdsim run --batch 1)",
            cases_[k], describe(a).c_str(), cases_[first_k], describe(first).c_str()));
    }
  }
  static std::string describe(const Arrival& a) {
    return a.op == Op::kAdvance ? strf("advance %.9g s", a.interval) : std::string("reset its clock");
  }

  std::unique_ptr<SolverBatch> batch_;
  std::vector<uint32_t> cases_;
  mutable std::mutex mutex_;
  std::condition_variable all_done_;
  std::vector<std::optional<Arrival>> arrived_;
  std::vector<bool> active_;
  uint64_t meetings_ = 0;
  Outcome outcome_;
  const AtRest rest_;
};

namespace {

// One case's view of its batch: a ParticleSolver like any other.
class BatchMember : public ParticleSolver {
 public:
  BatchMember(std::shared_ptr<const SceneSetup> setup, std::shared_ptr<Lockstep> group, size_t k)
      : ParticleSolver(std::move(setup)), group_(std::move(group)), k_(k) {}
  ~BatchMember() override { group_->leave(k_); }

  IntervalResult advance(double interval, const KinematicsSource& kinematics) override {
    return group_->advance(k_, interval, kinematics);
  }
  EnergyLedger ledger(const KinematicsSource& kinematics) const override {
    return group_->alone([&](const SolverBatch& b) { return b.ledger(k_, kinematics); });
  }
  void reset_clock(const KinematicsSource& kinematics) override { group_->reset_clock(k_, kinematics); }
  void checkpoint(std::ostream& out) const override {
    group_->alone([&](const SolverBatch& b) {
      b.checkpoint(k_, out);
      return 0;
    });
  }
  // A restored case would need its own clock; the service does not batch one (docs/cosim.md).
  void restore(std::istream&) override {
    throw std::logic_error("a batched particle solver cannot restore a checkpoint; run the case unbatched");
  }
  ParticleSnapshot snapshot() const override {
    return group_->alone([&](const SolverBatch& b) { return b.snapshot(k_); });
  }
  double time() const override {
    return group_->alone([](const SolverBatch& b) { return b.time(); });
  }
  uint64_t steps() const override {
    return group_->alone([](const SolverBatch& b) { return b.steps(); });
  }
  size_t particle_count() const override { return setup_->particles.size(); }
  std::string backend_name() const override { return group_->batch().backend_name(); }
  std::string precision_name() const override { return group_->batch().precision_name(); }

 private:
  std::shared_ptr<Lockstep> group_;
  size_t k_;
};

std::string case_list(const std::vector<uint32_t>& cases, uint32_t except) {
  std::string s;
  for (uint32_t c : cases)
    if (c != except) s += (s.empty() ? "" : ", ") + std::to_string(c);
  return s;
}

}  // namespace

BatchHost::BatchHost(std::vector<uint32_t> cases, SolverOptions options)
    : cases_(std::move(cases)), options_(options) {
  for (uint32_t c : cases_) entries_[c];
}

std::unique_ptr<ParticleSolver> BatchHost::join(uint32_t case_id, std::shared_ptr<const SceneSetup> setup,
                                                const std::string& lockstep, const std::string& alone_because) {
  std::unique_lock<std::mutex> lock(mutex_);
  Entry& e = entries_.at(case_id);
  e.setup = std::move(setup);
  e.lockstep = lockstep;
  e.alone_because = alone_because.empty() ? "it cannot advance in step with others" : alone_because;
  form_groups();
  all_in_.wait(lock, [&] { return formed_; });
  if (!e.group) return ParticleSolver::create(e.setup, options_);
  return std::make_unique<BatchMember>(e.setup, e.group, e.index);
}

void BatchHost::withdraw(uint32_t case_id) {
  const std::lock_guard<std::mutex> lock(mutex_);
  Entry& e = entries_.at(case_id);
  if (e.setup || e.withdrawn) return;
  e.withdrawn = true;
  form_groups();
}

std::string BatchHost::describe(uint32_t case_id) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return entries_.at(case_id).note;
}

void BatchHost::form_groups() {
  for (const auto& [c, e] : entries_)
    if (!e.setup && !e.withdrawn) return;
  std::map<std::string, std::vector<uint32_t>> by_lockstep;
  for (const auto& [c, e] : entries_)
    if (e.setup && !e.lockstep.empty()) by_lockstep[e.lockstep].push_back(c);
  for (const auto& [lockstep, members] : by_lockstep) {
    if (members.size() < 2) {
      entries_[members.front()].note = "alone: no other case of this process advances in step with it";
      continue;
    }
    std::vector<std::shared_ptr<const SceneSetup>> setups;
    for (uint32_t c : members) setups.push_back(entries_[c].setup);
    try {
      auto group = std::make_shared<Lockstep>(SolverBatch::create(setups, options_), members);
      for (size_t k = 0; k < members.size(); ++k) {
        Entry& e = entries_[members[k]];
        e.group = group;
        e.index = k;
        e.note = strf("batched with case%s %s (%s: %zu scenes advanced together)", members.size() > 2 ? "s" : "",
                      case_list(members, members[k]).c_str(), group->batch().backend_name().c_str(),
                      members.size());
      }
    } catch (const SceneError& why) {
      for (uint32_t c : members) entries_[c].note = std::string("alone: the backend cannot batch it: ") + why.what();
    }
  }
  for (auto& [c, e] : entries_)
    if (e.setup && e.lockstep.empty()) e.note = "alone: " + e.alone_because;
  formed_ = true;
  all_in_.notify_all();
}

}  // namespace pdsim
