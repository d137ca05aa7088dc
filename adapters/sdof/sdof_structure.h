// The `sdof` structural model: one mass on a spring and dashpot, moving one scene body along
// an axis, under force or base excitation (scenario.proto SdofModel). EXACT integrates each
// exchange interval in closed form (wrench constant over the interval, the sine excitation
// exact); NEWMARK is the average-acceleration rule with the load sampled at the interval ends.
#pragma once

#include <string>
#include <vector>

#include "adapters/sdof/oscillator.h"
#include "scenario.pb.h"
#include "structure/sine_excitation.h"
#include "structure/structural_model.h"

namespace pdsim {

class SdofStructure : public StructuralModel {
 public:
  explicit SdofStructure(const Scenario& scenario);  // the scenario must validate
  static std::vector<SceneProblem> validate(const Scenario& scenario);

  std::vector<StructuralBody> bodies() const override;
  std::vector<MeasuredOutput> outputs() const override;
  void preload(const std::vector<BodyWrench>& wrenches) override;
  std::vector<BodyKinematics> advance(double dt, const std::vector<BodyWrench>& wrenches) override;
  double time() const override { return t_; }
  std::vector<BodyKinematics> kinematics() const override;
  std::vector<double> measured() const override;
  Excitation excitation() const override;
  void set_excitation(double amplitude, double frequency) override;
  StructureEnergy energy() const override;
  double strain_energy() const override;
  double shortest_period() const override;
  void checkpoint(std::ostream& out) const override;
  void restore(std::istream& in) override;

  // Relative coordinate q (from the static equilibrium of the mass alone) and its rate.
  OscillatorState state() const { return state_; }
  void set_state(const OscillatorState& s) { state_ = s; }  // tests: start on a chosen orbit
  const DampedOscillator& oscillator() const { return osc_; }
  V3d axis() const { return axis_; }

 private:
  // The excitation as a load on q: F(t) (force) or -m x_b''(t) (base), plus the wrench p.
  HarmonicLoad load(double p) const;
  double base_amplitude() const;  // X of x_b = X sin(Omega t + phi), m (0 for force excitation)
  double base_position(double t) const;
  double base_velocity(double t) const;
  double base_acceleration(double t) const;
  void advance_exact(double dt, double p);
  void advance_newmark(double dt, double p);

  DampedOscillator osc_;
  std::string body_name_;
  int scene_body_ = 0;
  V3d axis_;
  bool base_ = false;             // base excitation (else force)
  bool amplitude_is_accel_ = false;  // base amplitude given as an acceleration
  SineExcitation sine_;  // force (N) or base motion (m, or m/s^2 when amplitude_is_accel_)
  bool newmark_ = false;
  bool measure_displacement_ = false;
  bool start_unloaded_ = false;

  double t_ = 0;
  OscillatorState state_;
  double p_ = 0;  // the wrench along the axis used in the last interval, N
  StructureEnergy energy_;
};

}  // namespace pdsim
