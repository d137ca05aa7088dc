// Checkpoint and restore (DESIGN.md §3: "a restart continues bit-identically"): a shaken,
// colliding scene with Mindlin history, friction and rolling resistance is checkpointed at step
// k and continued to 2k; a fresh solver restored from the checkpoint and continued to 2k must
// give the same particle state, ledger and wrench bit for bit, in float and in double. A
// checkpoint of another scene and a truncated file are refused with a message.
//
// Exact comparisons (memcmp / ==) on purpose: a restart is the same computation, so any
// difference is a bug (state not saved), not round-off. Run time: about 1 s in Release.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/core/format.h"
#include "dem/core/motion.h"
#include "dem/core/solver.h"
#include "dem/scene/scene_io.h"
#include "dem/scene/scene_validate.h"

namespace pdsim {
namespace {

// A block of nx*ny*nz steel grains (r = 1 mm, 0.05 mm apart) with random velocities up to
// 0.5 m/s, in a box shaken along z and rocked about x, under gravity: they collide at once, so
// contacts (and Mindlin springs) exist at every checkpoint. Hertz softened 1000x for a larger
// step. `friction` lets a test change one coefficient (another scene, same particle count).
std::string colliding_scene(const std::string& name, int nx, int ny, int nz, const char* precision,
                            double friction = 0.4) {
  const double r = 1e-3, s = 2.05e-3;
  std::string grains;
  uint64_t state = 12345;
  auto uniform = [&state]() {  // LCG: the same numbers on every platform
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5;
  };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double x = (i - 0.5 * (nx - 1)) * s, y = (j - 0.5 * (ny - 1)) * s,
                     z = (k - 0.5 * (nz - 1)) * s;
        const double vx = uniform(), vy = uniform(), vz = uniform();
        grains += strf("  explicit { position { x: %.17g y: %.17g z: %.17g } "
                       "velocity { x: %.17g y: %.17g z: %.17g } }\n",
                       x, y, z, vx, vy, vz);
      }
  const double hx = 0.5 * nx * s + 0.5e-3, hy = 0.5 * ny * s + 0.5e-3, hz = 0.5 * nz * s + 0.5e-3;
  return strf(R"pb(
name: "%s"
material { name: "steel" density: 7800 youngs_modulus: 2.1e11 poisson_ratio: 0.3 }
interaction { material_a: "steel" material_b: "steel" restitution: 0.7 friction: %.17g rolling_friction: 0.02 }
interaction { material_a: "steel" material_b: "wall" restitution: 0.6 friction: %.17g rolling_friction: 0.02 }
contact { normal: HERTZ tangential: MINDLIN rolling: CONSTANT_TORQUE young_scale: 1e-3 }
body {
  name: "damper"
  motion {
    translation { axis { z: 1 } amplitude: 5e-4 frequency: 50 }
    rotation { axis { x: 1 } amplitude: 0.1 frequency: 20 }
  }
  cavity { name: "box" box { half_extents { x: %.17g y: %.17g z: %.17g } } }
}
particles {
  name: "grains" cavity: "box" material: "steel" radius: %.17g
%s}
gravity { z: -9.81 }
time_step { characteristic_speed: 2 }
precision: %s
duration: 1
)pb",
              name.c_str(), friction, friction, hx, hy, hz, r, grains.c_str(), precision);
}

Scene checked_scene(const std::string& text) {
  Scene scene = parse_scene_text(text, "checkpoint-test");
  std::string problems;
  for (const SceneProblem& p : validate_scene(scene)) problems += format_problem(p) + "\n";
  EXPECT_TRUE(problems.empty()) << problems;
  return scene;
}

template <class V>
bool same_bits(const std::vector<V>& a, const std::vector<V>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(V)) == 0;
}

bool same_bits(const V3d& a, const V3d& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Everything a continued run hands out, compared bit for bit.
void expect_identical(ParticleSolver& a, const IntervalResult& ra, ParticleSolver& b,
                      const IntervalResult& rb, const KinematicsSource& motion) {
  EXPECT_EQ(a.steps(), b.steps());
  EXPECT_EQ(a.time(), b.time());
  const ParticleSnapshot sa = a.snapshot(), sb = b.snapshot();
  EXPECT_TRUE(same_bits(sa.position, sb.position)) << "positions differ";
  EXPECT_TRUE(same_bits(sa.velocity, sb.velocity)) << "velocities differ";
  EXPECT_TRUE(same_bits(sa.spin, sb.spin)) << "spins differ";
  const EnergyLedger la = a.ledger(motion), lb = b.ledger(motion);
  EXPECT_EQ(la.SerializeAsString(), lb.SerializeAsString())
      << "ledger differs:\n" << la.DebugString() << "vs\n" << lb.DebugString();
  EXPECT_EQ(ra.losses.SerializeAsString(), rb.losses.SerializeAsString()) << "interval losses";
  ASSERT_EQ(ra.end.size(), rb.end.size());
  for (size_t i = 0; i < ra.end.size(); ++i) {
    EXPECT_TRUE(same_bits(ra.end[i].force, rb.end[i].force)) << "end wrench force";
    EXPECT_TRUE(same_bits(ra.end[i].moment, rb.end[i].moment)) << "end wrench moment";
    EXPECT_TRUE(same_bits(ra.mean[i].force, rb.mean[i].force)) << "mean wrench force";
    EXPECT_TRUE(same_bits(ra.mean[i].moment, rb.mean[i].moment)) << "mean wrench moment";
  }
}

constexpr int kSteps = 250;  // checkpoint at step 250 (storage re-sorted at 100 and 200), end at 500

class Checkpoint : public ::testing::TestWithParam<const char*> {};

TEST_P(Checkpoint, RestartContinuesBitIdentically) {
  const Scene scene = checked_scene(colliding_scene("checkpoint-a", 5, 5, 4, GetParam()));
  const PrescribedMotion motion(scene);
  auto a = ParticleSolver::create(scene);
  ASSERT_EQ(a->precision_name(), std::string(GetParam()) == "FLOAT" ? "float" : "double");
  const double interval = kSteps * a->dt();
  a->advance(interval, motion);
  // Contacts are under way at the checkpoint (the springs and overlaps store energy), and
  // friction has acted: the history really is part of the state being saved.
  const EnergyLedger at_checkpoint = a->ledger(motion);
  EXPECT_GT(at_checkpoint.elastic(), 0.0);
  EXPECT_GT(at_checkpoint.sliding_friction() + at_checkpoint.tangential_damping(), 0.0);
  const double time_at_checkpoint = a->time();
  std::stringstream file;
  a->checkpoint(file);
  const IntervalResult ra = a->advance(interval, motion);

  auto b = ParticleSolver::create(scene);
  std::istringstream in(file.str());
  b->restore(in);
  EXPECT_EQ(b->steps(), static_cast<uint64_t>(kSteps));
  EXPECT_EQ(b->time(), time_at_checkpoint);
  EXPECT_EQ(b->ledger(motion).SerializeAsString(), at_checkpoint.SerializeAsString());
  const IntervalResult rb = b->advance(interval, motion);
  expect_identical(*a, ra, *b, rb, motion);

  // The restored solver can itself be checkpointed and give the same file as the original.
  std::stringstream again_a, again_b;
  a->checkpoint(again_a);
  b->checkpoint(again_b);
  EXPECT_TRUE(again_a.str() == again_b.str()) << "checkpoints at step 2k differ";
}

INSTANTIATE_TEST_SUITE_P(Precision, Checkpoint, ::testing::Values("DOUBLE", "FLOAT"));

std::string restore_error(ParticleSolver& solver, const std::string& bytes) {
  std::istringstream in(bytes);
  try {
    solver.restore(in);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

class CheckpointRefusal : public ::testing::Test {
 protected:
  void SetUp() override {
    auto a = ParticleSolver::create(scene);
    a->advance(20 * a->dt(), PrescribedMotion(scene));
    std::stringstream out;
    a->checkpoint(out);
    file = out.str();
  }
  Scene scene = checked_scene(colliding_scene("checkpoint-a", 5, 5, 4, "DOUBLE"));
  std::string file;
};

TEST_F(CheckpointRefusal, AnotherSceneIsRefused) {
  // Fewer particles.
  auto other = ParticleSolver::create(checked_scene(colliding_scene("other-scene", 5, 5, 3, "DOUBLE")));
  const std::string msg = restore_error(*other, file);
  EXPECT_EQ(msg,
            "checkpoint: written for scene `checkpoint-a` (100 particles, double), not this one; "
            "restart from a checkpoint of the same scene file");
  // Same name and particle count, one coefficient changed: the scene hash tells them apart.
  auto changed = ParticleSolver::create(checked_scene(colliding_scene("checkpoint-a", 5, 5, 4, "DOUBLE", 0.3)));
  EXPECT_NE(restore_error(*changed, file).find("not this one"), std::string::npos);
  // The same scene in the other precision.
  auto single = ParticleSolver::create(checked_scene(colliding_scene("checkpoint-a", 5, 5, 4, "FLOAT")));
  EXPECT_NE(restore_error(*single, file).find("not this one"), std::string::npos);
  // Not a checkpoint at all.
  auto same = ParticleSolver::create(scene);
  EXPECT_EQ(restore_error(*same, "name: \"checkpoint-a\"\n"), "checkpoint: not a pdsim checkpoint (bad magic)");
  // And the genuine file still restores.
  EXPECT_EQ(restore_error(*same, file), "");
}

TEST_F(CheckpointRefusal, TruncatedFileIsRefused) {
  ASSERT_GT(file.size(), 1000u);
  // Every cut in the magic, the header and the first blocks, then every 61st byte, then every
  // cut near the end: each must throw, with a message that names the checkpoint.
  std::vector<size_t> cuts;
  for (size_t c = 0; c < 200; ++c) cuts.push_back(c);
  for (size_t c = 200; c + 200 < file.size(); c += 61) cuts.push_back(c);
  for (size_t c = file.size() - 200; c < file.size(); ++c) cuts.push_back(c);
  auto solver = ParticleSolver::create(scene);
  int refused = 0;
  for (size_t cut : cuts) {
    const std::string msg = restore_error(*solver, file.substr(0, cut));
    EXPECT_EQ(msg.rfind("checkpoint: ", 0), 0u) << "cut at " << cut << " of " << file.size()
                                                 << " bytes: " << (msg.empty() ? "accepted" : msg);
    refused += !msg.empty();
  }
  EXPECT_EQ(refused, static_cast<int>(cuts.size()));
  // The last block cut short names what is missing.
  EXPECT_NE(restore_error(*solver, file.substr(0, file.size() - 1)).find("truncated"),
            std::string::npos);
}

}  // namespace
}  // namespace pdsim
