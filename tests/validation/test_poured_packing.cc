// The poured packing (packing { poured { } }) against the poured-bed density: sequential
// deposition with rolling to a three-point rest (Visscher & Bolsterli, Nature 239:504, 1972)
// gives a solid fraction of 0.58 away from the walls (0.582 in their runs; 0.5815 Jullien &
// Meakin 1987), looser next to a flat wall; the bed never overlaps; the same seed gives the
// same bed; a fill that does not fit is refused with its field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "dem/core/format.h"
#include "dem/core/poured_packing.h"
#include "dem/core/scene_setup.h"
#include "dem/scene/scene_io.h"

namespace pdsim {
namespace {

constexpr double kR = 0.0015;
constexpr double kHalfWidth = 16 * kR;  // a box 16 grains wide

CavitySet box_cavity(double half_height) {
  Scene s;
  Cavity* c = s.add_body()->add_cavity();
  c->set_name("box");
  c->mutable_box()->mutable_half_extents()->set_x(kHalfWidth);
  c->mutable_box()->mutable_half_extents()->set_y(kHalfWidth);
  c->mutable_box()->mutable_half_extents()->set_z(half_height);
  return build_cavities(s, [](const std::string&) { return 0; });
}

// Solid fraction of a region by Monte Carlo points (n = 4e5: standard error ~8e-4).
template <class Inside>
double solid_fraction(const std::vector<V3d>& centres, const V3d& lo, const V3d& hi,
                      const Inside& inside) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  long in = 0, n = 0;
  while (n < 400000) {
    const V3d q{lo.x + (hi.x - lo.x) * u(rng), lo.y + (hi.y - lo.y) * u(rng),
                lo.z + (hi.z - lo.z) * u(rng)};
    if (!inside(q)) continue;
    ++n;
    for (const V3d& c : centres)
      if (norm2(q - c) < kR * kR) {
        ++in;
        break;
      }
  }
  return static_cast<double>(in) / static_cast<double>(n);
}

class PouredBed : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const CavitySet box = box_cavity(14 * kR);
    PourField down;
    down.direction = {0, 0, -1};
    bed_ = new PourResult(pour_grains(box, 0, std::vector<double>(2600, kR), down, 1, {}));
    top_ = -1e9;
    for (const V3d& c : bed_->centres) top_ = std::max(top_, c.z);
  }
  static void TearDownTestSuite() { delete bed_; }
  static PourResult* bed_;
  static double top_;
};
PourResult* PouredBed::bed_ = nullptr;
double PouredBed::top_ = 0;

// Away from the walls (5 radii from the side walls and the floor, 5 below the surface) the bed
// has the poured-bed density: 0.58 +- 0.015 (finite size and the Monte Carlo's error).
TEST_F(PouredBed, InteriorReachesThePouredBedDensity) {
  ASSERT_EQ(bed_->centres.size(), 2600u);
  const double m = kHalfWidth - 5 * kR;
  const double phi = solid_fraction(bed_->centres, {-m, -m, -14 * kR + 5 * kR},
                                    {m, m, top_ - 5 * kR}, [](const V3d&) { return true; });
  std::printf("2600 grains, bed %.1f radii deep; interior solid fraction %.4f\n",
              (top_ + 14 * kR) / kR, phi);
  EXPECT_NEAR(phi, 0.58, 0.015);
}

// Within one grain of a side wall the bed is looser than inside (the wall orders the first
// layer and leaves voids against it), as in real poured beds.
TEST_F(PouredBed, LooserNextToAWall) {
  const double m = kHalfWidth - 5 * kR, z0 = -14 * kR + 5 * kR, z1 = top_ - 5 * kR;
  const double wall =
      solid_fraction(bed_->centres, {-kHalfWidth, -m, z0}, {-kHalfWidth + 2 * kR, m, z1},
                     [](const V3d&) { return true; });
  const double inner =
      solid_fraction(bed_->centres, {-m, -m, z0}, {m, m, z1}, [](const V3d&) { return true; });
  std::printf("solid fraction within one diameter of a wall %.4f, inside %.4f\n", wall, inner);
  EXPECT_LT(wall, inner - 0.03);
}

// No two grains overlap and every grain clears the walls (to round-off).
TEST_F(PouredBed, NothingOverlaps) {
  const CavitySet box = box_cavity(14 * kR);
  double worst = 0;
  for (size_t i = 0; i < bed_->centres.size(); ++i) {
    worst = std::max(worst, kR - box.clearance(0, bed_->centres[i]));
    for (size_t j = i + 1; j < bed_->centres.size(); ++j)
      worst = std::max(worst, 2 * kR - norm(bed_->centres[i] - bed_->centres[j]));
  }
  EXPECT_LT(worst, 1e-9 * kR);
}

// A scene's set: the same seed gives the same bed, another seed another; a centrifugal field
// (spin_axis) piles the bed against the outer side of a hole off the axis.
Scene hole_scene(uint32_t count, uint64_t seed) {
  return parse_scene_text(strf(R"(
    material { name: "steel" density: 7850 youngs_modulus: 210e9 poisson_ratio: 0.3 }
    interaction { material_a: "steel" material_b: "steel" restitution: 0.6 friction: 0.3 }
    interaction { material_a: "steel" material_b: "wall" restitution: 0.6 friction: 0.3 }
    contact { normal: HERTZ tangential: MINDLIN }
    body { name: "gear" motion { at_rest: true }
           cavity { name: "hole" cylinder { center { x: 0.035 } axis { z: 1 } radius: 0.0055 length: 0.02 } } }
    particles { name: "beads" cavity: "hole" material: "steel" radius: 0.0015 count: %u
                packing { seed: %llu poured { spin_axis { z: 1 } } } }
    duration: 0.01)",
                               count, static_cast<unsigned long long>(seed)),
                          "poured hole");
}

TEST(PouredPacking, SameSeedSameBedAndOutwardInACentrifugalField) {
  const SceneSetup a(hole_scene(30, 4)), b(hole_scene(30, 4)), c(hole_scene(30, 5));
  ASSERT_EQ(a.particles.size(), 30u);
  double mean_radius = 0, differs = 0;
  for (size_t i = 0; i < 30; ++i) {
    EXPECT_EQ(norm(a.particles[i].position - b.particles[i].position), 0.0);
    differs = std::max(differs, norm(a.particles[i].position - c.particles[i].position));
    mean_radius += std::hypot(a.particles[i].position.x, a.particles[i].position.y) / 30;
  }
  EXPECT_GT(differs, kR);
  // The hole spans 0.0295-0.0405 m from the axis: a bed of 30 of its ~55 grains sits outside 0.035.
  EXPECT_GT(mean_radius, 0.036);
}

TEST(PouredPacking, AFillThatDoesNotFitNamesItsField) {
  try {
    SceneSetup setup(hole_scene(70, 1));
    FAIL() << "70 grains do not fit in the hole";
  } catch (const SceneError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("field `particles[0].count`: only "), std::string::npos) << what;
    EXPECT_NE(what.find("of 70 grains fit in cavity `hole` as a poured bed; use fewer or smaller "
                        "grains, or a bigger cavity"),
              std::string::npos)
        << what;
  }
}

}  // namespace
}  // namespace pdsim
