#include "coupling/scenario_io.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "adapters/sdk/problems.h"
#include "adapters/sdk/registry.h"
#include "dem/scene/scene_io.h"

namespace pdsim {
namespace {

class LineErrors : public google::protobuf::io::ErrorCollector {
 public:
  explicit LineErrors(std::string origin) : origin_(std::move(origin)) {}
  void AddError(int line, google::protobuf::io::ColumnNumber column, const std::string& message) override {
    if (!text_.empty()) text_ += '\n';
    text_ += origin_;
    if (line >= 0) text_ += ':' + std::to_string(line + 1) + ':' + std::to_string(column + 1);
    text_ += ": " + message;
  }
  const std::string& text() const { return text_; }

 private:
  std::string origin_, text_;
};

void normalise(Vec3* v) {
  const double n = std::sqrt(v->x() * v->x() + v->y() * v->y() + v->z() * v->z());
  if (!(n > 0)) return;  // validation has refused zero directions
  v->set_x(v->x() / n);
  v->set_y(v->y() / n);
  v->set_z(v->z() / n);
}

// The same promise load_scene_file keeps (scene.proto): unit axes and normals.
void normalise_directions(Scenario* s) {
  for (Body& body : *s->mutable_scene()->mutable_body()) {
    Motion* motion = body.mutable_motion();
    for (SineTranslation& term : *motion->mutable_translation()) normalise(term.mutable_axis());
    for (ConstantRotation& term : *motion->mutable_spin()) normalise(term.mutable_axis());
    for (SineRotation& term : *motion->mutable_rotation()) normalise(term.mutable_axis());
    for (Cavity& cavity : *body.mutable_cavity()) {
      if (cavity.has_plane()) normalise(cavity.mutable_plane()->mutable_normal());
      if (cavity.has_cylinder()) normalise(cavity.mutable_cylinder()->mutable_axis());
    }
  }
  if (s->structure().has_sdof() && s->structure().sdof().has_axis())
    normalise(s->mutable_structure()->mutable_sdof()->mutable_axis());
}

void check_coupling(const Coupling& c, ProblemList* p) {
  if (!Coupling::Scheme_IsValid(c.scheme()))
    p->add("coupling.scheme", std::to_string(c.scheme()), "unknown scheme; use SERIAL or PARALLEL");
  p->non_negative("coupling.step_timeout", c.step_timeout(),
                  "give the seconds a side waits for its peer, e.g. step_timeout: 30 (0: default)");
}

void check_control(const Scenario& s, ProblemList* p) {
  const Control& c = s.control();
  p->non_negative("control.window_duration", c.window_duration(),
                  "give the window length in s, e.g. window_duration: 0.05");
  if (c.length_case() == Control::kWindows && c.windows() == 0)
    p->add("control.windows", "0", "windows must be > 0; give the number of windows, e.g. windows: 10");
  if (c.length_case() == Control::kDuration)
    p->positive("control.duration", c.duration(), "give the coupled simulated time in s, e.g. duration: 1");
}

// Only once the structure is valid: a window needs a period (or an explicit duration).
void check_window_basis(const Scenario& s, ProblemList* p) {
  if (s.control().window_duration() > 0) return;
  if (create_structural_model(s)->excitation().frequency > 0) return;
  p->add("control.window_duration", "0",
         "the structure has no excitation frequency to cut windows by; give window_duration: 0.05 "
         "(s) or a sine translation in the scene's motion");
}

void check_services(const Services& s, ProblemList* p) {
  const std::pair<const char*, const ServiceLaunch*> roles[] = {
      {"services.dem", &s.dem()}, {"services.structure", &s.structure()}, {"services.orchestrator", &s.orchestrator()}};
  for (const auto& [path, launch] : roles) {
    if (!ServiceLaunch::Mode_IsValid(launch->mode()))
      p->add(std::string(path) + ".mode", std::to_string(launch->mode()), "unknown mode; use LOCAL or EXTERNAL");
    p->non_negative(std::string(path) + ".wait_timeout", launch->wait_timeout(),
                    "give the seconds to wait for the service, e.g. wait_timeout: 60 (0: default)");
  }
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw SceneError("cannot read scenario file `" + path + "`: " + std::strerror(errno) +
                     "; check the path (relative paths start at the working directory)");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

Scenario parse_scenario_text(const std::string& text, const std::string& origin) {
  LineErrors errors(origin);
  google::protobuf::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  Scenario s;
  if (!parser.ParseFromString(text, &s))
    throw SceneError(errors.text().empty() ? origin + ": not a valid scenario" : errors.text());
  return s;
}

std::vector<SceneProblem> validate_scenario(const Scenario& s) {
  ProblemList p;
  p.append(validate_scene(s.scene()), "scene.");
  const std::vector<SceneProblem> structure = validate_structure(s);
  p.append(structure, "");
  check_coupling(s.coupling(), &p);
  check_control(s, &p);
  check_services(s.services(), &p);
  if (structure.empty() && p.problems().empty()) check_window_basis(s, &p);
  return p.take();
}

Scenario prepared_scenario(Scenario s, const std::string& origin) {
  const std::vector<SceneProblem> problems = validate_scenario(s);
  if (!problems.empty()) throw SceneError(problem_lines(origin, problems));
  normalise_directions(&s);
  return s;
}

Scenario load_scenario_file(const std::string& path) {
  return prepared_scenario(parse_scenario_text(read_file(path), path), path);
}

}  // namespace pdsim
