#include "shared_particle_solver.h"

namespace pdsim::orchestrator {

std::string SharedParticleSolver::case_list() const {
  std::string s;
  for (uint32_t c : cases_) s += (s.empty() ? "" : ",") + std::to_string(c);
  return s;
}

std::pair<Child, bool> SharedParticleSolver::start_once(const std::function<const Child&(Children&)>& start) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (started_) return {*started_, false};
  started_ = start(children_);
  return {*started_, true};
}

std::optional<Child> SharedParticleSolver::exited() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!exited_) exited_ = children_.reap();
  return exited_;
}

std::vector<std::string> SharedParticleSolver::stop(std::chrono::milliseconds grace) {
  const std::lock_guard<std::mutex> lock(mutex_);
  return children_.stop(grace);
}

}  // namespace pdsim::orchestrator
