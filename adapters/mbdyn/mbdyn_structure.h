// The `mbdyn` structural model: a real MBDyn run, driven through its `external structural`
// socket force (scenario.proto MbdynModel, docs/mbdyn.md). The MBDyn nodes named in the
// scenario carry the scene bodies (their cavities), receive the orchestrator's sine force, or
// are the measurement point. One MBDyn time step per exchange.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "adapters/mbdyn/mbc_codec.h"
#include "adapters/mbdyn/mbdyn_process.h"
#include "scenario.pb.h"
#include "structure/sine_excitation.h"
#include "structure/structural_model.h"

namespace pdsim {

// One node's state as MBDyn sent it (global frame).
struct MbdynNodeState {
  V3d x, v, a, omega, omega_dot;
  Mat3d R;  // node -> world
};

// A point fixed to a node (offset in the node frame): its kinematics from the node's.
BodyKinematics point_kinematics(const MbdynNodeState& node, const V3d& offset);

class MbdynStructure : public StructuralModel {
 public:
  // Reads the scenario only; MBDyn is started (or connected to) by the first preload/advance.
  explicit MbdynStructure(const Scenario& scenario);
  ~MbdynStructure() override;                         // ends MBDyn cleanly
  static std::vector<SceneProblem> validate(const Scenario& scenario);

  std::vector<StructuralBody> bodies() const override;
  // MBDyn's executable, unless it is started by hand (connect_only).
  void check_startable() const override;
  std::vector<MeasuredOutput> outputs() const override { return {{"acceleration", "m/s^2"}}; }
  void preload(const std::vector<BodyWrench>& wrenches) override;
  // LOOSE: one exchange. TIGHT: advance_iterated with the wrenches held over the step.
  std::vector<BodyKinematics> advance(double dt, const std::vector<BodyWrench>& wrenches) override;
  // TIGHT: every MBDyn iterate of the step goes through `probe` (the particles repeat the
  // interval) and its wrench back to MBDyn as "not converged", until two successive iterates
  // agree within tight_tolerance: then the last probed one is accepted ("converged").
  bool iterates_with_particles() const override { return tight_; }
  std::vector<BodyKinematics> advance_iterated(double dt, const ParticleProbe& probe) override;
  double time() const override { return t_; }
  std::vector<BodyKinematics> kinematics() const override;
  std::vector<double> measured() const override;
  Excitation excitation() const override { return drive_.described("N"); }
  void set_excitation(double amplitude, double frequency) override;
  StructureEnergy energy() const override { return energy_; }
  // k u^2 / 2 at the measurement point with structure.mbdyn.measurement.stiffness (else 0).
  double strain_energy() const override;
  // Writes the adapter's side only; restore refuses (MBDyn has no restart through the socket).
  void checkpoint(std::ostream& out) const override;
  void restore(std::istream& in) override;

  uint64_t messages() const { return channel_ ? channel_->messages() : 0; }
  const std::string& log_path() const { return log_; }

 private:
  struct Damper {
    std::string body;
    int scene_body = 0;
    size_t node = 0;  // index into labels_
    V3d offset;
  };
  void start();
  void alive();
  void receive_expecting_data(const char* when);
  mbdyn::NodalForces forces(const std::vector<BodyWrench>& wrenches, double t,
                            const std::vector<MbdynNodeState>& at) const;
  void receive_if_needed();
  void settle_initial(const std::vector<BodyWrench>& wrenches);
  void iterate_tight(const mbdyn::NodalForces& f, const char* when);
  void check_step(double dt) const;
  std::vector<BodyKinematics> body_kinematics(const std::vector<MbdynNodeState>& nodes) const;
  [[noreturn]] void fail_to_settle(const mbdyn::NodalKinematics& a, const mbdyn::NodalKinematics& b) const;
  void book_energy(const std::vector<BodyWrench>& wrenches, const std::vector<MbdynNodeState>& before,
                   const std::vector<MbdynNodeState>& after, double t0, double t1);
  std::vector<MbdynNodeState> states(const mbdyn::NodalKinematics& k) const;
  V3d excitation_force(double t) const;
  [[noreturn]] void fail(const std::string& what) const;

  bool tight_ = false;
  double time_step_ = 0;
  double tolerance_ = 1e-9;
  uint32_t max_iterations_ = 50;
  std::string input_, prefix_, log_, socket_;
  bool connect_only_ = false;
  bool started_ = false;
  double connect_timeout_ = 60;
  std::vector<uint32_t> labels_;  // the MBDyn nodes, in the order pdsim negotiates them
  std::vector<size_t> wire_index_;  // labels_[i] is at wire_index_[i] in MBDyn's blocks
  std::vector<Damper> dampers_;
  std::vector<size_t> excitation_nodes_;
  V3d excitation_direction_;
  SineExcitation drive_;  // the force on each excitation node, N
  size_t measurement_node_ = 0;
  V3d measurement_offset_, measurement_direction_;
  double measurement_stiffness_ = 0;

  std::unique_ptr<mbdyn::MbdynProcess> process_;
  std::unique_ptr<mbdyn::MbcChannel> channel_;
  mbdyn::NodalKinematics last_;      // the last message MBDyn sent
  bool owe_reply_ = false;           // MBDyn waits for forces in reply to last_
  bool initial_done_ = false;        // TIGHT: the t = 0 iterations are over
  std::vector<MbdynNodeState> now_, start_;  // per labels_ entry: at t_, and at t = 0
  std::vector<MbdynNodeState> prev_;         // at t_ - dt (LOOSE books the wrench's work late)
  double t_ = 0;
  StructureEnergy energy_;
  uint64_t tight_steps_ = 0, tight_probes_ = 0;  // TIGHT: steps and particle runs, for the log
  uint32_t tight_most_ = 0;                      // TIGHT: the most particle runs in one step
};

}  // namespace pdsim
