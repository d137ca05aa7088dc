// CUDA throughput and latency on the PMB cylinder scaled to N particles, the card's copy
// bandwidth measured in the same run, and a batch of independent scenes (not a test: numbers
// go into docs/PERFORMANCE.md with the card named). Usage:
//   pdsim-bench-cuda [--particles 1000,10000,...] [--steps 2000] [--precision FLOAT|DOUBLE]
//                    [--batch 64x10000] [--settle-max 100000] [--cpu] [--lanes 1,4]
//                    [--paths auto,graph] [--laws scene,generic] [--booking aside,last]
//                    [--resort 0,100] [--warmup 4000]
// (--laws generic: the one force kernel that reads the contact laws at run time, next to the
// kernels compiled for the scene's laws; --booking last: a one-scene persistent step booked by
// its last force block instead of a block of its own during the next; --resort: steps between
// re-sorts of the storage by cell, 0 for the backend's own (SolverOptions::resort_every; the
// batch runs at the first value);
// PDSIM_CUDA_PHASE_CLOCK=1 prints the persistent kernel's
// split per step on stderr as each solver closes, at a small cost to the time measured)
// N up to --settle-max start from a bed settled on the GPU (or read from $PDSIM_BENCH_BED_DIR);
// larger N from the packer's lattice after a 2000-step collapse (a bed in flight: fewer contacts
// per grain). --warmup sets the untimed steps before the timed ones (default 200 from a settled
// bed, 2000 in flight): with $PDSIM_BENCH_MOTION_PHASE it times the windows that
// bench/run_cpu_vs_liggghts.sh times the CPU backend and LIGGGHTS in.
#include <cuda_runtime_api.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench_args.h"
#include "bench/pmb_cylinder_scaled.h"
#include "dem/core/motion.h"
#include "dem/core/solver.h"

namespace {

using Clock = std::chrono::steady_clock;

std::vector<std::string> parse_words(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(item);
  return out;
}

// --batch SCENESxPARTICLES (0x0: no batch).
bool parse_batch(const std::string& v, int* scenes, int* particles) {
  const size_t x = v.find('x');
  if (x == std::string::npos) {
    std::fprintf(stderr, "pdsim-bench-cuda: --batch '%s': give SCENESxPARTICLES, e.g. 64x10000 (0x0: no batch)\n", v.c_str());
    return false;
  }
  const std::string label = "--batch (in '" + v + "')";
  return pdsim::bench::parse_count("pdsim-bench-cuda", label, v.substr(0, x), 0, "the batch's scenes", scenes) &&
         pdsim::bench::parse_count("pdsim-bench-cuda", label, v.substr(x + 1), 0, "each batch scene's particles",
                                   particles);
}

// Device-to-device copy bandwidth, GB/s (read + write counted), best of 10 copies of 1 GiB.
double copy_bandwidth() {
  const size_t bytes = size_t(1) << 30;
  void *a = nullptr, *b = nullptr;
  if (cudaMalloc(&a, bytes) != cudaSuccess || cudaMalloc(&b, bytes) != cudaSuccess) return 0;
  cudaEvent_t e0, e1;
  cudaEventCreate(&e0);
  cudaEventCreate(&e1);
  float best = 1e30f;
  for (int k = 0; k < 10; ++k) {
    cudaEventRecord(e0);
    cudaMemcpy(b, a, bytes, cudaMemcpyDeviceToDevice);
    cudaEventRecord(e1);
    cudaEventSynchronize(e1);
    float ms = 0;
    cudaEventElapsedTime(&ms, e0, e1);
    best = std::min(best, ms);
  }
  cudaFree(a);
  cudaFree(b);
  return 2.0 * static_cast<double>(bytes) / (best * 1e-3) / 1e9;
}

pdsim::Scene scene_for(int n, const std::string& precision, int settle_max, pdsim::Backend backend) {
  pdsim::bench::CylinderCase c;
  c.particles = n;
  c.backend = backend;
  pdsim::Scene s = n <= settle_max ? pdsim::bench::pmb_cylinder_scene(c)
                                   : pdsim::bench::pmb_cylinder_unsettled(c);
  s.set_precision(precision == "FLOAT" ? pdsim::FLOAT : pdsim::DOUBLE);
  return s;
}

double time_steps(pdsim::ParticleSolver& solver, const pdsim::KinematicsSource& motion, int steps) {
  const auto t0 = Clock::now();
  solver.advance(steps * solver.dt(), motion);
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Untimed steps before the timed ones: `warmup` where given (>= 0), else enough to reach the steady
// launch sequence from a settled bed, or an unsettled bed's lattice collapse.
int warmup_steps(int warmup, bool settled) { return warmup >= 0 ? warmup : settled ? 200 : 2000; }

// Seconds for `steps` CUDA steps after `warmup` steps.
double cuda_wall(const pdsim::Scene& scene, int steps, int warmup, int resort_every) {
  pdsim::SolverOptions o;
  o.backend = pdsim::Backend::kCuda;
  o.resort_every = resort_every;
  auto solver = pdsim::ParticleSolver::create(scene, o);
  const pdsim::PrescribedMotion motion(scene);
  time_steps(*solver, motion, warmup);
  return time_steps(*solver, motion, steps);
}

// Particle-steps per second of the CPU backend on the same scene (all host threads).
double cpu_rate(const pdsim::Scene& scene, int n, int steps, int warmup) {
  auto host = pdsim::ParticleSolver::create(scene);
  const pdsim::PrescribedMotion motion(scene);
  time_steps(*host, motion, warmup);
  return static_cast<double>(n) * steps / time_steps(*host, motion, steps);
}

// Bytes a particle-step must move across DRAM, the traffic model of docs/PERFORMANCE.md (float,
// COULOMB, no rebuild): 204 with the drift inside the forces (the engine's default), 290 with
// PDSIM_CUDA_DRIFT_IN_FORCES=0. PDSIM_BYTES=B overrides it; double is not modelled (0).
double model_bytes(const std::string& precision) {
  if (const char* b = std::getenv("PDSIM_BYTES")) return std::atof(b);
  if (precision != "FLOAT") return 0;
  const char* drift = std::getenv("PDSIM_CUDA_DRIFT_IN_FORCES");
  return drift && std::string(drift) == "0" ? 290 : 204;
}

}  // namespace

int run_bench(int argc, char** argv) {
  std::vector<int> sizes{1000, 10000, 100000, 1000000};
  int steps = 2000, settle_max = 100000, batch = 64, batch_n = 10000, warmup = -1;
  std::string precision = "FLOAT";
  bool cpu = false;
  std::vector<int> lanes{0};  // threads per particle to try (PDSIM_CUDA_LANES); 0: the backend's choice
  // auto: the persistent kernel where the scene fits on the card at once, else graphs;
  // graph: graphs only (PDSIM_CUDA_PERSISTENT=0)
  std::vector<std::string> paths{"auto"};
  std::vector<std::string> laws{"scene"};  // scene: kernels compiled for its laws; generic: PDSIM_CUDA_GENERIC_LAWS=1
  // aside: a block of its own books each persistent step during the next; last: the last force
  // block books it (PDSIM_CUDA_BOOK_ASIDE=0)
  std::vector<std::string> bookings{"aside"};
  std::vector<int> resorts{0};  // steps between re-sorts; 0: the backend's own
  const char* me = "pdsim-bench-cuda";
  using pdsim::bench::parse_count;
  using pdsim::bench::parse_counts;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--cpu") { cpu = true; continue; }
    static const std::set<std::string> valued = {"--particles", "--steps", "--precision", "--settle-max", "--batch",
                                                 "--lanes", "--paths", "--laws", "--booking", "--resort", "--warmup"};
    if (!valued.count(a)) { std::fprintf(stderr, "%s: unknown flag %s\n", me, a.c_str()); return 2; }
    if (i + 1 == argc) { std::fprintf(stderr, "%s: %s needs a value\n", me, a.c_str()); return 2; }
    const std::string v = argv[++i];
    bool ok = true;
    if (a == "--particles") ok = parse_counts(me, a, v, 1, "each scene's particles", &sizes);
    else if (a == "--steps") ok = parse_count(me, a, v, 1, "the timed steps", &steps);
    else if (a == "--precision") {
      precision = v;
      if (v != "FLOAT" && v != "DOUBLE") {
        std::fprintf(stderr, "%s: --precision '%s': give FLOAT or DOUBLE\n", me, v.c_str());
        return 2;
      }
    }
    else if (a == "--settle-max") ok = parse_count(me, a, v, 0, "the largest N to settle", &settle_max);
    else if (a == "--batch") ok = parse_batch(v, &batch, &batch_n);
    else if (a == "--lanes") ok = parse_counts(me, a, v, 0, "threads per particle (0: the backend's choice)", &lanes);
    else if (a == "--paths") paths = parse_words(v);
    else if (a == "--laws") laws = parse_words(v);
    else if (a == "--booking") bookings = parse_words(v);
    else if (a == "--resort") ok = parse_counts(me, a, v, 0, "the steps between re-sorts (0: the backend's own)", &resorts);
    else if (a == "--warmup") ok = parse_count(me, a, v, 0, "the untimed steps", &warmup);
    if (!ok) return 2;
  }
  std::string card;
  if (!pdsim::cuda_device_present(&card)) { std::fprintf(stderr, "pdsim-bench-cuda: %s\n", card.c_str()); return 2; }
  const double bw = copy_bandwidth();
  std::printf("# card: %s; copy bandwidth %.0f GB/s (D2D, read + write)\n", card.c_str(), bw);
  std::printf("# PMB cylinder scaled, LSD + COULOMB, %s\n", precision.c_str());
  std::printf("%9s %5s %6s %7s %7s %6s %8s %10s %14s %12s %10s %10s\n", "N", "lanes", "path", "laws", "booking", "resort", "bed", "us/step", "particle-steps/s",
              "B/particle-step", "of copy BW", "cpu ratio");
  for (int n : sizes) {
    const pdsim::Scene scene = scene_for(n, precision, settle_max, pdsim::Backend::kCuda);
    const bool settled = n <= settle_max;
    const int untimed = warmup_steps(warmup, settled);
    for (int lane_count : lanes) for (const std::string& path : paths) for (const std::string& law : laws)
    for (const std::string& booking : bookings) for (int resort : resorts) {
      if (path != "auto" && path != "graph") {
        std::fprintf(stderr, "pdsim-bench-cuda: --paths %s: each path is auto or graph\n", path.c_str());
        return 2;
      }
      if (law != "scene" && law != "generic") {
        std::fprintf(stderr, "pdsim-bench-cuda: --laws %s: each is scene or generic\n", law.c_str());
        return 2;
      }
      if (booking != "aside" && booking != "last") {
        std::fprintf(stderr, "pdsim-bench-cuda: --booking %s: each is aside or last\n", booking.c_str());
        return 2;
      }
      setenv("PDSIM_CUDA_BOOK_ASIDE", booking == "aside" ? "1" : "0", 1);
      setenv("PDSIM_CUDA_PERSISTENT", path == "graph" ? "0" : "1", 1);
      setenv("PDSIM_CUDA_GENERIC_LAWS", law == "generic" ? "1" : "0", 1);
      if (lane_count > 0) setenv("PDSIM_CUDA_LANES", std::to_string(lane_count).c_str(), 1);
      else unsetenv("PDSIM_CUDA_LANES");
      const double rate = static_cast<double>(n) * steps / cuda_wall(scene, steps, untimed, resort);
      const bool compare = cpu && n <= 100000 && lane_count == lanes.front() && path == paths.front() &&
                           law == laws.front() && booking == bookings.front() && resort == resorts.front();
      const double ratio = compare ? rate / cpu_rate(scene, n, std::max(50, steps / 20), untimed) : 0;
      const double bytes = model_bytes(precision);
      std::printf("%9d %5s %6s %7s %7s %6s %8s %10.2f %14.4g %12.0f %9.1f%% %10.3g\n", n,
                  lane_count > 0 ? std::to_string(lane_count).c_str() : "auto", path.c_str(), law.c_str(), booking.c_str(),
                  resort > 0 ? std::to_string(resort).c_str() : "auto", settled ? "settled" : "flight",
                  1e6 * n / rate, rate, bytes, bytes > 0 ? 100 * bytes * rate / (bw * 1e9) : 0.0, ratio);
      std::fflush(stdout);
    }
  }
  unsetenv("PDSIM_CUDA_LANES");
  unsetenv("PDSIM_CUDA_PERSISTENT");
  unsetenv("PDSIM_CUDA_GENERIC_LAWS");
  unsetenv("PDSIM_CUDA_BOOK_ASIDE");
  if (batch > 0) {
    std::vector<pdsim::Scene> scenes(static_cast<size_t>(batch), scene_for(batch_n, precision, settle_max, pdsim::Backend::kCuda));
    pdsim::SolverOptions o;
    o.backend = pdsim::Backend::kCuda;
    o.resort_every = resorts.front();
    auto b = pdsim::SolverBatch::create(scenes, o);
    std::vector<pdsim::PrescribedMotion> motions;
    for (const auto& s : scenes) motions.emplace_back(s);
    std::vector<const pdsim::KinematicsSource*> kin;
    for (const auto& m : motions) kin.push_back(&m);
    const double dt = pdsim::ParticleSolver::create(scenes[0])->dt();
    b->advance(warmup_steps(warmup, batch_n <= settle_max) * dt, kin);
    const auto t0 = Clock::now();
    b->advance(steps * dt, kin);
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf("batch %d x %d: %.2f us/step, %.4g particle-steps/s\n", batch, batch_n,
                1e6 * wall / steps, static_cast<double>(batch) * batch_n * steps / wall);
  }
  return 0;
}

int main(int argc, char** argv) { return pdsim::bench::run_guarded("pdsim-bench-cuda", run_bench, argc, argv); }
