// The structure's half of the step handshake: it owns a StructuralModel and answers
// "wrench of step k" with "kinematics of step k+1". The step handshake (step_handshake.h) calls
// these functions, one exchange at a time, for the DDS adapter process and CoupledRun alike.
#pragma once

#include <functional>
#include <iosfwd>
#include <memory>
#include <vector>

#include "structure/structural_model.h"
#include "coupling/exchange.h"

namespace pdsim {

class StructureSide {
 public:
  // `scene_bodies`: how many bodies the scene has (the samples are indexed by scene body).
  StructureSide(std::unique_ptr<StructuralModel> model, int scene_bodies, double interval);

  // Step 0: preload the model with the settled particles' wrench (per scene body) and return
  // its kinematics at t_0.
  KinematicsSample start(const std::vector<BodyWrench>& preload);
  // Advance [t_k, t_k+1] with the wrench of step k held constant -> Kinematics(k+1).
  // Throws std::logic_error when k is not the next step (a lost or repeated message).
  KinematicsSample step(uint64_t k, const std::vector<BodyWrench>& wrench_k);

  // A trial Kinematics(k+1) (its `iteration` counts from 0) -> the particles' Wrench(k+1) on it.
  using Probe = std::function<WrenchSample(const KinematicsSample& trial)>;
  // Whether the model iterates each step with the particles (then step_iterated, not step).
  bool iterates() const { return model_->iterates_with_particles(); }
  // Advance [t_k, t_k+1] iterating with the particles: every iterate of the model's end state
  // goes through `probe`. Returns the accepted Kinematics(k+1) (the last iterate probed) and
  // puts its wrench, the one to book, in *accepted.
  KinematicsSample step_iterated(uint64_t k, const Probe& probe, WrenchSample* accepted);

  // The model's whole state and the step it is at (`pdsim run --resume`): restore continues
  // bit-identically. restore throws std::runtime_error on a checkpoint of another model.
  void checkpoint(std::ostream& out) const;
  void restore(std::istream& in);

  uint64_t next_step() const { return next_; }
  double interval() const { return interval_; }
  StructuralModel& model() { return *model_; }
  const StructuralModel& model() const { return *model_; }

 private:
  std::vector<BodyWrench> to_model(const std::vector<BodyWrench>& per_scene_body) const;
  KinematicsSample sample(uint64_t k, const std::vector<BodyKinematics>& per_model_body) const;
  void check_next(uint64_t k) const;

  std::unique_ptr<StructuralModel> model_;
  std::vector<StructuralBody> bodies_;
  int scene_bodies_;
  double interval_;
  uint64_t next_ = 0;
};

}  // namespace pdsim
