// Case (b): scenarios/pmb-cylinder.pbtxt (1000 steel balls shaken along the axis), over a short
// excited window from a settled bed: the time-averaged dissipated power (sum of the ledger's
// losses over the window / its length) and the RMS of the axial wall force (interval means over
// period/100). Each model's converged reference is its finest step in double; softened
// variants are measured against the unsoftened model. The bed's random packing makes a single
// number noisy, so the same reference is also run from a second packing seed and from the
// seed-1 bed moved by 1 nm (the spread a step change alone can cause, by chaos).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "bench/accuracy/sweep.h"
#include "bench/pmb_cylinder_scaled.h"
#include "dem/core/motion.h"
#include "dem/core/settling.h"
#include "dem/scene/scene_io.h"
#include "scene_builders.h"

namespace pdsim::accuracy {
namespace {

constexpr int kSamplesPerPeriod = 100;  // wrench samples: interval means over period/100
constexpr double kPerturbation = 1e-9;  // m, the perturbed bed's displacement per ball

struct Shake {
  std::string normal = "LSD", tangential = "COULOMB";  // the scenario's model
  bool single = false;
  double young_scale = 1, lsd_stiffness = 1e5;
  double steps = 64;  // per contact (of the solver's shortest contact duration)
  int seed = 1;
  bool perturbed = false;
  std::string family;
  std::string model() const { return normal + "-" + tangential; }
};

std::string shake_config(const Shake& s) {
  const std::string soft = s.normal == "LSD" ? strf("k%g", s.lsd_stiffness) : strf("ys%g", s.young_scale);
  return strf("pmb/%s/%s/%s/spc%g/seed%d%s", s.model().c_str(), s.single ? "float" : "double",
              soft.c_str(), s.steps, s.seed, s.perturbed ? "-perturbed" : "");
}

// The scenario's own settling (its dt and contact model, CPU in double whatever --backend says,
// so that every backend starts from the same bed), once per seed, cached under OUT/beds.
std::vector<V3d> settled_bed(const Scene& base, int seed, double settle, const std::string& dir) {
  const std::string path = strf("%s/beds/pmb-seed%d-settle%g.txt", dir.c_str(), seed, settle);
  const std::string key = strf("pdsim-speed-vs-error bed v1 seed %d settle %g", seed, settle);
  std::vector<V3d> bed;
  std::ifstream in(path);
  std::string line;
  if (in && std::getline(in, line) && line == key) {
    V3d x;
    while (in >> x.x >> x.y >> x.z) bed.push_back(x);
    if (bed.size() == static_cast<size_t>(base.particles(0).count())) return bed;
  }
  Scene scene = base;
  RandomPacking* p = scene.mutable_particles(0)->mutable_packing();
  p->set_seed(static_cast<uint64_t>(seed));
  p->set_settle(true);
  p->set_settle_time(settle);
  auto solver = ParticleSolver::create(scene);
  const auto t0 = std::chrono::steady_clock::now();
  settle_packing(*solver, scene);
  bed = solver->snapshot().position;
  std::fprintf(stderr, "  settled seed %d for %g s in %.1f s\n", seed, settle,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  std::filesystem::create_directories(dir + "/beds");
  std::ofstream out(path);
  out << key << '\n';
  out.precision(17);
  for (const V3d& x : bed) out << x.x << ' ' << x.y << ' ' << x.z << '\n';
  return bed;
}

Scene shake_scene(const Scene& base, const Shake& s, const std::vector<V3d>& bed, double dt,
                  double duration) {
  Scene scene = bench::with_bed(base, bed);
  ContactModel* c = scene.mutable_contact();
  c->set_normal(s.normal == "HERTZ" ? HERTZ : LSD);
  c->set_tangential(s.tangential == "MINDLIN" ? MINDLIN : COULOMB);
  c->set_lsd_stiffness(s.lsd_stiffness);  // unused by HERTZ
  c->set_young_scale(s.young_scale);      // unused by LSD
  scene.set_precision(s.single ? FLOAT : DOUBLE);
  if (dt > 0) scene.mutable_time_step()->set_absolute(dt);
  else scene.mutable_time_step()->set_fraction_of_contact(1 / s.steps);
  scene.set_duration(duration);
  scene.clear_outputs();
  return scene;
}

// The step for s.steps per contact, rounded so that a wrench sample is a whole number of steps.
double shake_dt(const Scene& base, const Shake& s, const std::vector<V3d>& bed, double sample) {
  const SceneSetup setup(shake_scene(base, s, bed, 0, sample));
  return step_dividing(sample, setup.time_step.contact_duration / s.steps);
}

struct Measured {
  Values value;
  uint64_t steps = 0;
  double wall = 0, cpu = 0;
  std::string status = "ok", backend, precision;
};

Measured shake(const Scene& scene, const SolverOptions& options, double sample, int samples) {
  auto solver = ParticleSolver::create(scene, options);
  const PrescribedMotion motion(scene);
  Measured m;
  m.backend = solver->backend_name();
  m.precision = solver->precision_name();
  double lost = 0, f2 = 0;
  int done = 0;
  const Stopwatch clock;
  try {
    for (; done < samples; ++done) {
      const IntervalResult r = solver->advance(sample, motion);
      lost += test::dissipated(r.losses);
      f2 += r.mean[0].force.z * r.mean[0].force.z;
    }
  } catch (const GuardError& e) {
    m.status = std::string("guard: ") + e.what();
  }
  m.wall = clock.wall();
  m.cpu = clock.cpu();
  m.steps = solver->steps();
  if (done == samples) {
    m.value.q[kPower] = lost / (samples * sample);
    m.value.q[kWrenchRms] = std::sqrt(f2 / samples);
  }
  return m;
}

class PmbSweep {
 public:
  explicit PmbSweep(const SweepOptions& o) : o_(o), base_(load_scene_file(o.pmb_scene)) {
    const double period = 1 / base_.body(0).motion().translation(0).frequency();
    sample_ = period / kSamplesPerPeriod;
    samples_ = static_cast<int>(std::lround(o.pmb_periods * kSamplesPerPeriod));
  }

  // Runs s (or says why not) and returns its row, errors against `ref` when given.
  Row run(const Shake& s, const Row* ref, const std::string& role) {
    const std::vector<V3d>& b = bed(s);
    Row r = describe(s, role);
    r.dt = shake_dt(base_, s, b, sample_);
    const double steps = std::round(sample_ / r.dt) * samples_;
    if (steps > o_.pmb_max_steps) {
      r.status = strf("skipped: %.3g steps > --pmb-max-steps %.3g", steps, o_.pmb_max_steps);
      return r;
    }
    const Measured m = shake(shake_scene(base_, s, b, r.dt, samples_ * sample_), o_.solver, sample_, samples_);
    r.backend = m.backend;
    r.precision = m.precision;
    r.wall_s = m.wall;
    r.cpu_s = m.cpu;
    r.steps = m.steps;
    r.status = m.status;
    r.value = m.value;
    if (ref) {
      r.reference = ref->config;
      r.error = relative_difference(r.value, ref->value);
    }
    std::fprintf(stderr, "  %-48s %9llu steps %8.2f s (cpu %.2f)  P %.4g W  F_rms %.4g N  %s\n",
                 r.config.c_str(), static_cast<unsigned long long>(r.steps), r.wall_s, r.cpu_s,
                 r.value.q[kPower], r.value.q[kWrenchRms], r.status.c_str());
    return r;
  }

  // The converged reference of s's model and seed: unsoftened, double, at --pmb-reference or
  // else the finest step (of --steps-per-contact) that fits under the cost cap.
  Shake reference_of(Shake s) {
    s.single = false;
    s.young_scale = 1;
    s.lsd_stiffness = 1e5;
    s.family = s.model() + " reference";
    if (o_.pmb_reference > 0) {
      s.steps = o_.pmb_reference;
      return s;
    }
    std::vector<double> fine = o_.steps_per_contact;
    std::sort(fine.rbegin(), fine.rend());
    for (double n : fine) {
      s.steps = n;
      const double steps = std::round(sample_ / shake_dt(base_, s, bed(s), sample_)) * samples_;
      if (steps <= o_.pmb_max_steps) break;
    }
    return s;
  }

  double window() const { return samples_ * sample_; }

 private:
  const std::vector<V3d>& bed(const Shake& s) {
    const std::string key = strf("%d%s", s.seed, s.perturbed ? "p" : "");
    auto it = beds_.find(key);
    if (it != beds_.end()) return it->second;
    std::vector<V3d> b = settled_bed(base_, s.seed, o_.pmb_settle, o_.out_dir);
    return beds_[key] = s.perturbed ? perturbed_bed(b, kPerturbation) : b;
  }

  Row describe(const Shake& s, const std::string& role) const {
    Row r;
    r.case_name = "pmb";
    r.config = shake_config(s);
    r.family = s.family;
    r.role = role;
    r.precision = s.single ? "float" : "double";
    r.normal = s.normal;
    r.tangential = s.tangential;
    r.young_scale = s.normal == "HERTZ" ? s.young_scale : 1;
    if (s.normal == "LSD") r.lsd_stiffness = s.lsd_stiffness;
    r.steps_per_contact = s.steps;
    r.seed = s.seed;
    return r;
  }

  const SweepOptions& o_;
  Scene base_;
  double sample_ = 0;
  int samples_ = 0;
  std::map<std::string, std::vector<V3d>> beds_;
};

// The families of the sweep: the scenario's model in double and float, its MINDLIN and HERTZ
// variants (HERTZ with COULOMB and MINDLIN in both precisions), and softened LSD (k_n / 10,
// / 100) and HERTZ (young_scale 0.1, 0.01); `models`, when not empty, keeps only those models.
std::vector<Shake> families(bool noise, const std::vector<std::string>& models) {
  std::vector<Shake> f;
  auto add = [&](std::string normal, std::string tangential, bool single, double ys, double k,
                 int seed, std::string label) {
    Shake s;
    s.normal = normal;
    s.tangential = tangential;
    s.single = single;
    s.young_scale = ys;
    s.lsd_stiffness = k;
    s.seed = seed;
    s.family = label;
    f.push_back(s);
  };
  add("LSD", "COULOMB", false, 1, 1e5, 1, "LSD-COULOMB double");
  add("LSD", "COULOMB", true, 1, 1e5, 1, "LSD-COULOMB float");
  if (noise) add("LSD", "COULOMB", false, 1, 1e5, 2, "LSD-COULOMB double seed 2");
  add("LSD", "MINDLIN", false, 1, 1e5, 1, "LSD-MINDLIN double");
  add("LSD", "COULOMB", false, 1, 1e4, 1, "LSD-COULOMB k_n 1e4");
  add("LSD", "COULOMB", false, 1, 1e3, 1, "LSD-COULOMB k_n 1e3");
  add("HERTZ", "COULOMB", false, 1, 1e5, 1, "HERTZ-COULOMB double");
  // Stiff real steel, where float's resolution of the overlaps is tightest (docs/physics.md,
  // Integration, float positions), with and without the tangential spring.
  add("HERTZ", "COULOMB", true, 1, 1e5, 1, "HERTZ-COULOMB float");
  add("HERTZ", "MINDLIN", false, 1, 1e5, 1, "HERTZ-MINDLIN double");
  add("HERTZ", "MINDLIN", true, 1, 1e5, 1, "HERTZ-MINDLIN float");
  add("HERTZ", "COULOMB", false, 0.1, 1e5, 1, "HERTZ-COULOMB young_scale 0.1");
  add("HERTZ", "COULOMB", false, 0.01, 1e5, 1, "HERTZ-COULOMB young_scale 0.01");
  if (!models.empty())
    f.erase(std::remove_if(f.begin(), f.end(),
                           [&](const Shake& s) {
                             return std::find(models.begin(), models.end(), s.model()) == models.end();
                           }),
            f.end());
  return f;
}

}  // namespace

ReferenceRow compare(const std::string& kind, const Row& a, const Row& b, const std::string& note) {
  ReferenceRow r;
  r.kind = kind;
  r.case_name = a.case_name;
  r.config = a.config;
  r.versus = b.config;
  r.value = a.value;
  r.difference = relative_difference(a.value, b.value);
  r.note = note;
  return r;
}

std::vector<V3d> perturbed_bed(std::vector<V3d> bed, double by) {
  for (size_t i = 0; i < bed.size(); ++i) {
    const double k = static_cast<double>(i);
    const V3d d{std::sin(1.1 * k), std::sin(2.3 * k + 1), std::sin(3.7 * k + 2)};
    bed[i] += d * (by / std::max(norm(d), 1e-12));
  }
  return bed;
}

double step_dividing(double interval, double dt) {
  return interval / std::max(1.0, std::round(interval / dt));
}

SweepResult run_pmb_case(const SweepOptions& o) {
  PmbSweep sweep(o);
  SweepResult out;
  std::map<std::string, Row> refs;  // by model and seed
  auto ref_for = [&](const Shake& s) -> const Row& {
    const Shake rs = sweep.reference_of(s);
    const std::string key = shake_config(rs);
    if (!refs.count(key)) {
      refs[key] = sweep.run(rs, nullptr, "reference");
      out.rows.push_back(refs[key]);
      out.references.push_back(compare("reference", refs[key], refs[key],
                                       strf("converged reference over %.4g s excited", sweep.window())));
    }
    return refs[key];
  };
  for (const Shake& family : families(o.pmb_noise, o.pmb_models)) {
    const Row& ref = ref_for(family);
    for (double n : o.steps_per_contact) {
      Shake s = family;
      s.steps = n;
      if (shake_config(s) == ref.config) continue;  // the reference itself: error 0 by definition
      out.rows.push_back(sweep.run(s, &ref, s.seed == 1 ? "sweep" : "seed2"));
    }
  }
  // The reference of `model` from its bed moved by kPerturbation: the spread chaos alone causes.
  auto perturbation_spread = [&](const Shake& model) {
    Shake moved = model;
    moved.perturbed = true;
    const Row& ref = ref_for(model);
    Row p = sweep.run(sweep.reference_of(moved), &ref, "perturbed");
    out.rows.push_back(p);
    out.references.push_back(compare("perturbation_spread", p, ref,
                                     strf("seed-1 bed, every ball moved by %g m", kPerturbation)));
  };
  // The model differences and the seed spread are against the scenario's model, LSD-COULOMB:
  // with --pmb-models they cost references the sweep did not ask for, so only each listed
  // model's perturbation spread is run.
  if (!o.pmb_models.empty()) {
    for (const std::string& m : o.pmb_models) {
      if (!o.pmb_noise) break;
      Shake model;
      model.normal = m.substr(0, m.find('-'));
      model.tangential = m.substr(m.find('-') + 1);
      perturbation_spread(model);
    }
    return out;
  }
  Shake lsd;
  const Row& base = ref_for(lsd);
  Shake mindlin = lsd, hertz = lsd;
  mindlin.tangential = "MINDLIN";
  hertz.normal = "HERTZ";
  out.references.push_back(compare("model_difference", ref_for(mindlin), base, "COULOMB -> MINDLIN"));
  out.references.push_back(compare("model_difference", ref_for(hertz), base, "LSD -> HERTZ (unsoftened steel)"));
  if (o.pmb_noise) {
    Shake seed2 = lsd;
    seed2.seed = 2;
    out.references.push_back(compare("seed_spread", ref_for(seed2), base, "packing seed 2 against seed 1"));
    perturbation_spread(lsd);
  }
  return out;
}

}  // namespace pdsim::accuracy
