#include "dem/scene/poured_validate.h"

#include <cmath>
#include <string>

#include "dem/scene/cavity_geometry.h"
#include "dem/scene/value_range.h"

namespace pdsim {
namespace {

constexpr double kPi = 3.14159265358979323846;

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
  if (set.packing().poured().field_case() == PouredPacking::FIELD_NOT_SET &&
      !direction_problem(scene.gravity()).empty())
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
    problems.push_back(
        {"particles[" + std::to_string(i) + "]." + field,
         field == "count" ? std::to_string(set.count()) : number_text(set.fill_fraction()),
         "the grains would fill " + rounded_text(solid / volume, 3) + " of cavity `" +
             set.cavity() + "`, more than a random bed holds (" + number_text(kMaxPouredFraction) +
             "); use fewer or smaller grains"});
  }
  return problems;
}

}  // namespace pdsim
