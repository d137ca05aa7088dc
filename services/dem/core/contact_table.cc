#include "dem/core/contact_table.h"

#include <cstdio>

#include "dem/core/format.h"
#include <map>

#include "dem/core/law_setup.h"
#include "dem/scene/contact_laws.h"
#include "dem/scene/scene_io.h"

namespace pdsim {

ContactConfig contact_config(const ContactModel& model) {
  ProblemList problems;
  const LawSelection laws = select_laws(model, &problems);
  if (!problems.problems().empty()) throw SceneError(format_problem(problems.problems().front()));
  return {*laws.normal, *laws.tangential, *laws.rolling};
}

ContactTable::ContactTable(const Scene& scene)
    : config_(contact_config(scene.contact())), model_(scene.contact()) {
  young_scale_ = scene.contact().young_scale() > 0 ? scene.contact().young_scale() : 1.0;
  for (const Material& m : scene.material()) {
    names_.push_back(m.name());
    materials_.push_back(m);
  }
  names_.push_back(kRigidWall);
  materials_.emplace_back();
  laws_.assign(static_cast<size_t>(size() * size()), PairLaw<double>{});
  for (int i = 0; i < scene.interaction_size(); ++i) {
    const InteractionPair& p = scene.interaction(i);
    const int a = index(p.material_a()), b = index(p.material_b());
    if (a < 0 || b < 0) continue;
    try {
      fill_pair(p, a, b);
    } catch (const std::domain_error& e) {
      throw SceneError(strf("field `interaction[%d].restitution` = %g: %s", i, p.restitution(), e.what()));
    }
  }
}

int ContactTable::index(const std::string& name) const {
  for (int i = 0; i < size(); ++i)
    if (names_[i] == name) return i;
  return -1;
}

void ContactTable::set_relax_rate(double rate) {
  for (PairLaw<double>& l : laws_) l.relax_rate = rate;
}

namespace {

// 1/E* and 1/G* contributions of one side; a rigid wall contributes nothing.
double compliance(const Material& m, double scale) {
  const double nu = m.poisson_ratio();
  return (1 - nu * nu) / (scale * m.youngs_modulus());
}
double shear_compliance(const Material& m, double scale) {
  const double nu = m.poisson_ratio();
  const double g = scale * m.youngs_modulus() / (2 * (1 + nu));
  return (2 - nu) / g;
}

// Calibrations are slow-ish (a bisection of integrations): do each restitution once.
double calibrated(NormalLaw law, double e) {
  static std::map<std::pair<int, double>, double> cache;
  const auto key = std::make_pair(static_cast<int>(law), e);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  return cache[key] = damping_for_restitution(law, e);
}

}  // namespace

void ContactTable::fill_pair(const InteractionPair& pair, int a, int b) {
  PairLaw<double> law;
  double inv_e = 0, inv_g = 0;
  for (int side : {a, b}) {
    if (is_rigid(side)) continue;
    inv_e += compliance(materials_[side], young_scale_);
    inv_g += shear_compliance(materials_[side], young_scale_);
  }
  law.e_star = inv_e > 0 ? 1 / inv_e : 0;
  law.g_star = inv_g > 0 ? 1 / inv_g : 0;
  law.kn = model_.lsd_stiffness();
  law.kt_ratio = model_.tangential_stiffness_ratio() > 0 ? model_.tangential_stiffness_ratio()
                                                         : 2.0 / 7.0;
  law.coulomb_viscosity = model_.coulomb_viscosity();
  law.mu = pair.friction();
  law.mu_roll = pair.rolling_friction();
  law.damping = calibrated(config_.normal, pair.restitution());
  laws_[a * size() + b] = law;
  laws_[b * size() + a] = law;
  notes_.push_back(strf("%s-%s: restitution %.4g -> %s %.6g (closed form %.6g)",
                names_[a].c_str(), names_[b].c_str(), pair.restitution(),
                damping_symbol(config_.normal), law.damping,
                closed_form_damping(config_.normal, pair.restitution())));
}

}  // namespace pdsim
