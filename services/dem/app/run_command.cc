#include "dem/app/run_command.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "dem/app/output_writers.h"
#include "dem/app/vtk_writer.h"
#include "dem/core/ledger_check.h"
#include "dem/core/motion.h"
#include "dem/core/precision_check.h"
#include "dem/core/settling.h"
#include "dem/core/solver.h"
#include "dem/scene/scene_io.h"

namespace pdsim {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The output interval rounded to whole steps.
double output_interval(const Scene& scene, double dt) {
  const double wanted = scene.outputs().interval() > 0 ? scene.outputs().interval() : scene.duration() / 1000;
  return std::max(1.0, std::round(wanted / dt)) * dt;
}

struct Progress {
  bool enabled;
  Clock::time_point last = Clock::now();
  void show(const ParticleSolver& s, double duration, Clock::time_point t0) {
    if (!enabled || seconds_since(last) < 1.0) return;
    last = Clock::now();
    const double wall = seconds_since(t0);
    std::fprintf(stderr, "\r  t = %.4g / %.4g s  %5.1f%%  steps %llu  %.3g particle-steps/s   ",
                 s.time(), duration, 100 * s.time() / duration,
                 static_cast<unsigned long long>(s.steps()),
                 static_cast<double>(s.steps()) * static_cast<double>(s.particle_count()) / wall);
  }
};

void fill_summary(RunSummary* sum, const ParticleSolver& solver, const EnergyLedger& ledger,
                  double wall, const BodyWrench& mean) {
  sum->set_backend(solver.backend_name());
  sum->set_precision(solver.precision_name());
  sum->set_particles(solver.particle_count());
  sum->set_steps(solver.steps());
  sum->set_simulated_time(solver.time());
  sum->set_wall_time(wall);
  sum->set_particle_steps_per_second(wall > 0 ? static_cast<double>(solver.steps()) *
                                                    static_cast<double>(solver.particle_count()) / wall
                                              : 0);
  const TimeStepChoice& ts = solver.time_step();
  TimeStepReport* r = sum->mutable_time_step();
  r->set_dt(ts.dt);
  r->set_contact_duration(ts.contact_duration);
  r->set_rayleigh_time(ts.rayleigh_time);
  r->set_steps_per_contact(ts.steps_per_contact);
  r->set_characteristic_speed(ts.characteristic_speed);
  r->set_reason(ts.reason);
  r->set_damping_time(ts.damping_time);
  *sum->mutable_ledger() = ledger;
  const double dissipated = total_dissipation(ledger);
  const double in_play =
      energy_in_play(ledger, mechanical_energy(ledger) - ledger.initial_total());
  sum->set_ledger_residual_share(ledger_residual_share(ledger.residual(), dissipated, in_play));
  sum->set_ledger_warning(
      ledger_residual_warning("the run's energy ledger", ledger.residual(), dissipated, in_play));
  Wrench* w = sum->mutable_mean_wrench();
  w->set_fx(mean.force.x); w->set_fy(mean.force.y); w->set_fz(mean.force.z);
  w->set_mx(mean.moment.x); w->set_my(mean.moment.y); w->set_mz(mean.moment.z);
  sum->clear_calibration();
  for (const std::string& note : solver.setup().table.calibration_notes()) sum->add_calibration(note);
}

int run_loaded(const RunOptions& opt, const Scene& scene) {
  SolverOptions options;
  options.backend = parse_backend(opt.backend);
  std::unique_ptr<ParticleSolver> solver = ParticleSolver::create(scene, options);
  spdlog::info("backend {}", backend_description(solver->backend_name(), options.backend));
  const PrescribedMotion motion(scene);
  fs::create_directories(opt.out_dir);
  const std::string dir = opt.out_dir + "/";
  spdlog::info("scene `{}`: {} particles, backend {} ({}), dt = {:.4g} s ({})", scene.name(),
               solver->particle_count(), solver->backend_name(), solver->precision_name(),
               solver->dt(), solver->time_step().reason);
  if (!opt.restart.empty()) {
    std::ifstream in(opt.restart, std::ios::binary);
    if (!in) throw SceneError("--restart " + opt.restart + ": cannot read the checkpoint file");
    solver->restore(in);
    spdlog::info("restarted from {} at t = {:.6g} s", opt.restart, solver->time());
  } else {
    const double settled = settle_packing(*solver, scene);
    if (settled > 0) spdlog::info("settled for {:.4g} s before the motion starts", settled);
  }
  write_cavities_vtk(dir + "cavity.vtk", solver->setup());
  CsvWriter wrench(dir + "wrench.csv", wrench_header(scene.body_size()));
  CsvWriter energy(dir + "energy.csv", energy_header());
  CsvWriter probes(dir + "particles.csv", probe_header());
  RunSummary summary;
  summary.set_scene(opt.scene_path);
  summary.set_precision_warning(precision_warning(*solver));
  if (!summary.precision_warning().empty()) spdlog::warn("{}", summary.precision_warning());
  const double interval = output_interval(scene, solver->dt());
  const double vtk_every = scene.outputs().vtk_interval();
  const double ckp_every = scene.outputs().checkpoint_interval();
  double next_vtk = solver->time(), next_ckp = solver->time() + ckp_every;
  int vtk_index = 0;
  BodyWrench total;
  const double t_start = solver->time();
  Progress progress{!opt.quiet && isatty(STDERR_FILENO) != 0};
  const auto t0 = Clock::now();
  try {
    while (solver->time() < scene.duration() - 0.5 * solver->dt()) {
      if (vtk_every > 0 && solver->time() >= next_vtk - 0.5 * solver->dt()) {
        char name[64];
        std::snprintf(name, sizeof name, "particles_%05d.vtk", vtk_index++);
        fs::create_directories(dir + "vtk");
        write_particles_vtk(dir + "vtk/" + name, solver->snapshot(), solver->time());
        next_vtk += vtk_every;
      }
      const double step = std::min(interval, std::max(solver->dt(), std::round((scene.duration() - solver->time()) / solver->dt()) * solver->dt()));
      const IntervalResult r = solver->advance(step, motion);
      total.force += r.mean[0].force * step;
      total.moment += r.mean[0].moment * step;
      write_wrench_row(wrench, solver->time(), r.mean);
      write_energy_row(energy, solver->time(), solver->ledger(motion));
      write_probe_rows(probes, solver->time(), solver->snapshot());
      if (ckp_every > 0 && solver->time() >= next_ckp - 0.5 * solver->dt()) {
        std::ofstream out(dir + "checkpoint.bin", std::ios::binary);
        solver->checkpoint(out);
        next_ckp += ckp_every;
      }
      progress.show(*solver, scene.duration(), t0);
    }
  } catch (const GuardError& e) {
    if (progress.enabled) std::fputc('\n', stderr);
    const std::string dump = dir + "guard-dump.csv";
    write_state_dump(dump, solver->snapshot());
    GuardEvent* ev = summary.add_guard_events();
    *ev = e.event();
    ev->set_dump(dump);
    const double span = std::max(solver->time() - t_start, 1e-300);
    fill_summary(&summary, *solver, solver->ledger(motion), seconds_since(t0),
                 {total.force * (1 / span), total.moment * (1 / span)});
    summary.set_completed(false);
    write_summary(dir + "summary.json", summary);
    spdlog::error("{}; state dumped to {}", e.what(), dump);
    if (!summary.ledger_warning().empty()) spdlog::warn("{}", summary.ledger_warning());
    return 3;
  }
  if (progress.enabled) std::fputc('\n', stderr);
  const double wall = seconds_since(t0);
  const double span = std::max(solver->time() - t_start, 1e-300);
  fill_summary(&summary, *solver, solver->ledger(motion), wall,
               {total.force * (1 / span), total.moment * (1 / span)});
  summary.set_completed(true);
  {
    std::ofstream out(dir + "checkpoint.bin", std::ios::binary);
    solver->checkpoint(out);
  }
  write_summary(dir + "summary.json", summary);
  if (!summary.ledger_warning().empty()) spdlog::warn("{}", summary.ledger_warning());
  spdlog::info("done: {} steps in {:.3g} s ({:.3g} particle-steps/s); results in {}",
               solver->steps(), wall, summary.particle_steps_per_second(), opt.out_dir);
  return 0;
}

}  // namespace

int run_scene(const RunOptions& opt) {
  try {
    parse_backend(opt.backend);
  } catch (const std::invalid_argument& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  try {
    Scene scene = load_scene_file(opt.scene_path);
    if (opt.allow_unsafe_step) scene.mutable_time_step()->set_allow_unsafe(true);
    return run_loaded(opt, scene);
  } catch (const SceneError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}

}  // namespace pdsim
