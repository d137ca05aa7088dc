#include "dem/scene/poured_validate.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "dem/scene/cavity_geometry.h"

namespace pdsim {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string text(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.4g", v);
  return s;
}

std::string vector_text(const Vec3& v) {
  return "{ x: " + text(v.x()) + " y: " + text(v.y()) + " z: " + text(v.z()) + " }";
}

bool usable(const Vec3& v) {
  const double n = std::sqrt(v.x() * v.x() + v.y() * v.y() + v.z() * v.z());
  return std::isfinite(n) && n > 0;
}

const Cavity* find_cavity(const Scene& scene, const std::string& name) {
  for (const Body& b : scene.body())
    for (const Cavity& c : b.cavity())
      if (c.name() == name) return &c;
  return nullptr;
}

}  // namespace

std::vector<SceneProblem> poured_packing_problems(const Scene& scene, int i) {
  std::vector<SceneProblem> problems;
  const ParticleSet& set = scene.particles(i);
  const std::string path = "particles[" + std::to_string(i) + "].packing.poured";
  const PouredPacking& poured = set.packing().poured();
  if (poured.field_case() == PouredPacking::kDirection && !usable(poured.direction()))
    problems.push_back({path + ".direction", vector_text(poured.direction()),
                        "the direction the grains fall along must be finite and non-zero, e.g. "
                        "direction { z: -1 }"});
  if (poured.field_case() == PouredPacking::kSpinAxis && !usable(poured.spin_axis()))
    problems.push_back({path + ".spin_axis", vector_text(poured.spin_axis()),
                        "the spin axis must be finite and non-zero, e.g. spin_axis { z: 1 }"});
  if (poured.field_case() == PouredPacking::FIELD_NOT_SET && !usable(scene.gravity()))
    problems.push_back({path, "{ }",
                        "without gravity the grains need a field to fall along; give poured { "
                        "direction { z: -1 } } "
                        "or poured { spin_axis { z: 1 } }, or set the scene's gravity"});
  const Cavity* cavity = find_cavity(scene, set.cavity());
  if (cavity == nullptr || cavity->has_plane()) {
    if (cavity != nullptr)
      problems.push_back({path, "{ ... }",
                          "cavity `" + set.cavity() +
                              "` is a plane (unbounded): a poured bed needs a closed cavity"});
    return problems;  // an unknown cavity is the scene validator's to report
  }
  const double volume = cavity_volume(*cavity);
  const double r = set.radius() > 0 ? set.radius() : set.radius_max();
  const double solid = set.amount_case() == ParticleSet::kCount
                           ? set.count() * 4.0 / 3.0 * kPi * r * r * r
                           : set.fill_fraction() * volume;
  if (volume > 0 && solid / volume > kMaxPouredFraction) {
    const std::string field = set.amount_case() == ParticleSet::kCount ? "count" : "fill_fraction";
    problems.push_back({"particles[" + std::to_string(i) + "]." + field,
                        field == "count" ? std::to_string(set.count()) : text(set.fill_fraction()),
                        "the grains would fill " + text(solid / volume) + " of cavity `" +
                            set.cavity() + "`, more than a random bed holds (" +
                            text(kMaxPouredFraction) + "); use fewer or smaller grains"});
  }
  return problems;
}

}  // namespace pdsim
