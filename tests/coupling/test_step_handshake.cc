// The step handshake (coupling/step_handshake.h) over a fake transport: the messages each half
// sends, in order, and the numbers, which must be those of the scheme's calls made by hand
// (SERIAL, PARALLEL, a structure that iterates); what a half waits for, in the words a
// timeout uses; a message of the wrong step refused with DemSide's text.
#include <gtest/gtest.h>

#include <cstring>
#include <deque>
#include <sstream>
#include <stdexcept>

#include "coupling/step_handshake.h"
#include "dem/core/ledger_check.h"
#include "scenario_builders.h"
#include "structure/registry.h"

namespace pdsim {
namespace {

std::string label(uint64_t step, uint32_t iteration) {
  return std::to_string(step) + (iteration > 0 ? "." + std::to_string(iteration) : "");
}

// Between the two halves: each side's messages queue up for the other, and a side takes the
// first one queued, which must be what it awaits (its Awaited). `log` is the order they were
// sent in: K<step>[.<iteration>] by the structure, W... by the particle solver.
class FakeWire {
 public:
  explicit FakeWire(DemHandshake& dem) : dem_(dem) {}

  // The structure's link: its Kinematics out, the particle solver runs as far as its messages
  // let it, the Wrench answering that Kinematics in.
  WrenchSample send(const KinematicsSample& kin) {
    log += " K" + label(kin.step, kin.iteration);
    to_dem_.push_back(kin);
    run_particles();
    const Awaited awaited = wrench_answering(kin);
    if (to_structure_.empty())
      throw std::runtime_error("the structure awaits " + awaited.text() + ": none came");
    WrenchSample w = to_structure_.front();
    to_structure_.pop_front();
    if (!awaited.matches(w.step, w.iteration))
      throw std::runtime_error("the structure awaits " + awaited.text() + ", got Wrench " +
                               label(w.step, w.iteration));
    return w;
  }

  std::string log;

 private:
  void run_particles() {
    for (;;) {
      const std::optional<Awaited> awaited = dem_.awaited();
      if (!awaited) {
        answer(dem_.run());
        continue;
      }
      if (to_dem_.empty()) return;
      const KinematicsSample kin = to_dem_.front();
      to_dem_.pop_front();
      if (!awaited->matches(kin.step, kin.iteration))
        throw std::runtime_error("the particle solver awaits " + awaited->text() +
                                 ", got Kinematics " + label(kin.step, kin.iteration));
      if (std::optional<WrenchSample> w = dem_.take(kin)) answer(*w);
    }
  }
  void answer(const WrenchSample& w) {
    log += " W" + label(w.step, w.iteration);
    to_structure_.push_back(w);
  }

  DemHandshake& dem_;
  std::deque<KinematicsSample> to_dem_;
  std::deque<WrenchSample> to_structure_;
};

// A structure that iterates with the particles: three fixed-point iterates per step, each
// advancing the sdof model from the step's start with the wrench the iterate before got.
class ThreeIterates final : public StructuralModel {
 public:
  explicit ThreeIterates(std::unique_ptr<StructuralModel> m) : m_(std::move(m)) {}
  std::vector<StructuralBody> bodies() const override { return m_->bodies(); }
  std::vector<MeasuredOutput> outputs() const override { return m_->outputs(); }
  void preload(const std::vector<BodyWrench>& w) override {
    m_->preload(w);
    guess_ = w;
  }
  std::vector<BodyKinematics> advance(double dt, const std::vector<BodyWrench>& w) override {
    return m_->advance(dt, w);
  }
  bool iterates_with_particles() const override { return true; }
  std::vector<BodyKinematics> advance_iterated(double dt, const ParticleProbe& probe) override {
    std::stringstream start;
    m_->checkpoint(start);
    std::vector<BodyKinematics> kin;
    for (int i = 0; i < 3; ++i) {
      start.clear();
      start.seekg(0);
      m_->restore(start);
      kin = m_->advance(dt, guess_);
      guess_ = probe(kin);
    }
    return kin;
  }
  double time() const override { return m_->time(); }
  std::vector<BodyKinematics> kinematics() const override { return m_->kinematics(); }
  std::vector<double> measured() const override { return m_->measured(); }
  Excitation excitation() const override { return m_->excitation(); }
  void set_excitation(double amplitude, double frequency) override {
    m_->set_excitation(amplitude, frequency);
  }
  StructureEnergy energy() const override { return m_->energy(); }
  void checkpoint(std::ostream& out) const override { m_->checkpoint(out); }
  void restore(std::istream& in) override { m_->restore(in); }

 private:
  std::unique_ptr<StructuralModel> m_;
  std::vector<BodyWrench> guess_;
};

// The seated ball on a forced sdof at 20 Hz: its wrench follows the cup's acceleration, so
// interpolated, extrapolated and iterated kinematics each give other bits.
Scenario forced_ball() {
  return test::scenario_from_text(
      test::seated_ball_scenario(0.005,
                                 "sdof { body: \"mass\" mass: 0.2 natural_frequency: 15 "
                                 "damping_ratio: 0.01 force { amplitude: 1 frequency: 20 } }"));
}

// One particle solver and the two sides on it, settled and started at step 0.
struct Sides {
  Sides(const Scenario& s, bool iterating) : solver(ParticleSolver::create(s.scene())) {
    const double interval = 4 * solver->dt();
    std::unique_ptr<StructuralModel> model = create_structural_model(s);
    if (iterating) model = std::make_unique<ThreeIterates>(std::move(model));
    structure = std::make_unique<StructureSide>(std::move(model), 1, interval);
    dem = std::make_unique<DemSide>(*solver, interval);
    wrench.mean = wrench.end = dem->settle(s.scene());
    kin = structure->start(wrench.mean);
  }
  std::unique_ptr<ParticleSolver> solver;
  std::unique_ptr<StructureSide> structure;
  std::unique_ptr<DemSide> dem;
  KinematicsSample kin;  // step k
  WrenchSample wrench;   // W(k)
};

bool same_bits(const WrenchSample& a, const WrenchSample& b) {
  return a.step == b.step && a.iteration == b.iteration && a.mean.size() == b.mean.size() &&
         std::memcmp(a.mean.data(), b.mean.data(), a.mean.size() * sizeof(BodyWrench)) == 0 &&
         std::memcmp(a.end.data(), b.end.data(), a.end.size() * sizeof(BodyWrench)) == 0;
}
bool same_bits(const KinematicsSample& a, const KinematicsSample& b) {
  return a.step == b.step && a.time == b.time && a.bodies.size() == b.bodies.size() &&
         std::memcmp(a.bodies.data(), b.bodies.data(), a.bodies.size() * sizeof(BodyKinematics)) ==
             0;
}

// The scheme's calls made by hand (the order in step_handshake.h's heading) -> W(k+1), kin(k+1).
void reference_exchange(Sides& r, CouplingSchemeKind scheme) {
  const uint64_t k = r.kin.step;
  KinematicsSample next;
  if (r.structure->iterates()) {
    next = r.structure->step_iterated(
        k,
        [&](const KinematicsSample& trial) {
          return trial.iteration == 0 ? r.dem->step(k, r.kin, &trial)
                                      : r.dem->repeat(k, r.kin, trial);
        },
        &r.wrench);
  } else {
    next = r.structure->step(k, r.wrench.mean);
    r.wrench = r.dem->step(k, r.kin, scheme == CouplingSchemeKind::kSerial ? &next : nullptr);
  }
  r.kin = next;
}

// Six exchanges through the fake wire against the calls by hand; returns the wire's log.
std::string run_against_reference(CouplingSchemeKind scheme, bool iterating) {
  const Scenario s = forced_ball();
  Sides h(s, iterating), r(s, iterating);
  r.dem->keep_step_start(iterating);
  DemHandshake particles(*h.dem, scheme, iterating, true);
  particles.start(h.kin, h.wrench);
  FakeWire wire(particles);
  double energy_k = particles.energy();
  for (int i = 0; i < 6; ++i) {
    h.kin = structure_exchange(*h.structure, h.kin, &h.wrench, [&](const KinematicsSample& trial) {
      const WrenchSample w = wire.send(trial);
      // Every iterate starts from the particles' state at t_k.
      EXPECT_EQ(w.losses.initial_total(), energy_k) << "Wrench " << w.step;
      return w;
    });
    energy_k = mechanical_energy(h.wrench.losses);  // the state fields: the energy at t_k+1
    reference_exchange(r, scheme);
    EXPECT_TRUE(same_bits(h.kin, r.kin)) << "Kinematics " << r.kin.step;
    EXPECT_TRUE(same_bits(h.wrench, r.wrench)) << "Wrench " << r.wrench.step;
  }
  EXPECT_NE(h.wrench.mean[0].force.z, 0);
  return wire.log;
}

TEST(StepHandshake, SerialAnswersEachKinematicsWithItsWrench) {
  EXPECT_EQ(run_against_reference(CouplingSchemeKind::kSerial, false),
            " K1 W1 K2 W2 K3 W3 K4 W4 K5 W5 K6 W6");
}

// W(k+1) from Kinematics(k): the first Wrench needs no message, every later one the structure's
// Kinematics of the step before, while the structure computes the next.
TEST(StepHandshake, ParallelAnswersFromTheKinematicsBefore) {
  EXPECT_EQ(run_against_reference(CouplingSchemeKind::kParallel, false),
            " K1 W1 W2 K2 W3 K3 W4 K4 W5 K5 W6 K6 W7");
}

// Every iterate answered by the interval run again; the next step's Kinematics accepts the last.
TEST(StepHandshake, IteratesAreRunAgainAndTheNextStepAcceptsTheLast) {
  EXPECT_EQ(run_against_reference(CouplingSchemeKind::kSerial, true),
            " K1 W1 K1.1 W1.1 K1.2 W1.2 K2 W2 K2.1 W2.1 K2.2 W2.2 K3 W3 K3.1 W3.1 K3.2 W3.2"
            " K4 W4 K4.1 W4.1 K4.2 W4.2 K5 W5 K5.1 W5.1 K5.2 W5.2 K6 W6 K6.1 W6.1 K6.2 W6.2");
}

// What each half waits for, in the words the services' timeouts and messages use.
TEST(StepHandshake, AwaitedNamesTheStepAndIteration) {
  KinematicsSample trial;
  trial.step = 5;
  EXPECT_EQ(wrench_answering(trial).text(), "Wrench step 5");
  trial.iteration = 2;
  const Awaited w = wrench_answering(trial);
  EXPECT_EQ(w.text(), "Wrench step 5 iteration 2");
  EXPECT_TRUE(w.matches(5, 2));
  EXPECT_FALSE(w.matches(5, 1));
  EXPECT_FALSE(w.matches(6, 0));

  const Scenario s = forced_ball();
  Sides serial(s, false), iterating(s, true), parallel(s, false);
  DemHandshake a(*serial.dem, CouplingSchemeKind::kSerial, false, false);
  a.start(serial.kin, serial.wrench);
  ASSERT_TRUE(a.awaited());
  EXPECT_EQ(a.awaited()->text(), "Kinematics step 1");
  EXPECT_TRUE(a.awaited()->matches(1, 3));  // any iteration of a step not iterated

  DemHandshake b(*iterating.dem, CouplingSchemeKind::kSerial, true, false);
  b.start(iterating.kin, iterating.wrench);
  ASSERT_TRUE(b.take(iterating.structure->step(0, iterating.wrench.mean)));
  ASSERT_TRUE(b.iterating());
  EXPECT_EQ(b.awaited()->text(), "Kinematics step 1 iteration 1 or step 2");
  EXPECT_TRUE(b.awaited()->matches(2, 0));
  EXPECT_FALSE(b.awaited()->matches(2, 1));
  EXPECT_FALSE(b.awaited()->matches(1, 2));

  DemHandshake c(*parallel.dem, CouplingSchemeKind::kParallel, false, false);
  c.start(parallel.kin, parallel.wrench);
  EXPECT_FALSE(c.awaited()) << "the first step runs on the starting Kinematics";
  c.run();
  EXPECT_EQ(c.awaited()->text(), "Kinematics step 1");
  EXPECT_EQ(c.step(), 1u);
}

// A message of another step than the one awaited: DemSide's refusal, as before the handshake
// was one piece; and a run without the message the step needs.
TEST(StepHandshake, AWrongStepIsRefusedNamingBothSteps) {
  const Scenario s = forced_ball();
  Sides h(s, false);
  DemHandshake particles(*h.dem, CouplingSchemeKind::kSerial, false, false);
  particles.start(h.kin, h.wrench);
  KinematicsSample late = h.kin;
  late.step = 3;
  try {
    particles.take(late);
    FAIL() << "a Kinematics of step 3 was taken for step 1";
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(),
                 "particle solver: got kinematics of step 0 and 3 while waiting for step 0");
  }
  try {
    particles.run();
    FAIL() << "step 0 ran without its Kinematics(1)";
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "particle solver: step 0 needs Kinematics step 1");
  }
  EXPECT_THROW(DemHandshake(*h.dem, CouplingSchemeKind::kParallel, true, false),
               std::invalid_argument);
}

}  // namespace
}  // namespace pdsim
