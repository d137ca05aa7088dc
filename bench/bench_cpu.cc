// CPU throughput on the PMB cylinder scaled to N particles (not a test: numbers go into
// docs/PERFORMANCE.md with the machine named). Usage:
//   pdsim-bench-cpu [--particles 1000,10000,100000] [--steps 2000] [--warmup 2000]
//                   [--tangential COULOMB|MINDLIN] [--liggghts-dir DIR] [--resort N]
// (--resort: steps between re-sorts of the storage by cell, SolverOptions::resort_every; 0, the
// default, for the backend's own, 100)
// With --liggghts-dir, the state at the start of the timed window is written there per N as a
// LIGGGHTS data file (bench/run_cpu_vs_liggghts.sh runs LIGGGHTS from it).
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "bench/bench_args.h"
#include "bench/liggghts_export.h"
#include "bench/pmb_cylinder_scaled.h"
#include "dem/core/motion.h"
#include "dem/core/solver.h"

namespace {

struct Flags {
  std::vector<int> sizes{1000, 10000, 100000};
  int steps = 2000, warmup = 2000;
  std::string tangential = "COULOMB", liggghts_dir;
  pdsim::SolverOptions options;
};

// The command line into *f; false (after saying which flag and value, and what to give) on bad input.
bool parse_flags(int argc, char** argv, Flags* f) {
  const char* me = "pdsim-bench-cpu";
  static const std::set<std::string> valued = {"--particles", "--steps",        "--warmup",
                                               "--tangential", "--liggghts-dir", "--resort"};
  for (int i = 1; i < argc; i += 2) {
    const std::string a = argv[i];
    if (!valued.count(a)) { std::fprintf(stderr, "%s: unknown flag %s\n", me, a.c_str()); return false; }
    if (i + 1 == argc) { std::fprintf(stderr, "%s: %s needs a value\n", me, a.c_str()); return false; }
    const std::string v = argv[i + 1];
    if (a == "--particles" && !pdsim::bench::parse_counts(me, a, v, 1, "each scene's particles", &f->sizes)) return false;
    if (a == "--steps" && !pdsim::bench::parse_count(me, a, v, 1, "the timed steps", &f->steps)) return false;
    if (a == "--warmup" && !pdsim::bench::parse_count(me, a, v, 0, "the untimed steps", &f->warmup)) return false;
    if (a == "--resort" && !pdsim::bench::parse_count(me, a, v, 0, "the steps between re-sorts (0: the backend's own)",
                                                      &f->options.resort_every))
      return false;
    if (a == "--liggghts-dir") f->liggghts_dir = v;
    if (a == "--tangential") {
      if (v != "COULOMB" && v != "MINDLIN") {
        std::fprintf(stderr, "%s: --tangential '%s': give COULOMB or MINDLIN\n", me, v.c_str());
        return false;
      }
      f->tangential = v;
    }
  }
  return true;
}

}  // namespace

int run_bench(int argc, char** argv) {
  Flags flags;
  if (!parse_flags(argc, argv, &flags)) return 2;
  const std::vector<int>& sizes = flags.sizes;
  const int steps = flags.steps, warmup = flags.warmup;
  const std::string &tangential = flags.tangential, &liggghts_dir = flags.liggghts_dir;
  const pdsim::SolverOptions& options = flags.options;
  std::printf("# pdsim CPU backend, PMB cylinder scaled, LSD + %s, %d threads, re-sorted every %llu steps\n",
              tangential.c_str(), omp_get_max_threads(),
              static_cast<unsigned long long>(pdsim::resort_interval(options, pdsim::Backend::kCpu)));
  std::printf("%10s %12s %14s %12s\n", "N", "us/step", "particle-steps/s", "dt (s)");
  for (int n : sizes) {
    pdsim::bench::CylinderCase c;
    c.particles = n;
    c.tangential = tangential;
    const pdsim::Scene scene = pdsim::bench::pmb_cylinder_scene(c);
    auto solver = pdsim::ParticleSolver::create(scene, options);
    const pdsim::PrescribedMotion motion(scene);
    const double dt = solver->dt();
    if (warmup > 0) solver->advance(warmup * dt, motion);  // let the lattice collapse into a bed
    if (!liggghts_dir.empty()) {
      std::filesystem::create_directories(liggghts_dir);
      pdsim::bench::write_liggghts_data(liggghts_dir + "/particles-" + std::to_string(n) + ".data",
                                        *solver, scene.material(0).density());
    }
    const auto t0 = std::chrono::steady_clock::now();
    solver->advance(steps * dt, motion);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%10d %12.2f %14.4g %12.4g\n", n, 1e6 * wall / steps,
                static_cast<double>(n) * steps / wall, dt);
    std::fflush(stdout);
  }
  return 0;
}

int main(int argc, char** argv) { return pdsim::bench::run_guarded("pdsim-bench-cpu", run_bench, argc, argv); }
