#include "dem/cuda/cuda_solver.h"

#include <cuda_runtime_api.h>

#include <spdlog/spdlog.h>

#include "dem/core/format.h"
#include "dem/scene/scene_io.h"
#include "dem/cuda/cuda_engine.h"

namespace pdsim {
namespace {

template <class T>
class CudaSolver : public ParticleSolver {
 public:
  CudaSolver(std::shared_ptr<const SceneSetup> setup, uint64_t resort_every)
      : ParticleSolver(setup), engine_(std::vector<std::shared_ptr<const SceneSetup>>{setup}, resort_every) {}

  IntervalResult advance(double interval, const KinematicsSource& kinematics) override {
    return engine_.advance(interval, {&kinematics}).front();
  }
  EnergyLedger ledger(const KinematicsSource& kinematics) const override { return engine_.ledger(0, kinematics); }
  void reset_clock(const KinematicsSource& kinematics) override { engine_.reset_clock({&kinematics}); }
  void checkpoint(std::ostream& out) const override { engine_.checkpoint(0, out); }
  void restore(std::istream& in) override { engine_.restore(0, in); }
  ParticleSnapshot snapshot() const override { return engine_.snapshot(0); }
  double time() const override { return engine_.time(); }
  uint64_t steps() const override { return engine_.steps(); }
  size_t particle_count() const override { return setup_->particles.size(); }
  std::string backend_name() const override { return "cuda"; }
  std::string precision_name() const override { return sizeof(T) == sizeof(double) ? "double" : "float"; }

 private:
  cuda::CudaEngine<T> engine_;
};

template <class T>
class CudaBatch : public SolverBatch {
 public:
  CudaBatch(const std::vector<std::shared_ptr<const SceneSetup>>& setups, uint64_t resort_every)
      : engine_(setups, resort_every) {}
  size_t size() const override { return engine_.scenes(); }
  std::vector<IntervalResult> advance(double interval,
                                      const std::vector<const KinematicsSource*>& kinematics) override {
    return engine_.advance(interval, kinematics);
  }
  EnergyLedger ledger(size_t k, const KinematicsSource& kin) const override { return engine_.ledger(k, kin); }
  void reset_clock(const std::vector<const KinematicsSource*>& kinematics) override { engine_.reset_clock(kinematics); }
  ParticleSnapshot snapshot(size_t k) const override { return engine_.snapshot(k); }
  void checkpoint(size_t k, std::ostream& out) const override { engine_.checkpoint(k, out); }
  double time() const override { return engine_.time(); }
  uint64_t steps() const override { return engine_.steps(); }
  size_t particle_count() const override {
    size_t n = 0;
    for (size_t k = 0; k < engine_.scenes(); ++k) n += static_cast<size_t>(engine_.slot(k).count);
    return n;
  }
  std::string backend_name() const override { return "cuda"; }
  std::string precision_name() const override { return sizeof(T) == sizeof(double) ? "double" : "float"; }

 private:
  cuda::CudaEngine<T> engine_;
};

}  // namespace

bool cuda_device_present(std::string* description) {
  int count = 0;
  const cudaError_t err = cudaGetDeviceCount(&count);
  if (err != cudaSuccess || count == 0) {
    *description = std::string("no CUDA device found (") +
                   (err != cudaSuccess ? cudaGetErrorString(err) : "no device") + ")";
    return false;
  }
  int device = 0;
  cudaGetDevice(&device);
  cudaDeviceProp p{};
  cudaGetDeviceProperties(&p, device);
  *description = strf("%s, sm_%d%d, %.0f GiB", p.name, p.major, p.minor, static_cast<double>(p.totalGlobalMem) / 1073741824.0);
  return true;
}

int cuda_device_count(std::string* why) {
  int count = 0;
  const cudaError_t err = cudaGetDeviceCount(&count);
  if (err == cudaSuccess && count > 0) return count;
  *why = std::string("no CUDA device found (") + (err != cudaSuccess ? cudaGetErrorString(err) : "no device") + ")";
  return 0;
}

std::unique_ptr<ParticleSolver> make_cuda_solver(std::shared_ptr<const SceneSetup> setup, bool dbl,
                                                 uint64_t resort_every) {
  if (dbl) return std::make_unique<CudaSolver<double>>(setup, resort_every);
  return std::make_unique<CudaSolver<float>>(setup, resort_every);
}

std::unique_ptr<SolverBatch> make_cuda_batch(const std::vector<std::shared_ptr<const SceneSetup>>& setups,
                                             bool dbl, uint64_t resort_every) {
  if (dbl) return std::make_unique<CudaBatch<double>>(setups, resort_every);
  return std::make_unique<CudaBatch<float>>(setups, resort_every);
}

}  // namespace pdsim
