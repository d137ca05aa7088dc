#include "dem/scene/contact_laws.h"

#include "dem/scene/scene_check.h"

namespace pdsim {

// What the scene's validation knows of each law: one specialisation per entry of the lists in
// physics/law_list.h. kParameters: the fields the law reads, for the registry's readers.
template <NormalLaw>
struct NormalRulesOf;
template <TangentialLaw>
struct TangentialRulesOf;
template <RollingLaw>
struct RollingRulesOf;

namespace {

constexpr Range kLsdStiffness = Range::closed(1e-3, 1e12);  // N/m
constexpr Range kYoungScale = Range::closed(1e-6, 1);       // or 0: 1

}  // namespace

template <>
struct NormalRulesOf<NormalLaw::kLsd> {
  static constexpr const char* kParameters =
      "contact.lsd_stiffness; with MINDLIN contact.tangential_stiffness_ratio";
  static constexpr bool kElasticConstants = false;
  static void check(SceneCheck* c, bool selected) {
    const ContactModel& m = c->scene.contact();
    if (selected || m.lsd_stiffness() != 0) {
      c->problems.within(
          "contact.lsd_stiffness", m.lsd_stiffness(), kLsdStiffness,
          "LSD contact needs the normal stiffness k_n in N/m, e.g. lsd_stiffness: 1e5");
    }
  }
};

template <>
struct NormalRulesOf<NormalLaw::kHertz> {
  static constexpr const char* kParameters =
      "material.youngs_modulus, material.poisson_ratio (materials used), contact.young_scale";
  static constexpr bool kElasticConstants = true;
  // The materials' constants are material_validate.cc's (kElasticConstants); the softening here.
  static void check(SceneCheck* c, bool) {
    const double scale = c->scene.contact().young_scale();
    if (scale != 0 && !(std::isfinite(scale) && kYoungScale.holds(scale))) {
      c->problems.add(
          "contact.young_scale", number_text(scale),
          "young_scale must be " + kYoungScale.text() +
              " (0 or unset means 1); give the softening factor, e.g. young_scale: 0.01");
    }
  }
};

template <>
struct TangentialRulesOf<TangentialLaw::kCoulomb> {
  static constexpr const char* kParameters = "interaction.friction, contact.coulomb_viscosity";
};
template <>
struct TangentialRulesOf<TangentialLaw::kMindlin> {
  static constexpr const char* kParameters =
      "interaction.friction; its spring from the normal law (LSD: "
      "contact.tangential_stiffness_ratio; HERTZ: the shear modulus of the materials)";
};

template <>
struct RollingRulesOf<RollingLaw::kNone> {
  static constexpr const char* kParameters = "none (interaction.rolling_friction must be 0)";
  static constexpr bool kRollingFriction = false;
};
template <>
struct RollingRulesOf<RollingLaw::kConstantTorque> {
  static constexpr const char* kParameters = "interaction.rolling_friction";
  static constexpr bool kRollingFriction = true;
};

namespace {

// The scene's enumerators are the list's: a law registered under another number or name than
// scene.proto gives it fails to build here.
#define PDSIM_CHECK_NORMAL(e, value, NAME)                               \
  static_assert(static_cast<int>(NormalLaw::e) == NAME && value == NAME, \
                #NAME " differs from scene.proto");
#define PDSIM_CHECK_TANGENTIAL(e, value, NAME)                               \
  static_assert(static_cast<int>(TangentialLaw::e) == NAME && value == NAME, \
                #NAME " differs from scene.proto");
#define PDSIM_CHECK_ROLLING(e, value, NAME)                               \
  static_assert(static_cast<int>(RollingLaw::e) == NAME && value == NAME, \
                #NAME " differs from scene.proto");
PDSIM_NORMAL_LAWS(PDSIM_CHECK_NORMAL)
PDSIM_TANGENTIAL_LAWS(PDSIM_CHECK_TANGENTIAL)
PDSIM_ROLLING_LAWS(PDSIM_CHECK_ROLLING)

#define PDSIM_NORMAL_ENTRY(e, value, NAME) {value, #NAME, NormalRulesOf<NormalLaw::e>::kParameters},
#define PDSIM_TANGENTIAL_ENTRY(e, value, NAME) \
  {value, #NAME, TangentialRulesOf<TangentialLaw::e>::kParameters},
#define PDSIM_ROLLING_ENTRY(e, value, NAME) \
  {value, #NAME, RollingRulesOf<RollingLaw::e>::kParameters},

// The registered law of `value`, unset: `unset_means`.
template <class Law>
std::optional<Law> registered(int value, int unset, Law unset_means,
                              const std::vector<LawEntry>& laws) {
  if (value == unset) return unset_means;
  for (const LawEntry& l : laws)
    if (l.value == value) return static_cast<Law>(value);
  return std::nullopt;
}

template <class Law>
std::optional<Law> select(const std::string& kind, int value, int unset, Law unset_means,
                          const std::vector<LawEntry>& laws, ProblemList* problems) {
  const std::optional<Law> law = registered(value, unset, unset_means, laws);
  if (!law) {
    problems->add("contact." + kind, std::to_string(value),
                  "unknown " + kind + " model; use " + law_names(laws));
  }
  return law;
}

}  // namespace

const std::vector<LawEntry>& normal_law_entries() {
  static const std::vector<LawEntry> laws{PDSIM_NORMAL_LAWS(PDSIM_NORMAL_ENTRY)};
  return laws;
}
const std::vector<LawEntry>& tangential_law_entries() {
  static const std::vector<LawEntry> laws{PDSIM_TANGENTIAL_LAWS(PDSIM_TANGENTIAL_ENTRY)};
  return laws;
}
const std::vector<LawEntry>& rolling_law_entries() {
  static const std::vector<LawEntry> laws{PDSIM_ROLLING_LAWS(PDSIM_ROLLING_ENTRY)};
  return laws;
}

std::string law_names(const std::vector<LawEntry>& laws) {
  std::string names;
  for (size_t i = 0; i < laws.size(); ++i) {
    if (i > 0) names += i + 1 == laws.size() ? " or " : ", ";
    names += laws[i].name;
  }
  return names;
}

LawSelection select_laws(const ContactModel& contact, ProblemList* problems) {
  const ContactConfig defaults;
  LawSelection s;
  s.normal = select("normal", contact.normal(), NORMAL_UNSET, defaults.normal, normal_law_entries(),
                    problems);
  s.tangential = select("tangential", contact.tangential(), TANGENTIAL_UNSET, defaults.tangential,
                        tangential_law_entries(), problems);
  // ROLLING_NONE (0) is a law of its own: no unset value.
  s.rolling =
      select("rolling", contact.rolling(), -1, defaults.rolling, rolling_law_entries(), problems);
  return s;
}

LawSelection select_laws(const ContactModel& contact) {
  ProblemList reported_by_contact_validate;
  return select_laws(contact, &reported_by_contact_validate);
}

void check_normal_law_fields(SceneCheck* c, std::optional<NormalLaw> selected) {
#define PDSIM_NORMAL_CHECK(e, value, NAME) \
  NormalRulesOf<NormalLaw::e>::check(c, selected == NormalLaw::e);
  PDSIM_NORMAL_LAWS(PDSIM_NORMAL_CHECK)
#undef PDSIM_NORMAL_CHECK
}

bool uses_elastic_constants(std::optional<NormalLaw> selected) {
  return selected && on_normal_law(*selected, [](auto k) {
           return NormalRulesOf<decltype(k)::value>::kElasticConstants;
         });
}

bool reads_rolling_friction(std::optional<RollingLaw> selected) {
  return selected && on_rolling_law(*selected, [](auto k) {
           return RollingRulesOf<decltype(k)::value>::kRollingFriction;
         });
}

}  // namespace pdsim
