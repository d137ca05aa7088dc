// The particle solver's library API: load a scene, advance an interval under given body
// kinematics, read the wrench and the energy ledger, checkpoint and restore. The DDS service
// and the standalone runner both drive it.
#pragma once

#include <iosfwd>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/core/kinematics.h"
#include "dem/core/scene_setup.h"
#include "results.pb.h"
#include "scene.pb.h"

namespace pdsim {

enum class Backend { kAuto, kCpu, kCuda };

// "auto" | "cpu" | "cuda"; throws std::invalid_argument naming the value and the choices.
Backend parse_backend(const std::string& name);
// The CUDA card the backend would use ("NVIDIA H100 80GB HBM3, sm_90, 79 GiB"), or why there is
// none ("this build has no CUDA backend", "no CUDA device found: ...").
bool cuda_device_present(std::string* description);
// How many CUDA devices this process sees (after its CUDA_VISIBLE_DEVICES): 0 when none, with
// `why`; -1 when this build has no CUDA backend (the count is unknown). `pdsim run --devices`
// checks device indices against it.
int cuda_device_count(std::string* why);
// The backend a solver uses and the device it was given, for the log: "cuda on NVIDIA H100 80GB
// HBM3, sm_90, 79 GiB (CUDA_VISIBLE_DEVICES=1)", "cpu (auto: no CUDA device found (...))",
// "cpu; CUDA_VISIBLE_DEVICES=1 is not used by the CPU backend".
std::string backend_description(const std::string& backend_used, Backend requested);

// A guard stopped the run; the solver's state is the one at the offending step.
class GuardError : public std::runtime_error {
 public:
  GuardError(const GuardEvent& event) : std::runtime_error(event.message()), event_(event) {}
  const GuardEvent& event() const { return event_; }

 private:
  GuardEvent event_;
};

struct BodyWrench {
  V3d force;   // N, world frame: what the particles push on the cavity walls
  V3d moment;  // N m, about the body reference point, world frame
};

struct IntervalResult {
  std::vector<BodyWrench> mean;  // per body, impulse / interval (momentum exchanged exactly)
  std::vector<BodyWrench> end;   // per body, at the end of the interval
  EnergyLedger losses;           // dissipation and wall work during the interval
  uint64_t steps = 0;
};

// Per particle, in the scene's order (ids are stable across internal re-sorting).
struct ParticleSnapshot {
  std::vector<V3d> position, velocity, spin;  // body frame; spin relative to the body
  std::vector<double> radius;
  std::vector<int> cavity;
  std::vector<bool> probe;
};

struct SolverOptions {
  Backend backend = Backend::kCpu;  // kAuto: CUDA when a device is present, else the CPU
  bool force_double = false;  // ignore scene.precision
  // Steps between re-sorts of the particles' storage by cell (locality; LIGGGHTS' `atom_modify
  // sort`). 0: the backend's own, 100 on the CPU and 1000 on CUDA, where each re-sort also
  // rebuilds the list and cuts the steps into launches (docs/PERFORMANCE.md, Design of the CUDA
  // kernels).
  int resort_every = 0;
};

// The re-sort interval `options` asks of a solver on `backend` (kCpu or kCuda); throws
// std::invalid_argument, naming the field, for a negative one.
uint64_t resort_interval(const SolverOptions& options, Backend backend);

class ParticleSolver {
 public:
  explicit ParticleSolver(std::shared_ptr<const SceneSetup> setup) : setup_(std::move(setup)) {}
  virtual ~ParticleSolver() = default;

  // Throws SceneError for scenes the solver cannot run (with the field and the fix).
  static std::unique_ptr<ParticleSolver> create(const Scene& scene, const SolverOptions& options = {});

  // Advance by `interval` (a whole number of steps) under the given kinematics.
  virtual IntervalResult advance(double interval, const KinematicsSource& kinematics) = 0;
  // The ledger at the current instant (kinetic and potential energy need the body's motion).
  virtual EnergyLedger ledger(const KinematicsSource& kinematics) const = 0;
  // Start time and ledger afresh (after settling), keeping the particles where they are.
  virtual void reset_clock(const KinematicsSource& kinematics) = 0;

  virtual void checkpoint(std::ostream& out) const = 0;
  virtual void restore(std::istream& in) = 0;  // throws std::runtime_error for a foreign file

  virtual ParticleSnapshot snapshot() const = 0;
  virtual double time() const = 0;
  virtual uint64_t steps() const = 0;
  virtual size_t particle_count() const = 0;
  virtual std::string backend_name() const = 0;
  virtual std::string precision_name() const = 0;
  // Builds the solver for an already set-up scene (a batch shares nothing else).
  static std::unique_ptr<ParticleSolver> create(std::shared_ptr<const SceneSetup> setup,
                                                const SolverOptions& options);
  const SceneSetup& setup() const { return *setup_; }
  const TimeStepChoice& time_step() const { return setup_->time_step; }
  double dt() const { return setup_->time_step.dt; }

 protected:
  std::shared_ptr<const SceneSetup> setup_;
};

// Several independent scenes advanced together: the cases of a sweep. On CUDA they share every
// kernel launch (each damper alone is too small to fill a GPU); on the CPU they run in turn.
class SolverBatch {
 public:
  virtual ~SolverBatch() = default;
  // Throws SceneError for scenes that cannot share a batch (CUDA: same time step and model).
  static std::unique_ptr<SolverBatch> create(const std::vector<Scene>& scenes,
                                             const SolverOptions& options = {});
  // The same for scenes already set up (each case's service sets up its own scene).
  static std::unique_ptr<SolverBatch> create(const std::vector<std::shared_ptr<const SceneSetup>>& setups,
                                             const SolverOptions& options = {});

  virtual size_t size() const = 0;
  // kinematics[k] drives scene k; returns one result per scene.
  virtual std::vector<IntervalResult> advance(double interval,
                                              const std::vector<const KinematicsSource*>& kinematics) = 0;
  virtual EnergyLedger ledger(size_t k, const KinematicsSource& kinematics) const = 0;
  // ParticleSolver::reset_clock for every scene at once (they share one clock).
  virtual void reset_clock(const std::vector<const KinematicsSource*>& kinematics) = 0;
  virtual ParticleSnapshot snapshot(size_t k) const = 0;
  virtual void checkpoint(size_t k, std::ostream& out) const = 0;
  virtual double time() const = 0;
  virtual uint64_t steps() const = 0;
  virtual size_t particle_count() const = 0;  // all scenes
  virtual std::string backend_name() const = 0;
  virtual std::string precision_name() const = 0;
};

}  // namespace pdsim
