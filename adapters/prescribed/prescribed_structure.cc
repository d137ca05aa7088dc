#include "adapters/prescribed/prescribed_structure.h"

#include <istream>
#include <ostream>
#include <stdexcept>

#include "dem/core/cavity_model.h"
#include "structure/binary_io.h"
#include "structure/registry.h"

namespace pdsim {
namespace {

constexpr char kMagic[] = "pdsim-prescribed-checkpoint-1";

}  // namespace

// The scene validator already checks every motion term; nothing more to ask here.
std::vector<SceneProblem> PrescribedStructure::validate(const Scenario&) { return {}; }

PrescribedStructure::PrescribedStructure(const Scenario& s) : scene_(s.scene()) {
  for (int b = 0; b < scene_.body_size() && driving_body_ < 0; ++b)
    if (scene_.body(b).motion().translation_size() > 0) driving_body_ = b;
  motion_ = std::make_unique<PrescribedMotion>(scene_);
}

SineTranslation* PrescribedStructure::driving_term() {
  return driving_body_ < 0 ? nullptr
                           : scene_.mutable_body(driving_body_)->mutable_motion()->mutable_translation(0);
}
const SineTranslation* PrescribedStructure::driving_term() const {
  return driving_body_ < 0 ? nullptr : &scene_.body(driving_body_).motion().translation(0);
}

std::vector<StructuralBody> PrescribedStructure::bodies() const {
  std::vector<StructuralBody> list;
  for (int b = 0; b < scene_.body_size(); ++b) list.push_back({scene_.body(b).name(), b});
  return list;
}

std::vector<MeasuredOutput> PrescribedStructure::outputs() const { return {{"acceleration", "m/s^2"}}; }

std::vector<BodyKinematics> PrescribedStructure::advance(double dt, const std::vector<BodyWrench>& w) {
  // The wrench is constant over the interval, so its work is force . displacement exactly
  // (rotations are ignored here: prescribed spins would need the moment's work too).
  const std::vector<BodyKinematics> before = kinematics();
  t_ += dt;
  const std::vector<BodyKinematics> after = kinematics();
  for (size_t b = 0; b < after.size() && b < w.size(); ++b) {
    const double work = dot(w[b].force, after[b].position - before[b].position);
    energy_.damper_work += work;
    energy_.input -= work;  // what the drive must supply to keep the motion
  }
  return after;
}

std::vector<BodyKinematics> PrescribedStructure::kinematics() const {
  std::vector<BodyKinematics> list;
  for (int b = 0; b < scene_.body_size(); ++b) list.push_back(motion_->at(b, t_));
  return list;
}

std::vector<double> PrescribedStructure::measured() const {
  const SineTranslation* term = driving_term();
  if (term == nullptr) return {0.0};
  return {dot(motion_->at(driving_body_, t_).acceleration, unit(to_v3(term->axis())))};
}

Excitation PrescribedStructure::excitation() const {
  const SineTranslation* term = driving_term();
  if (term == nullptr) return {0, 0, "m"};
  return {term->amplitude(), term->frequency(), "m"};
}

void PrescribedStructure::set_excitation(double amplitude, double frequency) {
  SineTranslation* term = driving_term();
  if (term == nullptr) throw std::logic_error("prescribed: the scene has no sine translation to scale");
  term->set_amplitude(amplitude);
  term->set_frequency(frequency);
  motion_ = std::make_unique<PrescribedMotion>(scene_);
}

void PrescribedStructure::checkpoint(std::ostream& out) const {
  write_checkpoint_header(out, kMagic);
  const Excitation e = excitation();
  for (double v : {t_, e.amplitude, e.frequency, energy_.input, energy_.damper_work}) put(out, v);
}

void PrescribedStructure::restore(std::istream& in) {
  read_checkpoint_header(in, kMagic, "prescribed");
  const auto v = get_finite_values<5>(in, "prescribed", {"time", "amplitude", "frequency", "energy input", "damper work"});
  check_time_and_frequency("prescribed", v[0], v[2]);
  t_ = v[0];
  energy_.input = v[3];
  energy_.damper_work = v[4];
  if (driving_term() != nullptr) set_excitation(v[1], v[2]);
}

PDSIM_REGISTER_STRUCTURAL_MODEL("prescribed", PrescribedStructure)

}  // namespace pdsim
