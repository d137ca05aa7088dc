// Reading scene files: syntax errors with file:line:column, load-time validation, and the
// cavity geometry validation relies on (volumes against closed forms, containment at the wall).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "dem/scene/cavity_geometry.h"
#include "dem/scene/scene_io.h"
#include "dem/scene/scene_validate.h"
#include "minimal_scene.h"

namespace pdsim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Writes `text` to a file of its own under the build tree and returns its path.
std::string write_scene(const std::string& name, const std::string& text) {
  const std::filesystem::path dir = std::filesystem::path(PDSIM_BINARY_DIR) / "scene_files";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

// The SceneError message `load` throws, or a failure when it throws none.
template <class Load>
std::string error_of(Load load) {
  try {
    load();
  } catch (const SceneError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no SceneError thrown";
  return "";
}

Vec3 vec(double x, double y, double z) {
  Vec3 v;
  v.set_x(x);
  v.set_y(y);
  v.set_z(z);
  return v;
}

// ---- Parsing ---------------------------------------------------------------------------------

TEST(SceneParse, MinimalSceneParsesAndValidates) {
  const Scene scene = parse_scene_text(kMinimalScene, "minimal.pbtxt");
  EXPECT_EQ(scene.name(), "minimal");
  EXPECT_DOUBLE_EQ(scene.particles(0).radius(), 0.0015);
  EXPECT_EQ(scene.particles(0).count(), 50u);
  EXPECT_TRUE(validate_scene(scene).empty());
}

TEST(SceneParse, SyntaxErrorGivesFileLineColumn) {
  const std::string text = "material {\n  name: \"steel\"\n  density 7800\n}\n";
  EXPECT_EQ(error_of([&] { parse_scene_text(text, "bad.pbtxt"); }),
            "bad.pbtxt:3:11: Expected \":\", found \"7800\".");
}

TEST(SceneParse, UnknownFieldPointsAtItsName) {
  const std::string text = "duration: 1\nmaterial { name: \"steel\" densty: 7800 }\n";
  EXPECT_EQ(error_of([&] { parse_scene_text(text, "typo.pbtxt"); }),
            "typo.pbtxt:2:26: Message type \"pdsim.Material\" has no field named \"densty\".");
}

TEST(SceneParse, UnknownEnumValuePointsAtIt) {
  EXPECT_EQ(error_of([] { parse_scene_text("contact { normal: HERZ }", "enum.pbtxt"); }),
            "enum.pbtxt:1:19: Unknown enumeration value of \"HERZ\" for field \"normal\".");
}

TEST(SceneParse, TwoShapesInOneCavityPointAtTheSecond) {
  const std::string text = "body { cavity { box { } sphere { } } }";
  EXPECT_EQ(error_of([&] { parse_scene_text(text, "s.pbtxt"); }),
            "s.pbtxt:1:25: Field \"sphere\" is specified along with field \"box\", another member "
            "of oneof \"shape\".");
}

TEST(SceneParse, ColumnsCountTabsAsProtobufDoes) {
  // A tab reaches column 9 (1-based), as in protobuf's own messages.
  EXPECT_EQ(error_of([] { parse_scene_text("duration: 1\n\tduration: 2\n", "tab.pbtxt"); }),
            "tab.pbtxt:2:9: Non-repeated field \"duration\" is specified multiple times.");
}

// ---- Loading ---------------------------------------------------------------------------------

TEST(SceneLoad, MissingFileNamesThePath) {
  const std::string path = "/nonexistent/dir/scene.pbtxt";
  const std::string error = error_of([&] { load_scene_file(path); });
  EXPECT_NE(error.find("cannot read scene file `/nonexistent/dir/scene.pbtxt`"), std::string::npos)
      << error;
}

TEST(SceneLoad, SyntaxErrorNamesTheFile) {
  const std::string path = write_scene("syntax.pbtxt", "duration: 1\nbody {\n");
  EXPECT_EQ(error_of([&] { load_scene_file(path); }), path + ":3:1: Expected identifier, got: ");
}

TEST(SceneLoad, ListsEveryProblemOnItsOwnLine) {
  std::string text = kMinimalScene;
  text.replace(text.find("radius: 0.0015"), 14, "radius: -0.001");
  text.replace(text.find("duration: 0.5"), 13, "duration: 0");
  const std::string path = write_scene("two_problems.pbtxt", text);
  EXPECT_EQ(error_of([&] { load_scene_file(path); }),
            path +
                ": field `duration` = 0: duration must be in (0, 10000]; give the simulated time "
                "in s, e.g. duration: 1\n" +
                path +
                ": field `particles[0].radius` = -0.001: radius must be in [1e-6, 1]; give the "
                "grain radius in metres, e.g. radius: 0.0015");
}

TEST(SceneLoad, NormalisesAxesAndNormals) {
  std::string text = kMinimalScene;
  text.replace(text.find("cylinder { axis { z: 1 }"), 24, "cylinder { axis { x: 3 z: 4 }");
  const Scene scene = load_scene_file(write_scene("axes.pbtxt", text));
  const Vec3& axis = scene.body(0).cavity(0).cylinder().axis();
  EXPECT_DOUBLE_EQ(axis.x(), 0.6);
  EXPECT_DOUBLE_EQ(axis.z(), 0.8);
  EXPECT_DOUBLE_EQ(scene.body(0).motion().translation(0).axis().z(), 1.0);
}

// The example in the scene reference must stay a scene that runs.
TEST(SceneLoad, ReferenceDocExampleIsValid) {
  std::ifstream doc(std::string(PDSIM_SOURCE_DIR) + "/docs/scene-reference.md");
  ASSERT_TRUE(doc) << "docs/scene-reference.md not found";
  const std::string text((std::istreambuf_iterator<char>(doc)), std::istreambuf_iterator<char>());
  const std::string fence = "```pbtxt\n";
  const std::size_t start = text.find(fence);
  ASSERT_NE(start, std::string::npos) << "no ```pbtxt block in the scene reference";
  const std::size_t body = start + fence.size();
  const std::string example = text.substr(body, text.find("```", body) - body);
  EXPECT_NO_THROW(load_scene_file(write_scene("reference_example.pbtxt", example)));
}

// ---- Cavity geometry -------------------------------------------------------------------------

Cavity cylinder(Vec3 axis, double radius, double length, Vec3 center = Vec3()) {
  Cavity c;
  *c.mutable_cylinder()->mutable_axis() = axis;
  *c.mutable_cylinder()->mutable_center() = center;
  c.mutable_cylinder()->set_radius(radius);
  c.mutable_cylinder()->set_length(length);
  return c;
}

Cavity box(Vec3 center, Vec3 half_extents) {
  Cavity c;
  *c.mutable_box()->mutable_center() = center;
  *c.mutable_box()->mutable_half_extents() = half_extents;
  return c;
}

Cavity sphere(Vec3 center, double radius) {
  Cavity c;
  *c.mutable_sphere()->mutable_center() = center;
  c.mutable_sphere()->set_radius(radius);
  return c;
}

Cavity plane(Vec3 point, Vec3 normal) {
  Cavity c;
  *c.mutable_plane()->mutable_point() = point;
  *c.mutable_plane()->mutable_normal() = normal;
  return c;
}

TEST(CavityGeometry, VolumesMatchClosedForms) {
  EXPECT_DOUBLE_EQ(cavity_volume(cylinder(vec(0, 0, 1), 0.01, 0.02)), kPi * 0.01 * 0.01 * 0.02);
  EXPECT_DOUBLE_EQ(cavity_volume(box(vec(1, 2, 3), vec(0.01, 0.02, 0.03))), 0.02 * 0.04 * 0.06);
  EXPECT_DOUBLE_EQ(cavity_volume(sphere(vec(0, 0, 0), 0.02)), 4.0 / 3.0 * kPi * 8e-6);
  EXPECT_EQ(cavity_volume(plane(vec(0, 0, 0), vec(0, 0, 1))), kInf);
  EXPECT_EQ(cavity_volume(Cavity()), 0.0);
}

TEST(CavityGeometry, SphereContainsUpToTheClearance) {
  const Cavity c = sphere(vec(1, 0, 0), 1.0);
  EXPECT_TRUE(cavity_contains(c, vec(1.7, 0, 0), 0.3));  // exactly 0.3 from the wall
  EXPECT_FALSE(cavity_contains(c, vec(1.7 + 1e-9, 0, 0), 0.3));
  EXPECT_TRUE(cavity_contains(c, vec(1, 0, 0), 1.0));
}

TEST(CavityGeometry, BoxContainsUpToEachFace) {
  const Cavity c = box(vec(1, 1, 1), vec(1, 2, 3));
  EXPECT_TRUE(cavity_contains(c, vec(1.9, 1, 1), 0.1));
  EXPECT_FALSE(cavity_contains(c, vec(1.9 + 1e-9, 1, 1), 0.1));
  EXPECT_TRUE(cavity_contains(c, vec(1, 1, -1.5), 0.5));
  EXPECT_FALSE(cavity_contains(c, vec(1, 1, -1.5 - 1e-9), 0.5));
}

TEST(CavityGeometry, CylinderContainsUpToSideAndCaps) {
  const Cavity c = cylinder(vec(0, 0, 2), 0.5, 2.0);  // the axis need not be a unit vector
  EXPECT_TRUE(cavity_contains(c, vec(0.4, 0, 0), 0.1));
  EXPECT_FALSE(cavity_contains(c, vec(0.4 + 1e-9, 0, 0), 0.1));
  EXPECT_TRUE(cavity_contains(c, vec(0, 0, -0.9), 0.1));
  EXPECT_FALSE(cavity_contains(c, vec(0, 0, -0.9 - 1e-9), 0.1));
  // Tilted axis: the side is sqrt(0.5^2) away across the axis.
  const Cavity tilted = cylinder(vec(1, 1, 0), 0.5, 2.0);
  EXPECT_TRUE(cavity_contains(tilted, vec(0.25, -0.25, 0), 0.5 - std::sqrt(0.125)));
  EXPECT_FALSE(cavity_contains(tilted, vec(0.25, -0.25, 0), 0.5 - std::sqrt(0.125) + 1e-9));
}

TEST(CavityGeometry, PlaneContainsOnItsNormalSide) {
  const Cavity c = plane(vec(0, 0, 1), vec(0, 0, 5));
  EXPECT_TRUE(cavity_contains(c, vec(3, 4, 1.2), 0.2));
  EXPECT_FALSE(cavity_contains(c, vec(3, 4, 1.2 - 1e-9), 0.2));
  EXPECT_FALSE(cavity_contains(c, vec(0, 0, 0.5), 0.0));
}

TEST(CavityGeometry, ZeroAxisContainsNothing) {
  EXPECT_FALSE(cavity_contains(cylinder(vec(0, 0, 0), 1, 1), vec(0, 0, 0), 0));
  EXPECT_FALSE(cavity_contains(plane(vec(0, 0, 0), vec(0, 0, 0)), vec(0, 0, 1), 0));
  EXPECT_FALSE(cavity_contains(Cavity(), vec(0, 0, 0), 0));
}

void expect_bounds(const Cavity& c, Vec3 lo, Vec3 hi) {
  Vec3 got_lo;
  Vec3 got_hi;
  cavity_bounds(c, &got_lo, &got_hi);
  EXPECT_DOUBLE_EQ(got_lo.x(), lo.x());
  EXPECT_DOUBLE_EQ(got_lo.y(), lo.y());
  EXPECT_DOUBLE_EQ(got_lo.z(), lo.z());
  EXPECT_DOUBLE_EQ(got_hi.x(), hi.x());
  EXPECT_DOUBLE_EQ(got_hi.y(), hi.y());
  EXPECT_DOUBLE_EQ(got_hi.z(), hi.z());
}

TEST(CavityGeometry, BoundsOfEachShape) {
  expect_bounds(cylinder(vec(0, 0, 3), 0.5, 2.0, vec(1, 0, 0)), vec(0.5, -0.5, -1),
                vec(1.5, 0.5, 1));
  // Axis (1, 0, 1)/sqrt 2: along x and z the half-length's and the disk's share, sqrt(0.5) each.
  const double e = std::sqrt(0.5) * 1.0 + 0.5 * std::sqrt(0.5);
  expect_bounds(cylinder(vec(1, 0, 1), 0.5, 2.0), vec(-e, -0.5, -e), vec(e, 0.5, e));
  expect_bounds(box(vec(1, 1, 1), vec(1, 2, 3)), vec(0, -1, -2), vec(2, 3, 4));
  expect_bounds(sphere(vec(0, 1, 0), 2), vec(-2, -1, -2), vec(2, 3, 2));
  expect_bounds(plane(vec(0, 0.5, 0), vec(0, 2, 0)), vec(-kInf, 0.5, -kInf), vec(kInf, kInf, kInf));
  expect_bounds(plane(vec(0, 0, 0), vec(1, 1, 0)), vec(-kInf, -kInf, -kInf), vec(kInf, kInf, kInf));
}

}  // namespace
}  // namespace pdsim
