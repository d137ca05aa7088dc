// Scene section `interaction`: the coefficients of each pair of materials, given once, and
// given for every pair of materials whose surfaces the particle sets bring together.
#include "dem/scene/contact_laws.h"
#include "dem/scene/scene_check.h"

namespace pdsim {
namespace {

constexpr Range kRollingFriction = Range::closed(0, 1);

std::string pair_text(const std::string& a, const std::string& b) { return a + "/" + b; }

MaterialPair pair_key(const std::string& a, const std::string& b) {
  return a < b ? std::make_pair(a, b) : std::make_pair(b, a);
}

bool check_pair_material(SceneCheck* c, const std::string& field, const std::string& name) {
  if (name == kRigidWall || c->known_material(name)) return true;
  c->problems.add(field, quoted(name),
                  "no material is named `" + name + "`; use one of the " + c->known_materials() +
                      ", or \"wall\" for the rigid wall");
  return false;
}

void register_pair(SceneCheck* c, const std::string& path, const InteractionPair& p) {
  const auto inserted = c->pairs.emplace(pair_key(p.material_a(), p.material_b()), path);
  if (inserted.second) return;
  c->problems.add(
      path,
      "{ material_a: " + quoted(p.material_a()) + " material_b: " + quoted(p.material_b()) + " }",
      "the pair " + pair_text(p.material_a(), p.material_b()) + " is already given by " +
          inserted.first->second + " (the order of a pair does not matter); keep one entry");
}

void check_coefficients(SceneCheck* c, const std::string& path, const InteractionPair& p) {
  const std::optional<RollingLaw> rolling = select_laws(c->scene.contact()).rolling;
  c->problems.within(path + ".restitution", p.restitution(), kRestitutionRange,
                     "give the normal coefficient of restitution, e.g. restitution: 0.8 (0.001: a "
                     "plastic impact)");
  c->problems.within(path + ".friction", p.friction(), kFrictionRange,
                     "give the Coulomb friction coefficient, e.g. friction: 0.3 (0: frictionless)");
  if (c->problems.within(
          path + ".rolling_friction", p.rolling_friction(), kRollingFriction,
          "give the rolling resistance coefficient, e.g. rolling_friction: 0.01 (0: none)") &&
      p.rolling_friction() > 0 && rolling.has_value() && !reads_rolling_friction(rolling)) {
    c->problems.add(path + ".rolling_friction", number_text(p.rolling_friction()),
                    "rolling_friction is given but contact.rolling is ROLLING_NONE, so it would "
                    "be ignored; "
                    "set contact.rolling: CONSTANT_TORQUE, or remove rolling_friction");
  }
}

// Grains of one set meet each other unless the set holds a single particle.
bool may_hold_several(const ParticleSet& set) {
  if (set.explicit__size() > 0) return set.explicit__size() > 1;
  return set.amount_case() != ParticleSet::kCount || set.count() > 1;
}

void need_pair(SceneCheck* c, const std::string& a, const std::string& b, const std::string& why) {
  const auto key = pair_key(a, b);
  if (c->pairs.count(key) > 0 || !c->missing_pairs.insert(key).second) return;
  const std::string rolling = reads_rolling_friction(select_laws(c->scene.contact()).rolling) ? " rolling_friction: 0.01" : "";
  c->problems.add(
      "interaction", "(no " + pair_text(a, b) + " entry)",
      why + ", but no interaction entry gives their coefficients; add interaction { material_a: " +
          quoted(a) + " material_b: " + quoted(b) + " restitution: 0.8 friction: 0.3" + rolling +
          " } with your values");
}

// The walls of its cavity and, where it holds several grains, the set itself.
void need_own_pairs(SceneCheck* c, int i, const CavityEntry& cavity, const std::string& who) {
  const ParticleSet& set = c->scene.particles(i);
  const std::string& wall_material = cavity.cavity->wall_material();
  if (wall_material.empty()) {
    need_pair(c, set.material(), kRigidWall,
              who + " touch the rigid walls of cavity `" + cavity.cavity->name() + "`");
  } else if (c->known_material(wall_material)) {
    need_pair(
        c, set.material(), wall_material,
        who + " touch the `" + wall_material + "` walls of cavity `" + cavity.cavity->name() + "`");
  }
  if (may_hold_several(set))
    need_pair(c, set.material(), set.material(), who + " touch each other");
}

}  // namespace

void check_interactions(SceneCheck* c) {
  for (int i = 0; i < c->scene.interaction_size(); ++i) {
    const InteractionPair& p = c->scene.interaction(i);
    const std::string path = indexed("interaction", i);
    const bool a = check_pair_material(c, path + ".material_a", p.material_a());
    const bool b = check_pair_material(c, path + ".material_b", p.material_b());
    check_coefficients(c, path, p);
    if (a && b) register_pair(c, path, p);
  }
}

void check_required_pairs(SceneCheck* c) {
  for (std::size_t s = 0; s < c->placed_sets.size(); ++s) {
    const int i = c->placed_sets[s].first;
    const CavityEntry& cavity = *c->placed_sets[s].second;
    const ParticleSet& set = c->scene.particles(i);
    const std::string who =
        "particles of `" + set.material() + "` (" + indexed("particles", i) + ")";
    need_own_pairs(c, i, cavity, who);
    for (std::size_t t = s + 1; t < c->placed_sets.size(); ++t) {
      if (c->placed_sets[t].second != &cavity) continue;
      const int k = c->placed_sets[t].first;
      need_pair(c, set.material(), c->scene.particles(k).material(),
                who + " share cavity `" + cavity.cavity->name() + "` with " +
                    indexed("particles", k) + " (`" + c->scene.particles(k).material() + "`)");
    }
  }
}

}  // namespace pdsim
