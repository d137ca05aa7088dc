// Shared by the checkpoint, determinism and batch tests: a scene of grains that collide at once (so
// contacts and Mindlin springs exist from the first step) and bit-for-bit comparisons.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "dem/core/format.h"
#include "dem/core/solver.h"
#include "dem/scene/scene_io.h"
#include "dem/scene/scene_validate.h"

namespace pdsim::test {

// A block of nx*ny*nz steel grains (r = 1 mm, 0.05 mm apart) with random velocities up to
// 0.5 m/s, in a box shaken along z and rocked about x, under gravity: they collide at once, so
// contacts (and Mindlin springs) exist at every checkpoint. Hertz softened 1000x for a larger
// step. `friction` lets a test change one coefficient (another scene, same particle count).
inline std::string colliding_scene(const std::string& name, int nx, int ny, int nz, const char* precision,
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

inline Scene checked_scene(const std::string& text) {
  Scene scene = parse_scene_text(text, "colliding-scene");
  std::string problems;
  for (const SceneProblem& p : validate_scene(scene)) problems += format_problem(p) + "\n";
  EXPECT_TRUE(problems.empty()) << problems;
  return scene;
}

template <class V>
bool same_bits(const std::vector<V>& a, const std::vector<V>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(V)) == 0;
}

// Three scenes for the batch tests: different sizes (600, 294 and 125 grains: 3, 2 and 1 blocks
// of 256), friction (another pair law each) and motion (b shaken twice as hard, c half as hard:
// each needs its own frames).
inline std::vector<Scene> batch_scenes(const char* precision) {
  std::vector<Scene> out{checked_scene(colliding_scene("batch-a", 10, 10, 6, precision)),
                         checked_scene(colliding_scene("batch-b", 7, 7, 6, precision, 0.2)),
                         checked_scene(colliding_scene("batch-c", 5, 5, 5, precision, 0.6))};
  out[1].mutable_body(0)->mutable_motion()->mutable_translation(0)->set_amplitude(1e-3);
  out[2].mutable_body(0)->mutable_motion()->mutable_translation(0)->set_amplitude(2.5e-4);
  return out;
}

inline bool same_bits(const V3d& a, const V3d& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// What a run leaves to compare: the end state, the ledger and every interval's result.
struct RunResult {
  ParticleSnapshot end;
  std::string ledger;               // serialized EnergyLedger at the end
  std::vector<IntervalResult> intervals;
  size_t particles = 0;
};

inline void expect_identical(const RunResult& a, const RunResult& b, const std::string& what) {
  EXPECT_TRUE(same_bits(a.end.position, b.end.position)) << what << ": positions differ";
  EXPECT_TRUE(same_bits(a.end.velocity, b.end.velocity)) << what << ": velocities differ";
  EXPECT_TRUE(same_bits(a.end.spin, b.end.spin)) << what << ": spins differ";
  EXPECT_EQ(a.ledger, b.ledger) << what << ": ledgers differ";
  ASSERT_EQ(a.intervals.size(), b.intervals.size());
  for (size_t i = 0; i < a.intervals.size(); ++i) {
    const IntervalResult &ra = a.intervals[i], &rb = b.intervals[i];
    EXPECT_EQ(ra.losses.SerializeAsString(), rb.losses.SerializeAsString())
        << what << ": interval " << i << " losses";
    for (size_t body = 0; body < ra.end.size(); ++body) {
      EXPECT_TRUE(same_bits(ra.end[body].force, rb.end[body].force)) << what << ": interval " << i;
      EXPECT_TRUE(same_bits(ra.end[body].moment, rb.end[body].moment)) << what << ": interval " << i;
      EXPECT_TRUE(same_bits(ra.mean[body].force, rb.mean[body].force)) << what << ": interval " << i;
      EXPECT_TRUE(same_bits(ra.mean[body].moment, rb.mean[body].moment)) << what << ": interval " << i;
    }
  }
}


}  // namespace pdsim::test
