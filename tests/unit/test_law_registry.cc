// The contact-law registry (services/dem/physics/law_list.h): every law in the list has its
// scene name, its fields, its set-up, a CPU dispatch to its own force functions and a CUDA
// kernel instance; every law of scene.proto is registered; an unregistered value is refused
// with the field, the value and the names to give. A law registered without its force
// functions (NormalLawOps), set-up (NormalSetupOf) or rules (NormalRulesOf) does not build.
// Exact comparisons: the dispatch must reach the very function, so results agree bit for bit.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <tuple>

#include "dem/core/contact_table.h"
#include "dem/core/law_setup.h"
#include "dem/cuda/contact_laws.cuh"
#include "dem/physics/contact.h"
#include "dem/scene/contact_laws.h"
#include "dem/scene/scene_io.h"
#include "dem/scene/scene_validate.h"
#include "minimal_scene.h"

namespace pdsim {
namespace {

void expect_entries_match_scene(const std::vector<LawEntry>& entries, int listed,
                                const google::protobuf::EnumDescriptor* scene_enum,
                                const std::string& unset) {
  ASSERT_EQ(static_cast<int>(entries.size()), listed);
  std::set<std::string> names;
  for (const LawEntry& e : entries) {
    const google::protobuf::EnumValueDescriptor* v = scene_enum->FindValueByNumber(e.value);
    ASSERT_NE(v, nullptr) << e.name << " has no enumerator in scene.proto";
    EXPECT_EQ(v->name(), e.name);
    EXPECT_STRNE(e.parameters, "") << e.name;
    EXPECT_TRUE(names.insert(e.name).second) << e.name << " is registered twice";
  }
  // The other way round: a law added to scene.proto but not to the list would be refused.
  for (int i = 0; i < scene_enum->value_count(); ++i) {
    const std::string name = scene_enum->value(i)->name();
    if (name == unset) continue;
    EXPECT_EQ(names.count(name), 1u) << name << " is not registered";
  }
}

TEST(LawRegistry, EveryLawHasItsSceneNameAndFields) {
  expect_entries_match_scene(normal_law_entries(), 0 PDSIM_NORMAL_LAWS(PDSIM_LAW_COUNT),
                             NormalModel_descriptor(), "NORMAL_UNSET");
  expect_entries_match_scene(tangential_law_entries(), 0 PDSIM_TANGENTIAL_LAWS(PDSIM_LAW_COUNT),
                             TangentialModel_descriptor(), "TANGENTIAL_UNSET");
  expect_entries_match_scene(rolling_law_entries(), 0 PDSIM_ROLLING_LAWS(PDSIM_LAW_COUNT),
                             RollingModel_descriptor(), "");
}

// The CPU dispatch hands each normal law to its own functions.
TEST(LawRegistry, CpuDispatchReachesEachNormalLaw) {
  PairLaw<double> law;
  law.kn = 1e5;
  law.e_star = 1e9;
  law.g_star = 4e8;
  law.damping = 0.3;
  law.kt_ratio = 2.0 / 7.0;
  const double delta = 1e-6, rate = 0.1, m = 1e-3, r = 1e-3, dt = 1e-5;
#define PDSIM_EXPECT_DISPATCH(e, value, NAME)                                      \
  {                                                                                \
    using Ops = NormalLawOps<NormalLaw::e>;                                        \
    EXPECT_EQ(normal_force(NormalLaw::e, law, delta, rate, m, r).force,            \
              Ops::force(law, delta, rate, m, r).force)                            \
        << #NAME;                                                                  \
    EXPECT_EQ(normal_damping_coefficient(NormalLaw::e, law, delta, m, r),          \
              Ops::damping_coefficient(law, delta, m, r))                          \
        << #NAME;                                                                  \
    EXPECT_EQ(onset_mean_damping(NormalLaw::e, law, delta / rate, rate, m, r, dt), \
              Ops::onset_damping(law, delta / rate + 0.5 * dt, rate, m, r, dt))    \
        << #NAME;                                                                  \
    double kt = 0, ct = 0, want_kt = 0, want_ct = 0;                               \
    tangential_coefficients(NormalLaw::e, law, delta, m, r, &kt, &ct);             \
    Ops::tangential_spring(law, delta, m, r, &want_kt, &want_ct);                  \
    EXPECT_EQ(kt, want_kt) << #NAME;                                               \
    EXPECT_EQ(ct, want_ct) << #NAME;                                               \
    EXPECT_GT(Ops::force(law, delta, rate, m, r).force, 0) << #NAME;               \
    EXPECT_STRNE(damping_symbol(NormalLaw::e), "") << #NAME;                       \
    EXPECT_GT(damping_for_restitution(NormalLaw::e, 0.8), 0) << #NAME;             \
    EXPECT_GT(contact_duration(NormalLaw::e, law, r, m, 1.0), 0) << #NAME;         \
  }
  PDSIM_NORMAL_LAWS(PDSIM_EXPECT_DISPATCH)
#undef PDSIM_EXPECT_DISPATCH
}

TEST(LawRegistry, EachTangentialLawSaysWhetherItKeepsASpring) {
  EXPECT_FALSE(keeps_history(TangentialLaw::kCoulomb));
  EXPECT_TRUE(keeps_history(TangentialLaw::kMindlin));
}

// The CUDA dispatch (cuda/contact_laws.cuh, host side): every combination of registered laws
// launches its own kernel instance, compiled for exactly those laws.
TEST(LawRegistry, CudaDispatchHasAKernelForEverySetOfLaws) {
  std::set<std::tuple<int, int, int>> launched;
  int sets = 0;
#define PDSIM_EACH_ROLLING(er, vr, NR)                                                           \
  {                                                                                              \
    const ContactConfig c{normal, tangential, RollingLaw::er};                                   \
    cuda::with_laws(c, false, [&](auto laws) {                                                   \
      const ContactConfig compiled = decltype(laws)::config(ContactConfig{});                    \
      EXPECT_EQ(compiled.normal, c.normal);                                                      \
      EXPECT_EQ(compiled.tangential, c.tangential);                                              \
      EXPECT_EQ(compiled.rolling, c.rolling);                                                    \
      launched.insert({static_cast<int>(compiled.normal), static_cast<int>(compiled.tangential), \
                       static_cast<int>(compiled.rolling)});                                     \
    });                                                                                          \
    ++sets;                                                                                      \
  }
#define PDSIM_EACH_TANGENTIAL(et, vt, NT)               \
  {                                                     \
    const TangentialLaw tangential = TangentialLaw::et; \
    PDSIM_ROLLING_LAWS(PDSIM_EACH_ROLLING)              \
  }
#define PDSIM_EACH_NORMAL(en, vn, NN)            \
  {                                              \
    const NormalLaw normal = NormalLaw::en;      \
    PDSIM_TANGENTIAL_LAWS(PDSIM_EACH_TANGENTIAL) \
  }
  PDSIM_NORMAL_LAWS(PDSIM_EACH_NORMAL)
#undef PDSIM_EACH_NORMAL
#undef PDSIM_EACH_TANGENTIAL
#undef PDSIM_EACH_ROLLING
  EXPECT_EQ(sets, (0 PDSIM_NORMAL_LAWS(PDSIM_LAW_COUNT)) *
                      (0 PDSIM_TANGENTIAL_LAWS(PDSIM_LAW_COUNT)) *
                      (0 PDSIM_ROLLING_LAWS(PDSIM_LAW_COUNT)));
  EXPECT_EQ(static_cast<int>(launched.size()), sets);
  // The generic kernel reads the laws at run time.
  bool generic = false;
  cuda::with_laws(ContactConfig{}, true,
                  [&](auto laws) { generic = std::is_same_v<decltype(laws), cuda::SceneLaws>; });
  EXPECT_TRUE(generic);
}

class UnknownLaw : public ::testing::Test {
 protected:
  // The one problem validation finds, and the set-up's refusal of the same scene.
  void expect_refused(const std::string& message) {
    const std::vector<SceneProblem> problems = validate_scene(scene);
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_EQ(format_problem(problems.front()), message);
    try {
      contact_config(scene.contact());
      ADD_FAILURE() << "contact_config took an unregistered law";
    } catch (const SceneError& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  }
  Scene scene = parse_scene_text(kMinimalScene, "minimal");
};

TEST_F(UnknownLaw, NormalIsRefusedWithTheNamesToGive) {
  scene.mutable_contact()->set_normal(static_cast<NormalModel>(7));
  expect_refused("field `contact.normal` = 7: unknown normal model; use LSD or HERTZ");
}

TEST_F(UnknownLaw, TangentialIsRefusedWithTheNamesToGive) {
  scene.mutable_contact()->set_tangential(static_cast<TangentialModel>(9));
  expect_refused(
      "field `contact.tangential` = 9: unknown tangential model; use COULOMB or MINDLIN");
}

TEST_F(UnknownLaw, RollingIsRefusedWithTheNamesToGive) {
  scene.mutable_contact()->set_rolling(static_cast<RollingModel>(5));
  expect_refused(
      "field `contact.rolling` = 5: unknown rolling model; use ROLLING_NONE or CONSTANT_TORQUE");
}

// An unset field is its documented default, not an unknown law.
TEST(LawRegistry, UnsetFieldsAreTheDefaults) {
  const ContactConfig c = contact_config(ContactModel{});
  EXPECT_EQ(c.normal, NormalLaw::kHertz);
  EXPECT_EQ(c.tangential, TangentialLaw::kCoulomb);
  EXPECT_EQ(c.rolling, RollingLaw::kNone);
}

}  // namespace
}  // namespace pdsim
