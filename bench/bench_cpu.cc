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
#include <sstream>
#include <string>
#include <vector>

#include "bench/liggghts_export.h"
#include "bench/pmb_cylinder_scaled.h"
#include "dem/core/motion.h"
#include "dem/core/solver.h"

namespace {

std::vector<int> parse_list(const std::string& s) {
  std::vector<int> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(std::atoi(item.c_str()));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes{1000, 10000, 100000};
  int steps = 2000, warmup = 2000;
  std::string tangential = "COULOMB", liggghts_dir;
  pdsim::SolverOptions options;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--particles") sizes = parse_list(v);
    else if (a == "--steps") steps = std::atoi(v.c_str());
    else if (a == "--warmup") warmup = std::atoi(v.c_str());
    else if (a == "--tangential") tangential = v;
    else if (a == "--liggghts-dir") liggghts_dir = v;
    else if (a == "--resort") options.resort_every = std::atoi(v.c_str());
    else { std::fprintf(stderr, "pdsim-bench-cpu: unknown flag %s\n", a.c_str()); return 2; }
  }
  if (options.resort_every < 0) {
    std::fprintf(stderr, "pdsim-bench-cpu: --resort %d: give 0 (the backend's own) or a positive number of steps\n",
                 options.resort_every);
    return 2;
  }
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
