// The `modal` structural model: N linear modes moving the scene bodies that carry dampers, with
// translation and rotation (scenario.proto ModalModel), driven by a sine force at one point.
// Each mode is a DampedOscillator (adapters/sdof/oscillator.h) integrated exactly over each
// exchange interval: the particles' wrench, projected on the mode's shape, held constant and the
// sine exact. A one-mode model is the `sdof` model with its EXACT integrator.
#pragma once

#include <string>
#include <vector>

#include "adapters/modal/modal_basis.h"
#include "adapters/sdof/oscillator.h"
#include "scenario.pb.h"
#include "structure/sine_excitation.h"
#include "structure/structural_model.h"

namespace pdsim {

class ModalStructure : public StructuralModel {
 public:
  explicit ModalStructure(const Scenario& scenario);  // the scenario must validate
  static std::vector<SceneProblem> validate(const Scenario& scenario);

  std::vector<StructuralBody> bodies() const override { return bodies_; }
  std::vector<MeasuredOutput> outputs() const override;
  void preload(const std::vector<BodyWrench>& wrenches) override;
  std::vector<BodyKinematics> advance(double dt, const std::vector<BodyWrench>& wrenches) override;
  double time() const override { return t_; }
  std::vector<BodyKinematics> kinematics() const override;
  std::vector<double> measured() const override;
  Excitation excitation() const override { return drive_.described("N"); }
  void set_excitation(double amplitude, double frequency) override;
  StructureEnergy energy() const override;
  double strain_energy() const override;  // sum of k_n q_n^2 / 2
  double shortest_period() const override;
  void checkpoint(std::ostream& out) const override;
  void restore(std::istream& in) override;

  const std::vector<ModeData>& modes() const { return modes_; }
  const std::vector<OscillatorState>& state() const { return state_; }   // q_n, q_n'
  void set_state(const std::vector<OscillatorState>& s) { state_ = s; }  // tests

 private:
  // Per mode: the wrenches' generalised force, sum of force . phi + moment . theta over bodies.
  std::vector<double> generalised(const std::vector<BodyWrench>& wrenches) const;
  HarmonicLoad load(size_t mode, double p) const;  // the drive on mode n plus p
  double modal_acceleration(size_t mode) const;    // q_n'' at time()
  void advance_mode(size_t mode, double dt, double p);

  std::vector<ModeData> modes_;
  std::vector<DampedOscillator> osc_;
  std::vector<StructuralBody> bodies_;
  SineExcitation drive_;  // the force at the drive point, N
  bool measure_displacement_ = false;
  bool start_unloaded_ = false;

  double t_ = 0;
  std::vector<OscillatorState> state_;
  std::vector<double> p_;  // generalised wrench of the last interval, per mode
  StructureEnergy energy_;
};

}  // namespace pdsim
