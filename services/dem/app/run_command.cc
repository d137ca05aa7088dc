#include "dem/app/run_command.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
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
#include "dem/core/time_step.h"
#include "dem/scene/scene_io.h"
#include "dem/scene/value_range.h"
#include "files/atomic_file.h"
#include "files/run_directory.h"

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

// The motion's progress on stderr: on a terminal one line rewritten each second; asked for
// (--progress) elsewhere, a line every 10 s, which a log keeps readable.
struct Progress {
  bool enabled;
  bool terminal;
  Clock::time_point last = Clock::now();
  // `last_line`: the motion's end, shown whatever the interval.
  void show(const ParticleSolver& s, double t_start, double duration, Clock::time_point t0,
            bool last_line = false) {
    if (!enabled || (!last_line && seconds_since(last) < (terminal ? 1.0 : 10.0))) return;
    last = Clock::now();
    // The last step may end past the duration (whole steps): no share past 100%, no time left.
    const double wall = seconds_since(t0), done = s.time() - t_start, left = std::max(0.0, duration - s.time());
    const double eta = done > 0 ? wall * left / done : 0;
    std::fprintf(stderr, "%s  t = %.4g / %.4g s  %5.1f%%  steps %llu  %.3g particle-steps/s  ETA %.0f s%s",
                 terminal ? "\r" : "", s.time(), duration, std::min(100.0, 100 * s.time() / duration),
                 static_cast<unsigned long long>(s.steps()),
                 static_cast<double>(s.steps()) * static_cast<double>(s.particle_count()) / wall, eta,
                 terminal ? "   " : "\n");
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

// Snapshots beyond this many are a vtk_interval far below the step, not a movie.
constexpr double kMaxSnapshots = 1e5;

// Before anything is written: a run of no step, of an absurd number of steps, or that would
// write a snapshot file every few steps, is refused with its numbers.
void check_run_length(const Scene& scene, const ParticleSolver& solver, bool restarted) {
  const double dt = solver.dt(), motion = scene.duration() - solver.time();
  const double settling = restarted ? 0 : settling_time_limit(scene);
  const double steps = std::round(settling / dt) + std::round(motion / dt);
  const std::string made_of =
      restarted ? "from the checkpoint's t = " + number_text(solver.time()) + " s to the duration"
      : settling > 0 ? number_text(settling) + " s of settling and " + number_text(motion) + " s of motion"
                     : number_text(motion) + " s of motion";
  check_step_count(steps, dt, scene, "duration", number_text(scene.duration()), made_of);
  const double every = scene.outputs().vtk_interval();
  if (every > 0 && motion / std::max(every, dt) > kMaxSnapshots)
    throw SceneError("field `outputs.vtk_interval` = " + number_text(every) + ": the run would write " +
                     rounded_text(motion / std::max(every, dt), 3) + " VTK snapshots, more than " +
                     number_text(kMaxSnapshots) + "; give a longer interval (at least " +
                     rounded_text(motion / kMaxSnapshots, 3) + " s), or 0 for none");
}

// What `pdsim-dem run` writes into --out: a directory holding any of these holds another run.
const std::vector<std::string> kResults = {"summary.json", "checkpoint.bin", "wrench.csv", "energy.csv",
                                           "particles.csv", "cavity.vtk", "vtk", "guard-dump.csv",
                                           "run.json", "windows.csv"};

// --restart: the checkpoint is checked whole before the solver takes it (dem/core/checkpoint.h).
void restart_from(ParticleSolver& solver, const std::string& path) {
  if (!fs::is_regular_file(path)) throw SceneError("--restart " + path + ": not a checkpoint file (no such file, or not a file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError("--restart " + path + ": cannot read the checkpoint file");
  try {
    solver.restore(in);
    if (in.peek() != std::char_traits<char>::eof())
      throw BadFileError("checkpoint", "bytes follow the end of the checkpoint: the file is corrupt");
  } catch (const BadFileError& e) {
    throw e.in(path);
  }
}

void write_checkpoint_file(const std::string& path, const ParticleSolver& solver) {
  write_file_atomically(path, [&](std::ostream& out) { solver.checkpoint(out); });
}

int run_loaded(const RunOptions& opt, const Scene& scene) {
  SolverOptions options;
  options.backend = parse_backend(opt.backend);
  std::unique_ptr<ParticleSolver> solver = ParticleSolver::create(scene, options);
  spdlog::info("backend {}", backend_description(solver->backend_name(), options.backend));
  const PrescribedMotion motion(scene);
  const std::string dir = opt.out_dir + "/";
  spdlog::info("scene `{}`: {} particles, backend {} ({}), dt = {:.4g} s ({})", scene.name(),
               solver->particle_count(), solver->backend_name(), solver->precision_name(),
               solver->dt(), solver->time_step().reason);
  if (!opt.restart.empty()) {
    restart_from(*solver, opt.restart);
    spdlog::info("restarted from {} at t = {:.6g} s", opt.restart, solver->time());
  }
  check_run_length(scene, *solver, !opt.restart.empty());
  // One run at a time in --out, and none over another run's results unless --force.
  const RunDirectoryLock lock(opt.out_dir);
  refuse_previous_results(opt.out_dir, kResults, opt.force, "give another --out, or --force to replace them");
  RunSummary summary;
  summary.set_scene(opt.scene_path);
  summary.set_precision_warning(precision_warning(*solver));
  if (!summary.precision_warning().empty()) spdlog::warn("{}", summary.precision_warning());
  BodyWrench total;
  const double t_start = solver->time();  // settling ends with the clock back there
  const bool terminal = isatty(STDERR_FILENO) != 0;
  Progress progress{opt.progress || (!opt.quiet && terminal), terminal};
  auto t0 = Clock::now();
  bool settling = false;  // a guard then stops the run as one during the motion does
  // The summary of a run that stopped early: what it did up to the stop, and why.
  const auto stopped = [&](const std::string& why) {
    const double span = std::max(solver->time() - t_start, 1e-300);
    fill_summary(&summary, *solver, solver->ledger(motion), seconds_since(t0),
                 {total.force * (1 / span), total.moment * (1 / span)});
    summary.set_completed(false);
    summary.set_stopped_because(why);
  };
  try {
    if (opt.restart.empty()) {
      settling = true;
      if (settling_time_limit(scene) > 0)
        spdlog::info("settling the packing: up to {:.4g} s of simulated time before the motion",
                     settling_time_limit(scene));
      const double settled = settle_packing(*solver, scene);
      settling = false;
      if (settled > 0) spdlog::info("settled for {:.4g} s before the motion starts", settled);
      t0 = Clock::now();
    }
    write_cavities_vtk(dir + "cavity.vtk", solver->setup());
    CsvWriter wrench(dir + "wrench.csv", wrench_header(scene.body_size()));
    CsvWriter energy(dir + "energy.csv", energy_header());
    CsvWriter probes(dir + "particles.csv", probe_header());
    const double interval = output_interval(scene, solver->dt());
    const double vtk_every = scene.outputs().vtk_interval();
    const double ckp_every = scene.outputs().checkpoint_interval();
    double next_vtk = solver->time(), next_ckp = solver->time() + ckp_every;
    int vtk_index = 0;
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
        write_checkpoint_file(dir + "checkpoint.bin", *solver);  // the last one stays until this is whole
        next_ckp += ckp_every;
      }
      progress.show(*solver, t_start, scene.duration(), t0);
    }
  } catch (const GuardError& e) {
    if (progress.enabled && progress.terminal) std::fputc('\n', stderr);
    const std::string dump = dir + "guard-dump.csv";
    GuardEvent* ev = summary.add_guard_events();
    *ev = e.event();
    ev->set_dump(dump);
    const std::string why = (settling ? "while settling the packing, before the motion: " : "") + ev->message();
    ev->set_message(why);
    spdlog::error("{}", why);
    stopped(why);
    try {
      write_state_dump(dump, solver->snapshot());
      write_summary(dir + "summary.json", summary);
    } catch (const FileWriteError& w) {
      spdlog::error("{}", w.what());
      return 2;
    }
    spdlog::error("state dumped to {}", dump);
    if (!summary.ledger_warning().empty()) spdlog::warn("{}", summary.ledger_warning());
    return 3;
  } catch (const FileWriteError& e) {
    // The first write that fails stops the run: what was written before it stays whole.
    if (progress.enabled && progress.terminal) std::fputc('\n', stderr);
    spdlog::error("{}; the run stopped at t = {:.6g} s", e.what(), solver->time());
    stopped(e.what());
    try {
      write_summary(dir + "summary.json", summary);
    } catch (const FileWriteError& again) {
      spdlog::error("{}", again.what());
    }
    return 2;
  }
  progress.show(*solver, t_start, scene.duration(), t0, true);
  if (progress.enabled && progress.terminal) std::fputc('\n', stderr);
  const double wall = seconds_since(t0);
  const double span = std::max(solver->time() - t_start, 1e-300);
  fill_summary(&summary, *solver, solver->ledger(motion), wall,
               {total.force * (1 / span), total.moment * (1 / span)});
  summary.set_completed(true);
  write_checkpoint_file(dir + "checkpoint.bin", *solver);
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
