// Scene section `material`: names, density and, where Hertz contact uses a material, its
// elastic constants.
#include "dem/scene/contact_laws.h"
#include "dem/scene/scene_check.h"

namespace pdsim {
namespace {

constexpr Range kDensity = Range::closed(1, 1e5);           // kg/m^3: aerogel .. past osmium
constexpr Range kYoungsModulus = Range::closed(1e3, 1e13);  // Pa: soft gels .. past diamond
constexpr Range kPoissonRatio = Range::closed_open(0, 0.5);

// The selected normal law reads the elastic constants (contact_laws.h).
bool elastic(const Scene& scene) {
  return uses_elastic_constants(select_laws(scene.contact()).normal);
}

// Materials the particles or the walls use: only those need Hertz constants.
std::set<std::string> used_materials(const Scene& scene) {
  std::set<std::string> used;
  for (const ParticleSet& set : scene.particles()) used.insert(set.material());
  for (const Body& body : scene.body()) {
    for (const Cavity& cavity : body.cavity()) used.insert(cavity.wall_material());
  }
  return used;
}

// Required where Hertz contact uses the material; elsewhere a value given must still be one.
void check_elastic_constants(SceneCheck* c, const std::string& path, const Material& m,
                             bool needed) {
  const std::string why =
      needed ? "Hertz contact (contact.normal: HERTZ, the default) needs " : "give ";
  if (needed || m.youngs_modulus() != 0)
    c->problems.within(path + ".youngs_modulus", m.youngs_modulus(), kYoungsModulus,
                       why + "Young's modulus in Pa, e.g. youngs_modulus: 2.1e11" +
                           (needed ? ", or set contact.normal: LSD" : ""));
  if (needed || m.poisson_ratio() != 0)
    c->problems.within(path + ".poisson_ratio", m.poisson_ratio(), kPoissonRatio,
                       why + "Poisson's ratio, e.g. poisson_ratio: 0.3");
}

}  // namespace

std::string SceneCheck::known_materials() const {
  return material_order.empty() ? "no material is defined yet"
                                : "known materials: " + name_list(material_order);
}

void check_materials(SceneCheck* c) {
  std::map<std::string, std::string> seen;
  const std::set<std::string> used = used_materials(c->scene);
  for (int i = 0; i < c->scene.material_size(); ++i) {
    const Material& m = c->scene.material(i);
    const std::string path = indexed("material", i);
    if (m.name() == kRigidWall) {
      c->problems.add(
          path + ".name", quoted(m.name()),
          "the name `wall` is reserved for the rigid wall; choose another, e.g. name: \"steel\"");
    } else {
      c->check_unique_name(path + ".name", m.name(), "material", &seen, "steel");
    }
    if (!m.name().empty() && m.name() != kRigidWall && !c->known_material(m.name())) {
      c->material_names.insert(m.name());
      c->material_order.push_back(m.name());
    }
    c->problems.within(path + ".density", m.density(), kDensity,
                       "give the density in kg/m^3, e.g. density: 7800");
    check_elastic_constants(c, path, m, elastic(c->scene) && used.count(m.name()) > 0);
  }
}

}  // namespace pdsim
