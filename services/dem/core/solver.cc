#include "dem/core/solver.h"

#include <cstdlib>
#include <stdexcept>

#include "dem/core/format.h"
#include "dem/cpu/cpu_solver.h"
#include "dem/scene/scene_io.h"
#if PDSIM_HAVE_CUDA
#include "dem/cuda/cuda_solver.h"
#endif

namespace pdsim {
namespace {

bool wants_double(const SceneSetup& setup, const SolverOptions& options) {
  return setup.scene.precision() != FLOAT || options.force_double;
}

Backend resolve(Backend backend) {
  std::string why;
  if (backend == Backend::kAuto) return cuda_device_present(&why) ? Backend::kCuda : Backend::kCpu;
  if (backend == Backend::kCuda && !cuda_device_present(&why))
    throw SceneError("--backend cuda: " + why + "; run with --backend cpu (or auto)");
  return backend;
}

// The CPU batch: each scene its own solver, advanced in turn.
class CpuBatch : public SolverBatch {
 public:
  explicit CpuBatch(std::vector<std::unique_ptr<ParticleSolver>> solvers) : solvers_(std::move(solvers)) {}
  size_t size() const override { return solvers_.size(); }
  std::vector<IntervalResult> advance(double interval,
                                      const std::vector<const KinematicsSource*>& kinematics) override {
    std::vector<IntervalResult> out;
    for (size_t k = 0; k < solvers_.size(); ++k) out.push_back(solvers_[k]->advance(interval, *kinematics[k]));
    return out;
  }
  EnergyLedger ledger(size_t k, const KinematicsSource& kin) const override { return solvers_[k]->ledger(kin); }
  void reset_clock(const std::vector<const KinematicsSource*>& kinematics) override {
    for (size_t k = 0; k < solvers_.size(); ++k) solvers_[k]->reset_clock(*kinematics[k]);
  }
  ParticleSnapshot snapshot(size_t k) const override { return solvers_[k]->snapshot(); }
  void checkpoint(size_t k, std::ostream& out) const override { solvers_[k]->checkpoint(out); }
  double time() const override { return solvers_.front()->time(); }
  uint64_t steps() const override { return solvers_.front()->steps(); }
  size_t particle_count() const override {
    size_t n = 0;
    for (const auto& s : solvers_) n += s->particle_count();
    return n;
  }
  std::string backend_name() const override { return "cpu"; }
  std::string precision_name() const override { return solvers_.front()->precision_name(); }

 private:
  std::vector<std::unique_ptr<ParticleSolver>> solvers_;
};

}  // namespace

Backend parse_backend(const std::string& name) {
  if (name == "auto") return Backend::kAuto;
  if (name == "cpu") return Backend::kCpu;
  if (name == "cuda") return Backend::kCuda;
  throw std::invalid_argument("--backend " + name + ": unknown backend; use auto, cpu or cuda");
}

#if !PDSIM_HAVE_CUDA
bool cuda_device_present(std::string* description) {
  *description =
      "this build has no CUDA backend (configured without it: PDSIM_CUDA=OFF, as `deploy/setup.sh "
      "run` does on a machine without a card, or no CUDA compiler found)";
  return false;
}

int cuda_device_count(std::string* why) {
  cuda_device_present(why);
  return -1;
}
#endif

std::string backend_description(const std::string& backend_used, Backend requested) {
  const char* env = std::getenv("CUDA_VISIBLE_DEVICES");
  const std::string visible = env ? std::string("CUDA_VISIBLE_DEVICES=") + env : "";
  std::string card;  // or why there is none; asked only when it is said (it starts CUDA)
  if (backend_used == "cuda") {
    cuda_device_present(&card);
    return "cuda on " + card + (env ? " (" + visible + ")" : "");
  }
  std::string line = backend_used;
  if (requested == Backend::kAuto && !cuda_device_present(&card)) line += " (auto: " + card + ")";
  // Placement gave this service a GPU, but the CPU backend does not use one: say so.
  if (env) line += "; " + visible + " is not used by the CPU backend";
  return line;
}

uint64_t resort_interval(const SolverOptions& options, Backend backend) {
  if (options.resort_every < 0)
    throw std::invalid_argument(strf("SolverOptions.resort_every = %d: steps between re-sorts cannot be "
                                     "negative; give 0 for the backend's own (CPU 100, CUDA 1000) or a "
                                     "positive number of steps", options.resort_every));
  if (options.resort_every > 0) return static_cast<uint64_t>(options.resort_every);
  return backend == Backend::kCuda ? 1000 : 100;
}

std::unique_ptr<ParticleSolver> ParticleSolver::create(std::shared_ptr<const SceneSetup> setup,
                                                       const SolverOptions& options) {
  const bool dbl = wants_double(*setup, options);
#if PDSIM_HAVE_CUDA
  // A scene without grains (a gear pair's case without particles) gives nothing for a card to
  // do: the CPU backend returns the same zero wrench at once.
  if (resolve(options.backend) == Backend::kCuda && !setup->particles.empty())
    return make_cuda_solver(setup, dbl, resort_interval(options, Backend::kCuda));
#else
  resolve(options.backend);
#endif
  const uint64_t resort = resort_interval(options, Backend::kCpu);
  if (!dbl) return std::make_unique<CpuSolver<float>>(setup, resort);
  return std::make_unique<CpuSolver<double>>(setup, resort);
}

std::unique_ptr<ParticleSolver> ParticleSolver::create(const Scene& scene, const SolverOptions& options) {
  return create(std::make_shared<const SceneSetup>(scene), options);
}

std::unique_ptr<SolverBatch> SolverBatch::create(const std::vector<Scene>& scenes,
                                                 const SolverOptions& options) {
  std::vector<std::shared_ptr<const SceneSetup>> setups;
  for (const Scene& s : scenes) setups.push_back(std::make_shared<const SceneSetup>(s));
  return create(setups, options);
}

std::unique_ptr<SolverBatch> SolverBatch::create(const std::vector<std::shared_ptr<const SceneSetup>>& setups,
                                                 const SolverOptions& options) {
  if (setups.empty()) throw SceneError("batch: no scenes; give at least one");
#if PDSIM_HAVE_CUDA
  if (resolve(options.backend) == Backend::kCuda)
    return make_cuda_batch(setups, wants_double(*setups.front(), options), resort_interval(options, Backend::kCuda));
#else
  resolve(options.backend);
#endif
  std::vector<std::unique_ptr<ParticleSolver>> solvers;
  SolverOptions on_cpu = options;
  on_cpu.backend = Backend::kCpu;
  for (const auto& s : setups) solvers.push_back(ParticleSolver::create(s, on_cpu));
  return std::make_unique<CpuBatch>(std::move(solvers));
}

}  // namespace pdsim
