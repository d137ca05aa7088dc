#include "dem/scene/scene_validate.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <set>
#include <utility>

#include "dem/scene/cavity_geometry.h"
#include "dem/scene/poured_validate.h"

namespace pdsim {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Random insertion without overlap jams well below close packing (~0.64); half the volume is
// what a packing generator can still reach in reasonable time.
constexpr double kMaxRandomFraction = 0.45;  // the packer's lattice (spacing 2.1 radii) holds at most ~0.45
constexpr const char* kRigidWall = "wall";
// Overlaps grow with the square of the particle count; a long list would bury the first ones.
constexpr int kMaxOverlapsReported = 10;

// ---- Values written back as the user wrote them ------------------------------------------

std::string number(double v) { return number_text(v); }

// Two significant digits, for fractions and volumes computed from the scene.
std::string rounded(double v) { return rounded_text(v); }

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

std::string name_list(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& name : names) list += (list.empty() ? "`" : ", `") + name + "`";
  return list;
}

std::string indexed(const std::string& field, int i) {
  return field + "[" + std::to_string(i) + "]";
}

// The name a rule message uses for a field: the part after the last index
// ("particles[0].radius" -> "radius", "contact.lsd_stiffness" stays whole).
std::string leaf(const std::string& field) {
  const std::size_t bracket = field.rfind("].");
  return bracket == std::string::npos ? field : field.substr(bracket + 2);
}

bool finite(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

bool is_zero(const Vec3& v) { return v.x() == 0 && v.y() == 0 && v.z() == 0; }

Vec3 unit(const Vec3& v) {
  const double n = std::sqrt(v.x() * v.x() + v.y() * v.y() + v.z() * v.z());
  Vec3 u;
  u.set_x(v.x() / n);
  u.set_y(v.y() / n);
  u.set_z(v.z() / n);
  return u;
}

double distance(const Vec3& a, const Vec3& b) {
  return std::hypot(a.x() - b.x(), a.y() - b.y(), a.z() - b.z());
}

double sphere_volume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

// ---- Allowed ranges ------------------------------------------------------------------------

// What a real particle damper needs, a few decades around typical values: beyond these a
// number is a typing slip or an overflow, and some would hang the set-up (a packing lattice of
// 10^12 sites, a calibration that cannot reach its restitution) or run zero or 10^300 steps.
constexpr double kMaxGravity = 1e6;                              // m/s^2 per component (10^5 g)
constexpr Range kDensity = Range::closed(1, 1e5);                // kg/m^3: aerogel .. past osmium
constexpr Range kYoungsModulus = Range::closed(1e3, 1e13);       // Pa: soft gels .. past diamond
constexpr Range kPoissonRatio = Range::closed_open(0, 0.5);
constexpr Range kRollingFriction = Range::closed(0, 1);
constexpr Range kLsdStiffness = Range::closed(1e-3, 1e12);       // N/m
constexpr Range kYoungScale = Range::closed(1e-6, 1);            // or 0: 1
constexpr Range kStiffnessRatio = Range::closed(0, 10);          // k_t / k_n
constexpr Range kViscosity = Range::closed(0, 1e6);              // N s/m
constexpr Range kTranslationAmplitude = Range::closed(0, 10);    // m
constexpr Range kRotationAmplitude = Range::closed(0, 2 * kPi);  // rad
constexpr Range kSpinRate = Range::closed(-1e5, 1e5);            // rad/s
constexpr double kMaxPosition = 100;                             // m per component, body frame
constexpr Range kCavitySize = Range::closed(1e-5, 10);           // m: radius, length, half size
constexpr double kMaxParticleSpeed = 1e4;                        // m/s per component
constexpr double kMaxParticleSpin = 1e7;                         // rad/s per component
constexpr Range kSettleTime = Range::closed(0, 100);             // s
constexpr Range kAbsoluteStep = Range::closed(1e-12, 1);         // s
constexpr Range kStepFraction = Range::closed(1e-4, 1);          // of the shortest contact
constexpr Range kCharacteristicSpeed = Range::closed(0, 1e4);    // m/s
constexpr Range kMinStepsPerContact = Range::closed(0, 1e6);
constexpr Range kOverlapFraction = Range::closed_open(0, 1);
constexpr Range kMaxSpeed = Range::closed(0, 1e6);               // m/s
constexpr Range kOutputInterval = Range::closed(0, 1e4);         // s

// ---- The validator -------------------------------------------------------------------------

std::string pair_text(const std::string& a, const std::string& b) { return a + "/" + b; }

std::pair<std::string, std::string> pair_key(const std::string& a, const std::string& b) {
  return a < b ? std::make_pair(a, b) : std::make_pair(b, a);
}

struct CavityEntry {
  const Cavity* cavity = nullptr;
  int order = 0;       // among the scene's named cavities, for deterministic reports
  bool valid = false;  // its shape passed the checks, so geometry on it means something
};

// An explicit particle with its effective radius, for the overlap sweep.
struct Placed {
  int set = 0;
  int index = 0;
  Vec3 position;
  double radius = 0;
  std::string path() const { return indexed(indexed("particles", set) + ".explicit", index); }
};

class SceneValidator {
 public:
  explicit SceneValidator(const Scene& scene) : scene_(scene) {}

  std::vector<SceneProblem> run() {
    check_sections();
    index_materials();
    check_contact();
    check_interactions();
    check_bodies();
    check_particle_sets();
    check_overlaps();
    check_required_pairs();
    check_time_step();
    check_guards_and_outputs();
    return std::move(problems_);
  }

 private:
  // -- Recording problems

  void add(const std::string& field, const std::string& value, const std::string& message) {
    problems_.push_back({field, value, message});
  }

  bool check(const std::string& field, double v, const Range& range, const std::string& fix) {
    if (std::isfinite(v) && range.holds(v)) return true;
    const std::string rule = std::isfinite(v) ? " must be " : " must be a finite number ";
    add(field, number(v), leaf(field) + rule + range.text() + "; " + fix);
    return false;
  }

  bool check_finite(const std::string& field, double v, const std::string& fix) {
    if (std::isfinite(v)) return true;
    add(field, number(v), leaf(field) + " must be a finite number; " + fix);
    return false;
  }

  bool check_finite(const std::string& field, const Vec3& v, const std::string& fix) {
    if (finite(v)) return true;
    add(field, vector_text(v), leaf(field) + " must have finite components; " + fix);
    return false;
  }

  bool check_direction(const std::string& field, const Vec3& v, const std::string& fix) {
    const std::string problem = direction_problem(v);
    if (problem.empty()) return true;
    add(field, vector_text(v), leaf(field) + problem + "; " + fix);
    return false;
  }

  // Finite components, each within +-bound (a position in the body frame, a velocity).
  bool check_components(const std::string& field, const Vec3& v, double bound,
                        const std::string& fix) {
    if (!check_finite(field, v, fix)) return false;
    if (std::fabs(v.x()) <= bound && std::fabs(v.y()) <= bound && std::fabs(v.z()) <= bound)
      return true;
    add(field, vector_text(v),
        leaf(field) + " must have components in [-" + number(bound) + ", " + number(bound) +
            "]; " + fix);
    return false;
  }

  // A name that must be unique among `seen` (name -> path of its first owner).
  void check_unique_name(const std::string& field, const std::string& name,
                         const std::string& owner, std::map<std::string, std::string>* seen,
                         const std::string& example) {
    if (name.empty()) {
      add(field, quoted(name),
          "a " + owner + " needs a name; give one, e.g. name: " + quoted(example));
      return;
    }
    const auto inserted = seen->emplace(name, field.substr(0, field.rfind('.')));
    if (!inserted.second) {
      add(field, quoted(name),
          "`" + name + "` is already the name of " + inserted.first->second + "; give each " +
              owner + " its own name");
    }
  }

  // -- Scene-level sections

  void check_sections() {
    if (scene_.material_size() == 0) {
      add("material", "(none)",
          "a scene needs at least one material; add material { name: \"steel\" density: 7800 "
          "youngs_modulus: 2.1e11 poisson_ratio: 0.3 }");
    }
    if (scene_.body_size() == 0) {
      add("body", "(none)",
          "a scene needs at least one body; add body { name: \"damper\" motion { at_rest: true } "
          "cavity { name: \"hole\" cylinder { axis { z: 1 } radius: 0.01 length: 0.02 } } }");
    }
    if (scene_.particles_size() == 0) {
      add("particles", "(none)",
          "a scene needs at least one particle set; add particles { cavity: \"hole\" material: "
          "\"steel\" radius: 0.0015 count: 100 }");
    }
    check("duration", scene_.duration(), kDurationRange,
          "give the simulated time in s, e.g. duration: 1");
    check_components("gravity", scene_.gravity(), kMaxGravity,
                     "give the gravity in m/s^2, e.g. gravity { z: -9.81 }");
    if (!Precision_IsValid(scene_.precision())) {
      add("precision", std::to_string(scene_.precision()),
          "unknown precision; use DOUBLE or FLOAT");
    }
  }

  // -- Materials

  bool hertz() const {
    return scene_.contact().normal() == HERTZ || scene_.contact().normal() == NORMAL_UNSET;
  }

  // Materials the particles or the walls use: only those need Hertz constants.
  std::set<std::string> used_materials() const {
    std::set<std::string> used;
    for (const ParticleSet& set : scene_.particles()) used.insert(set.material());
    for (const Body& body : scene_.body()) {
      for (const Cavity& cavity : body.cavity()) used.insert(cavity.wall_material());
    }
    return used;
  }

  void index_materials() {
    std::map<std::string, std::string> seen;
    const std::set<std::string> used = used_materials();
    for (int i = 0; i < scene_.material_size(); ++i) {
      const Material& m = scene_.material(i);
      const std::string path = indexed("material", i);
      if (m.name() == kRigidWall) {
        add(path + ".name", quoted(m.name()),
            "the name `wall` is reserved for the rigid wall; choose another, e.g. name: \"steel\"");
      } else {
        check_unique_name(path + ".name", m.name(), "material", &seen, "steel");
      }
      if (!m.name().empty() && m.name() != kRigidWall && material_names_.count(m.name()) == 0) {
        material_names_.insert(m.name());
        material_order_.push_back(m.name());
      }
      check(path + ".density", m.density(), kDensity,
            "give the density in kg/m^3, e.g. density: 7800");
      check_elastic_constants(path, m, hertz() && used.count(m.name()) > 0);
    }
  }

  // Required where Hertz contact uses the material; elsewhere a value given must still be one.
  void check_elastic_constants(const std::string& path, const Material& m, bool needed) {
    const std::string why =
        needed ? "Hertz contact (contact.normal: HERTZ, the default) needs " : "give ";
    if (needed || m.youngs_modulus() != 0)
      check(path + ".youngs_modulus", m.youngs_modulus(), kYoungsModulus,
            why + "Young's modulus in Pa, e.g. youngs_modulus: 2.1e11" +
                (needed ? ", or set contact.normal: LSD" : ""));
    if (needed || m.poisson_ratio() != 0)
      check(path + ".poisson_ratio", m.poisson_ratio(), kPoissonRatio,
            why + "Poisson's ratio, e.g. poisson_ratio: 0.3");
  }

  bool known_material(const std::string& name) const { return material_names_.count(name) > 0; }

  std::string known_materials() const {
    return material_order_.empty() ? "no material is defined yet"
                                   : "known materials: " + name_list(material_order_);
  }

  // -- Contact model

  void check_contact() {
    const ContactModel& c = scene_.contact();
    if (!NormalModel_IsValid(c.normal())) {
      add("contact.normal", std::to_string(c.normal()), "unknown normal model; use LSD or HERTZ");
    }
    if (!TangentialModel_IsValid(c.tangential())) {
      add("contact.tangential", std::to_string(c.tangential()),
          "unknown tangential model; use COULOMB or MINDLIN");
    }
    if (!RollingModel_IsValid(c.rolling())) {
      add("contact.rolling", std::to_string(c.rolling()),
          "unknown rolling model; use ROLLING_NONE or CONSTANT_TORQUE");
    }
    if (c.normal() == LSD || c.lsd_stiffness() != 0) {
      check("contact.lsd_stiffness", c.lsd_stiffness(), kLsdStiffness,
            "LSD contact needs the normal stiffness k_n in N/m, e.g. lsd_stiffness: 1e5");
    }
    if (c.young_scale() != 0 && !(std::isfinite(c.young_scale()) && kYoungScale.holds(c.young_scale()))) {
      add("contact.young_scale", number(c.young_scale()),
          "young_scale must be " + kYoungScale.text() +
              " (0 or unset means 1); give the softening factor, e.g. young_scale: 0.01");
    }
    check("contact.tangential_stiffness_ratio", c.tangential_stiffness_ratio(), kStiffnessRatio,
          "give k_t/k_n, e.g. tangential_stiffness_ratio: 0.2857, or 0 for the default 2/7");
    check("contact.coulomb_viscosity", c.coulomb_viscosity(), kViscosity,
          "give gamma_t in N s/m, or 0 for the default (relaxation in t_c/10)");
  }

  // -- Interaction pairs

  bool check_pair_material(const std::string& field, const std::string& name) {
    if (name == kRigidWall || known_material(name)) return true;
    add(field, quoted(name),
        "no material is named `" + name + "`; use one of the " + known_materials() +
            ", or \"wall\" for the rigid wall");
    return false;
  }

  void check_interactions() {
    const bool rolling = scene_.contact().rolling() != ROLLING_NONE;
    for (int i = 0; i < scene_.interaction_size(); ++i) {
      const InteractionPair& p = scene_.interaction(i);
      const std::string path = indexed("interaction", i);
      const bool a = check_pair_material(path + ".material_a", p.material_a());
      const bool b = check_pair_material(path + ".material_b", p.material_b());
      check(path + ".restitution", p.restitution(), kRestitutionRange,
            "give the normal coefficient of restitution, e.g. restitution: 0.8 (0.001: a "
            "plastic impact)");
      check(path + ".friction", p.friction(), kFrictionRange,
            "give the Coulomb friction coefficient, e.g. friction: 0.3 (0: frictionless)");
      if (check(path + ".rolling_friction", p.rolling_friction(), kRollingFriction,
                "give the rolling resistance coefficient, e.g. rolling_friction: 0.01 (0: none)") &&
          p.rolling_friction() > 0 && !rolling) {
        add(path + ".rolling_friction", number(p.rolling_friction()),
            "rolling_friction is given but contact.rolling is ROLLING_NONE, so it would be "
            "ignored; "
            "set contact.rolling: CONSTANT_TORQUE, or remove rolling_friction");
      }
      if (a && b) register_pair(path, p);
    }
  }

  void register_pair(const std::string& path, const InteractionPair& p) {
    const auto inserted = pairs_.emplace(pair_key(p.material_a(), p.material_b()), path);
    if (inserted.second) return;
    add(path,
        "{ material_a: " + quoted(p.material_a()) + " material_b: " + quoted(p.material_b()) + " }",
        "the pair " + pair_text(p.material_a(), p.material_b()) + " is already given by " +
            inserted.first->second + " (the order of a pair does not matter); keep one entry");
  }

  // -- Bodies, motion, cavities

  void check_bodies() {
    std::map<std::string, std::string> body_names;
    std::map<std::string, std::string> cavity_names;
    for (int b = 0; b < scene_.body_size(); ++b) {
      const Body& body = scene_.body(b);
      const std::string path = indexed("body", b);
      check_unique_name(path + ".name", body.name(), "body", &body_names, "damper");
      check_motion(path, body);
      for (int c = 0; c < body.cavity_size(); ++c) {
        const std::string cavity_path = indexed(path + ".cavity", c);
        check_unique_name(cavity_path + ".name", body.cavity(c).name(), "cavity", &cavity_names,
                          "hole");
        check_cavity(cavity_path, body.cavity(c));
      }
    }
  }

  void check_motion(const std::string& body_path, const Body& body) {
    const std::string path = body_path + ".motion";
    const Motion& m = body.motion();
    const bool has_terms = m.translation_size() + m.spin_size() + m.rotation_size() > 0;
    if (!has_terms && !m.at_rest()) {
      add(path, body.has_motion() ? "{ }" : "(unset)",
          "body `" + body.name() +
              "` has no motion; add motion { at_rest: true } for a body at "
              "rest, or a term such as motion { translation { axis { z: 1 } amplitude: 0.001 "
              "frequency: 30 } }");
    }
    if (has_terms && m.at_rest()) {
      add(path + ".at_rest", "true",
          "at_rest: true contradicts the motion terms listed; remove at_rest or the terms");
    }
    for (int k = 0; k < m.translation_size(); ++k)
      check_translation(indexed(path + ".translation", k), m.translation(k));
    for (int k = 0; k < m.spin_size(); ++k) check_spin(indexed(path + ".spin", k), m.spin(k));
    for (int k = 0; k < m.rotation_size(); ++k)
      check_rotation(indexed(path + ".rotation", k), m.rotation(k));
    check_rotation_axes(path, m);
  }

  void check_translation(const std::string& path, const SineTranslation& t) {
    check_direction(path + ".axis", t.axis(),
                    "give the direction of the motion, e.g. axis { z: 1 }");
    check_sine(path, t.amplitude(), t.frequency(), t.phase(), kTranslationAmplitude,
               "m, e.g. amplitude: 0.001");
  }

  void check_spin(const std::string& path, const ConstantRotation& s) {
    check_direction(path + ".axis", s.axis(),
                    "give the spin axis through the body origin, e.g. axis { z: 1 }");
    check(path + ".rate", s.rate(), kSpinRate, "give the spin rate in rad/s, e.g. rate: 100");
  }

  void check_rotation(const std::string& path, const SineRotation& r) {
    check_direction(path + ".axis", r.axis(),
                    "give the rotation axis through the body origin, e.g. axis { z: 1 }");
    check_sine(path, r.amplitude(), r.frequency(), r.phase(), kRotationAmplitude,
               "rad, e.g. amplitude: 0.01");
  }

  void check_sine(const std::string& path, double amplitude, double frequency, double phase,
                  const Range& amplitudes, const std::string& amplitude_unit) {
    check(path + ".amplitude", amplitude, amplitudes, "give the amplitude in " + amplitude_unit);
    check(path + ".frequency", frequency, kFrequencyRange,
          "give the frequency in Hz, e.g. frequency: 30");
    check(path + ".phase", phase, kPhaseRange, "give the phase in rad, e.g. phase: 0");
  }

  // scene.proto: at most one spin and one sine rotation, about the same axis.
  void check_rotation_axes(const std::string& path, const Motion& m) {
    if (m.spin_size() > 1) {
      add(path + ".spin", std::to_string(m.spin_size()) + " entries",
          "at most one spin is allowed; merge them into one");
    }
    if (m.rotation_size() > 1) {
      add(path + ".rotation", std::to_string(m.rotation_size()) + " entries",
          "at most one sine rotation is allowed; merge them into one");
    }
    if (m.spin_size() == 0 || m.rotation_size() == 0) return;
    const Vec3& spin = m.spin(0).axis();
    const Vec3& rotation = m.rotation(0).axis();
    if (!finite(spin) || !finite(rotation) || is_zero(spin) || is_zero(rotation)) return;
    const Vec3 s = unit(spin);
    const Vec3 r = unit(rotation);
    const double cross = std::hypot(s.y() * r.z() - s.z() * r.y(), s.z() * r.x() - s.x() * r.z(),
                                    s.x() * r.y() - s.y() * r.x());
    if (cross > 1e-9) {
      add(path + ".rotation[0].axis", vector_text(rotation),
          "the sine rotation must turn about the spin's axis " + vector_text(spin) +
              "; give both the same axis");
    }
  }

  void check_cavity(const std::string& path, const Cavity& cavity) {
    const std::size_t before = problems_.size();
    switch (cavity.shape_case()) {
      case Cavity::kPlane:
        check_plane(path + ".plane", cavity.plane());
        break;
      case Cavity::kCylinder:
        check_cylinder(path + ".cylinder", cavity.cylinder());
        break;
      case Cavity::kBox:
        check_box(path + ".box", cavity.box());
        break;
      case Cavity::kSphere:
        check_sphere(path + ".sphere", cavity.sphere());
        break;
      case Cavity::SHAPE_NOT_SET:
        add(path, "(no shape)",
            "a cavity needs one shape: plane, cylinder, box or sphere; add one, e.g. cylinder { "
            "axis { z: 1 } radius: 0.01 length: 0.02 }");
        break;
    }
    const bool valid = problems_.size() == before;
    if (!cavity.wall_material().empty() && !known_material(cavity.wall_material())) {
      add(path + ".wall_material", quoted(cavity.wall_material()),
          "no material is named `" + cavity.wall_material() + "`; use one of the " +
              known_materials() + ", or leave wall_material empty for a rigid wall");
    }
    if (!cavity.name().empty() && cavities_.count(cavity.name()) == 0) {
      cavities_[cavity.name()] = {&cavity, static_cast<int>(cavity_order_.size()), valid};
      cavity_order_.push_back(cavity.name());
    }
  }

  void check_plane(const std::string& path, const PlaneWall& w) {
    check_components(path + ".point", w.point(), kMaxPosition,
                     "give a point on the plane in m, e.g. point { z: 0 }");
    check_direction(path + ".normal", w.normal(),
                    "give the direction towards the particles, e.g. normal { z: 1 }");
  }

  void check_cylinder(const std::string& path, const CylinderWall& w) {
    check_components(path + ".center", w.center(), kMaxPosition,
                     "give the centre in m, e.g. center { z: 0 }");
    check_direction(path + ".axis", w.axis(), "give the direction of the axis, e.g. axis { z: 1 }");
    check(path + ".radius", w.radius(), kCavitySize,
          "give the inner radius in m, e.g. radius: 0.01");
    check(path + ".length", w.length(), kCavitySize,
          "give the inner length between the end caps in m, e.g. length: 0.02");
  }

  void check_box(const std::string& path, const BoxWall& w) {
    check_components(path + ".center", w.center(), kMaxPosition,
                     "give the centre in m, e.g. center { z: 0 }");
    const std::string fix =
        "give the inner half sizes in m, e.g. half_extents { x: 0.01 y: 0.01 z: 0.01 }";
    check(path + ".half_extents.x", w.half_extents().x(), kCavitySize, fix);
    check(path + ".half_extents.y", w.half_extents().y(), kCavitySize, fix);
    check(path + ".half_extents.z", w.half_extents().z(), kCavitySize, fix);
  }

  void check_sphere(const std::string& path, const SphereWall& w) {
    check_components(path + ".center", w.center(), kMaxPosition,
                     "give the centre in m, e.g. center { z: 0 }");
    check(path + ".radius", w.radius(), kCavitySize,
          "give the inner radius in m, e.g. radius: 0.01");
  }

  // -- Particle sets

  const CavityEntry* find_cavity(const std::string& path, const ParticleSet& set) {
    const auto found = cavities_.find(set.cavity());
    if (found != cavities_.end()) return &found->second;
    const std::string known = cavity_order_.empty() ? "no cavity is defined yet; add one to a body"
                                                    : "use one of: " + name_list(cavity_order_);
    add(path + ".cavity", quoted(set.cavity()),
        set.cavity().empty() ? "a particle set needs the cavity it lives in; " + known
                             : "no cavity is named `" + set.cavity() + "`; " + known);
    return nullptr;
  }

  bool check_set_material(const std::string& path, const ParticleSet& set) {
    if (known_material(set.material())) return true;
    add(path + ".material", quoted(set.material()),
        (set.material().empty() ? std::string("a particle set needs a material")
                                : "no material is named `" + set.material() + "`") +
            "; " + known_materials());
    return false;
  }

  void check_particle_sets() {
    for (int i = 0; i < scene_.particles_size(); ++i) {
      const ParticleSet& set = scene_.particles(i);
      const std::string path = indexed("particles", i);
      const CavityEntry* cavity = find_cavity(path, set);
      const bool material = check_set_material(path, set);
      const bool radius = check_set_radius(path, set);
      const bool amount = check_amount(path, set);
      if (material && cavity != nullptr) placed_sets_.push_back({i, cavity});
      check_probes(path, set);
      // Explicit sets settle too (packing.settle), so their packing is checked as well.
      const bool packing = check_packing(path + ".packing", set.packing());
      if (set.explicit__size() > 0) {
        check_explicit(i, set, radius ? cavity : nullptr);
      } else if (packing && amount && radius && cavity != nullptr && cavity->valid) {
        if (set.packing().has_poured()) {
          for (const SceneProblem& q : poured_packing_problems(scene_, i)) problems_.push_back(q);
        } else {
          check_random_fit(i, set, *cavity);
        }
      }
    }
    check_shared_cavity_fill();
  }

  static bool every_explicit_has_radius(const ParticleSet& set) {
    return set.explicit__size() > 0 &&
           std::all_of(set.explicit_().begin(), set.explicit_().end(),
                       [](const ExplicitParticle& p) { return p.radius() != 0; });
  }

  // radius, or radius_min..radius_max, or (explicit sets only) a radius on every particle.
  bool check_set_radius(const std::string& path, const ParticleSet& set) {
    const bool uniform = set.radius() != 0;
    const bool range = set.radius_min() != 0 || set.radius_max() != 0;
    if (uniform && range) {
      add(path + ".radius", number(set.radius()),
          "give either radius or radius_min/radius_max, not both; remove one of them");
      check_radius_range(path, set);  // their values, as given, too
      return false;
    }
    if (uniform)
      return check(path + ".radius", set.radius(), kRadiusRange,
                   "give the grain radius in metres, e.g. radius: 0.0015");
    if (range) return check_radius_range(path, set);
    if (every_explicit_has_radius(set)) return true;
    add(path + ".radius", number(set.radius()),
        "radius must be > 0; give the grain radius in metres, e.g. radius: 0.0015, or a size range "
        "with radius_min and radius_max");
    return false;
  }

  bool check_radius_range(const std::string& path, const ParticleSet& set) {
    const bool lo = check(path + ".radius_min", set.radius_min(), kRadiusRange,
                          "give the smallest radius in metres, e.g. radius_min: 0.001");
    const bool hi = check(path + ".radius_max", set.radius_max(), kRadiusRange,
                          "give the largest radius in metres, e.g. radius_max: 0.002");
    if (!lo || !hi) return false;
    if (set.radius_min() <= set.radius_max()) return true;
    add(path + ".radius_max", number(set.radius_max()),
        "radius_max must be >= radius_min (" + number(set.radius_min()) +
            "); swap them or correct one");
    return false;
  }

  // Exactly one of count, fill_fraction, explicit entries.
  bool check_amount(const std::string& path, const ParticleSet& set) {
    const bool placed = set.explicit__size() > 0;
    switch (set.amount_case()) {
      case ParticleSet::kCount:
        if (placed) return amount_conflict(path + ".count", std::to_string(set.count()), set);
        if (set.count() > 0) return true;
        add(path + ".count", "0",
            "count must be > 0; give the number of particles, e.g. count: 100");
        return false;
      case ParticleSet::kFillFraction:
        if (placed)
          return amount_conflict(path + ".fill_fraction", number(set.fill_fraction()), set);
        return check(path + ".fill_fraction", set.fill_fraction(), kFillFractionRange,
                     "give the solid volume / cavity volume, e.g. fill_fraction: 0.3");
      case ParticleSet::AMOUNT_NOT_SET:
        break;
    }
    if (placed) return true;
    add(path + ".count", "(unset)",
        "a particle set needs an amount; give count: 100, fill_fraction: 0.3 or explicit { "
        "position { ... } } entries");
    return false;
  }

  bool amount_conflict(const std::string& field, const std::string& value, const ParticleSet& set) {
    add(field, value,
        leaf(field) + " and explicit entries exclude each other; remove " + leaf(field) +
            " to place the " + std::to_string(set.explicit__size()) +
            " explicit particles, or remove the explicit entries");
    return false;
  }

  void check_probes(const std::string& path, const ParticleSet& set) {
    std::uint64_t count = 0;
    if (set.explicit__size() > 0)
      count = static_cast<std::uint64_t>(set.explicit__size());
    else if (set.amount_case() == ParticleSet::kCount)
      count = set.count();
    else
      return;  // a fill fraction's count is known only once the packing exists
    for (int k = 0; k < set.probes_size(); ++k) {
      if (set.probes(k) < count) continue;
      add(indexed(path + ".probes", k), std::to_string(set.probes(k)),
          "probe index must be < " + std::to_string(count) +
              " (the set's particle count; indices start at 0); use a smaller index or remove it");
    }
  }

  // -- Explicit placement

  void check_explicit(int i, const ParticleSet& set, const CavityEntry* cavity) {
    for (int j = 0; j < set.explicit__size(); ++j) {
      const ExplicitParticle& p = set.explicit_(j);
      const std::string path = indexed(indexed("particles", i) + ".explicit", j);
      const bool position = check_components(path + ".position", p.position(), kMaxPosition,
                                             "give the position in m, body frame");
      check_components(path + ".velocity", p.velocity(), kMaxParticleSpeed,
                       "give the velocity in m/s, relative to the body");
      check_components(path + ".angular_velocity", p.angular_velocity(), kMaxParticleSpin,
                       "give the angular velocity in rad/s");
      const double radius = explicit_radius(path, set, p);
      if (!position || !(radius > 0) || cavity == nullptr || !cavity->valid) continue;
      if (!cavity_contains(*cavity->cavity, p.position(), radius))
        report_outside(path, p.position(), radius, *cavity);
      placed_[cavity->order].push_back({i, j, p.position(), radius});
    }
  }

  // The particle's own radius, else the set's uniform radius; 0 when there is none.
  double explicit_radius(const std::string& path, const ParticleSet& set,
                         const ExplicitParticle& p) {
    if (p.radius() != 0) {
      return check(path + ".radius", p.radius(), kRadiusRange,
                   "give the particle's radius in m, or leave it 0 for the set's radius")
                 ? p.radius()
                 : 0;
    }
    if (set.radius() == 0 && (set.radius_min() != 0 || set.radius_max() != 0)) {
      add(path + ".radius", "0",
          "the set gives a size range, so an explicit particle needs its own radius; give one, "
          "e.g. radius: " +
              number(set.radius_max()));
      return 0;
    }
    return set.radius();
  }

  void report_outside(const std::string& path, const Vec3& position, double radius,
                      const CavityEntry& cavity) {
    std::string where;
    if (cavity.cavity->has_plane()) {
      where = "on the side its normal points to";
    } else {
      Vec3 lo;
      Vec3 hi;
      cavity_bounds(*cavity.cavity, &lo, &hi);
      where = "within " + vector_text(lo) + " .. " + vector_text(hi);
    }
    add(path + ".position", vector_text(position),
        "a particle of radius " + number(radius) + " there is not inside cavity `" +
            cavity.cavity->name() +
            "` with its radius of clearance to every wall; move it inside (" + where +
            ", at least " + number(radius) + " from the walls) or make it smaller");
  }

  // Explicit particles of one cavity (any set) must not overlap: a sweep along x keeps it cheap.
  void check_overlaps() {
    for (auto& entry : placed_) {
      std::vector<Placed>& particles = entry.second;
      std::sort(particles.begin(), particles.end(),
                [](const Placed& a, const Placed& b) { return a.position.x() < b.position.x(); });
      double largest = 0;
      for (const Placed& p : particles) largest = std::max(largest, p.radius);
      report_overlaps(overlapping_pairs(particles, largest));
    }
  }

  static std::vector<std::pair<const Placed*, const Placed*>> overlapping_pairs(
      const std::vector<Placed>& sorted, double largest) {
    std::vector<std::pair<const Placed*, const Placed*>> pairs;
    for (std::size_t a = 0; a < sorted.size(); ++a) {
      for (std::size_t b = a + 1; b < sorted.size(); ++b) {
        if (sorted[b].position.x() - sorted[a].position.x() >= sorted[a].radius + largest) break;
        // Touching grains are fine; 1e-12 m absorbs rounding in positions typed to touch.
        if (distance(sorted[a].position, sorted[b].position) <
            sorted[a].radius + sorted[b].radius - 1e-12) {
          pairs.emplace_back(&sorted[a], &sorted[b]);
        }
      }
    }
    return pairs;
  }

  void report_overlaps(std::vector<std::pair<const Placed*, const Placed*>> pairs) {
    auto file_order = [](const Placed* p) { return std::make_pair(p->set, p->index); };
    for (auto& pair : pairs) {
      if (file_order(pair.second) < file_order(pair.first)) std::swap(pair.first, pair.second);
    }
    std::sort(pairs.begin(), pairs.end(), [&](const auto& x, const auto& y) {
      return std::make_pair(file_order(x.second), file_order(x.first)) <
             std::make_pair(file_order(y.second), file_order(y.first));
    });
    const int shown = std::min(static_cast<int>(pairs.size()), kMaxOverlapsReported);
    for (int k = 0; k < shown; ++k) {
      const Placed& earlier = *pairs[k].first;
      const Placed& later = *pairs[k].second;
      const double sum = earlier.radius + later.radius;
      add(later.path() + ".position", vector_text(later.position),
          "overlaps " + earlier.path() + " at " + vector_text(earlier.position) +
              ": the centres are " + rounded(distance(earlier.position, later.position)) +
              " m apart, less than the radii's sum " + number(sum) + " m; move them at least " +
              number(sum) + " m apart");
    }
    if (static_cast<int>(pairs.size()) > shown) {
      const Placed& last = *pairs[shown].second;
      add(last.path() + ".position", vector_text(last.position),
          "and " + std::to_string(pairs.size() - static_cast<std::size_t>(shown)) +
              " more overlapping pairs of explicit particles; space the particles out");
    }
  }

  // -- Random packings

  static double largest_radius(const ParticleSet& set) {
    return set.radius() != 0 ? set.radius() : set.radius_max();
  }

  static bool has_region(const ParticleSet& set) {
    return set.packing().has_region_min() || set.packing().has_region_max();
  }

  // True when the packing region (if any) is usable, so the fit can be checked.
  bool check_packing(const std::string& path, const RandomPacking& packing) {
    check(path + ".settle_time", packing.settle_time(), kSettleTime,
          "give the settling time in s, or 0 for the default");
    const PouredPacking& poured = packing.poured();
    if (poured.field_case() == PouredPacking::kDirection)
      check_direction(path + ".poured.direction", poured.direction(),
                      "give the direction the grains fall along, e.g. direction { z: -1 }");
    if (poured.field_case() == PouredPacking::kSpinAxis)
      check_direction(path + ".poured.spin_axis", poured.spin_axis(),
                      "give the axis the grains fall away from, e.g. spin_axis { z: 1 }");
    const bool whole_cavity = !packing.has_region_min() && !packing.has_region_max();
    return whole_cavity || check_region(path, packing);
  }

  bool check_region(const std::string& path, const RandomPacking& packing) {
    const std::string fix = "give the opposite corners of the box to fill, in m, body frame";
    if (!check_components(path + ".region_min", packing.region_min(), kMaxPosition, fix))
      return false;
    if (!check_components(path + ".region_max", packing.region_max(), kMaxPosition, fix))
      return false;
    const Vec3& lo = packing.region_min();
    const Vec3& hi = packing.region_max();
    if (lo.x() < hi.x() && lo.y() < hi.y() && lo.z() < hi.z()) return true;
    add(path + ".region_max", vector_text(hi),
        "region_max must exceed region_min " + vector_text(lo) + " in x, y and z; " + fix);
    return false;
  }

  // Volume the set may fill: the cavity, or less when a packing region is given (an upper bound
  // of their intersection, so a packing is never refused wrongly); 0 when unbounded.
  double fill_volume(const std::string& path, const ParticleSet& set, const CavityEntry& cavity) {
    double volume = cavity_volume(*cavity.cavity);
    if (has_region(set)) {
      const Vec3& lo = set.packing().region_min();
      const Vec3& hi = set.packing().region_max();
      volume = std::min(volume, (hi.x() - lo.x()) * (hi.y() - lo.y()) * (hi.z() - lo.z()));
    }
    if (std::isinf(volume)) {
      add(path + ".packing", "(no region)",
          "cavity `" + cavity.cavity->name() +
              "` is a plane, which is unbounded, so a random packing "
              "needs a region; give packing { region_min { ... } region_max { ... } }");
      return 0;
    }
    return volume;
  }

  void check_random_fit(int i, const ParticleSet& set, const CavityEntry& cavity) {
    const std::string path = indexed("particles", i);
    const double available = fill_volume(path, set, cavity);
    if (!(available > 0)) return;
    const double cavity_vol = cavity_volume(*cavity.cavity);
    if (set.amount_case() == ParticleSet::kFillFraction && std::isinf(cavity_vol)) {
      add(path + ".fill_fraction", number(set.fill_fraction()),
          "a fill fraction of cavity `" + cavity.cavity->name() +
              "` (a plane, unbounded) means nothing; "
              "give count instead");
      return;
    }
    const double solid = set.amount_case() == ParticleSet::kCount
                             ? set.count() * sphere_volume(largest_radius(set))
                             : set.fill_fraction() * cavity_vol;
    if (solid / available > kMaxRandomFraction) {
      report_overfill(path, set, cavity, solid, available);
    } else if (!std::isinf(cavity_vol)) {
      shared_fill_[cavity.order].push_back({i, solid / cavity_vol});
    }
  }

  void report_overfill(const std::string& path, const ParticleSet& set, const CavityEntry& cavity,
                       double solid, double available) {
    const std::string space = (has_region(set) ? "the packing region in cavity `" : "cavity `") +
                              cavity.cavity->name() + "` (" + rounded(available) + " m^3)";
    const std::string limit =
        "; a random packing fits at most " + number(kMaxRandomFraction) + ": ";
    if (set.amount_case() == ParticleSet::kCount) {
      const double each = sphere_volume(largest_radius(set));
      const auto most =
          static_cast<std::uint64_t>(std::floor(kMaxRandomFraction * available / each));
      add(path + ".count", std::to_string(set.count()),
          std::to_string(set.count()) + " particles of radius " +
              (set.radius() != 0 ? "" : "up to ") + number(largest_radius(set)) + " fill " +
              rounded(solid / available) + " of " + space + limit +
              "use fewer particles (at most " + std::to_string(most) +
              "), a smaller radius or a bigger cavity");
    } else {
      add(path + ".fill_fraction", number(set.fill_fraction()),
          "fill_fraction " + number(set.fill_fraction()) + " fills " + rounded(solid / available) +
              " of " + space + limit + "use fill_fraction <= " +
              rounded(kMaxRandomFraction * available / cavity_volume(*cavity.cavity)) +
              (has_region(set) ? ", a bigger packing region" : "") + " or a bigger cavity");
    }
  }

  // Several random sets in one cavity must fit together too.
  void check_shared_cavity_fill() {
    for (const auto& entry : shared_fill_) {
      double total = 0;
      std::string sets;
      for (const auto& share : entry.second) {
        total += share.second;
        sets += (sets.empty() ? "" : ", ") + indexed("particles", share.first);
      }
      if (entry.second.size() < 2 || total <= kMaxRandomFraction) continue;
      const int last = entry.second.back().first;
      add(indexed("particles", last) + ".packing", "(shared cavity)",
          "together the random sets " + sets + " fill " + rounded(total) + " of cavity `" +
              cavity_order_[entry.first] + "`; a random packing fits at most " +
              number(kMaxRandomFraction) + ": use fewer or smaller particles, or a bigger cavity");
    }
  }

  // -- Interaction entries the particles will need

  // Grains of one set meet each other unless the set holds a single particle.
  static bool may_hold_several(const ParticleSet& set) {
    if (set.explicit__size() > 0) return set.explicit__size() > 1;
    return set.amount_case() != ParticleSet::kCount || set.count() > 1;
  }

  void need_pair(const std::string& a, const std::string& b, const std::string& why) {
    const auto key = pair_key(a, b);
    if (pairs_.count(key) > 0 || !missing_pairs_.insert(key).second) return;
    const std::string rolling =
        scene_.contact().rolling() == CONSTANT_TORQUE ? " rolling_friction: 0.01" : "";
    add("interaction", "(no " + pair_text(a, b) + " entry)",
        why +
            ", but no interaction entry gives their coefficients; add interaction { material_a: " +
            quoted(a) + " material_b: " + quoted(b) + " restitution: 0.8 friction: 0.3" + rolling +
            " } with your values");
  }

  void check_required_pairs() {
    for (std::size_t s = 0; s < placed_sets_.size(); ++s) {
      const int i = placed_sets_[s].first;
      const CavityEntry& cavity = *placed_sets_[s].second;
      const ParticleSet& set = scene_.particles(i);
      const std::string who =
          "particles of `" + set.material() + "` (" + indexed("particles", i) + ")";
      const std::string& wall_material = cavity.cavity->wall_material();
      if (wall_material.empty()) {
        need_pair(set.material(), kRigidWall,
                  who + " touch the rigid walls of cavity `" + cavity.cavity->name() + "`");
      } else if (known_material(wall_material)) {
        need_pair(set.material(), wall_material,
                  who + " touch the `" + wall_material + "` walls of cavity `" +
                      cavity.cavity->name() + "`");
      }
      if (may_hold_several(set))
        need_pair(set.material(), set.material(), who + " touch each other");
      for (std::size_t t = s + 1; t < placed_sets_.size(); ++t) {
        if (placed_sets_[t].second != &cavity) continue;
        const int k = placed_sets_[t].first;
        need_pair(set.material(), scene_.particles(k).material(),
                  who + " share cavity `" + cavity.cavity->name() + "` with " +
                      indexed("particles", k) + " (`" + scene_.particles(k).material() + "`)");
      }
    }
  }

  // -- Time step, guards, outputs

  void check_time_step() {
    const TimeStep& ts = scene_.time_step();
    if (ts.choice_case() == TimeStep::kAbsolute) {
      check("time_step.absolute", ts.absolute(), kAbsoluteStep,
            "give the step in s, e.g. absolute: 1e-6, or use fraction_of_contact: 0.02");
    } else if (ts.choice_case() == TimeStep::kFractionOfContact) {
      check("time_step.fraction_of_contact", ts.fraction_of_contact(), kStepFraction,
            "give the step as a fraction of the shortest contact duration, e.g. "
            "fraction_of_contact: 0.02");
    }
    check("time_step.characteristic_speed", ts.characteristic_speed(), kCharacteristicSpeed,
          "give the impact speed in m/s, or 0 to derive it from the motion");
    check("time_step.min_steps_per_contact", ts.min_steps_per_contact(), kMinStepsPerContact,
          "give the guard's limit, e.g. min_steps_per_contact: 10 (0: the default)");
  }

  void check_guards_and_outputs() {
    check("guards.max_overlap_fraction", scene_.guards().max_overlap_fraction(),
          kOverlapFraction,
          "give the largest overlap as a fraction of the smaller radius, e.g. "
          "max_overlap_fraction: 0.1 "
          "(0: the default)");
    check("guards.max_speed", scene_.guards().max_speed(), kMaxSpeed,
          "give the speed limit in m/s, e.g. max_speed: 100 (0: the default)");
    const Outputs& out = scene_.outputs();
    check("outputs.interval", out.interval(), kOutputInterval,
          "give the interval in s (0: duration/1000)");
    check("outputs.vtk_interval", out.vtk_interval(), kOutputInterval,
          "give the interval in s (0: no snapshots)");
    check("outputs.checkpoint_interval", out.checkpoint_interval(), kOutputInterval,
          "give the interval in s (0: only at the end)");
  }

  const Scene& scene_;
  std::vector<SceneProblem> problems_;
  std::set<std::string> material_names_;
  std::vector<std::string> material_order_;
  std::map<std::string, CavityEntry> cavities_;
  std::vector<std::string> cavity_order_;
  std::map<std::pair<std::string, std::string>, std::string> pairs_;  // pair -> its entry's path
  std::set<std::pair<std::string, std::string>> missing_pairs_;
  std::vector<std::pair<int, const CavityEntry*>>
      placed_sets_;                            // sets with known cavity and material
  std::map<int, std::vector<Placed>> placed_;  // explicit particles per cavity order
  std::map<int, std::vector<std::pair<int, double>>>
      shared_fill_;  // per cavity: set, solid fraction
};

}  // namespace

std::vector<SceneProblem> validate_scene(const Scene& scene) { return SceneValidator(scene).run(); }

std::string vector_text(const Vec3& v) {
  return "{ x: " + number(v.x()) + " y: " + number(v.y()) + " z: " + number(v.z()) + " }";
}

std::string direction_problem(const Vec3& v) {
  if (!finite(v)) return " must have finite components";
  if (is_zero(v)) return " must be non-zero";
  // hypot: the length of {z: 1e308} is 1e308, not the inf that normalising would divide by.
  const double length = std::hypot(v.x(), v.y(), v.z());
  if (kDirectionLength.holds(length)) return "";
  return " must have a length " + kDirectionLength.text() + " (it has " + rounded(length) + ")";
}

std::string format_problem(const SceneProblem& problem) {
  return "field `" + problem.field + "` = " + problem.value + ": " + problem.message;
}

}  // namespace pdsim
