// Shared types of pdsim-speed-vs-error: one row per run (wall time, steps, measured quantities
// and their relative errors against a converged reference) and the reference rows.
#pragma once

#include <time.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "dem/core/solver.h"

namespace pdsim::accuracy {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Every quantity a case measures; a case leaves the others NaN (empty in the CSV). The rotating
// case's are the window's ledger entries (J) and its mean wrench: |F| and the moment about the
// spin axis.
enum Quantity {
  kFmax, kContactTime, kRestitution, kPower, kWrenchRms,
  kWallWork, kNormalDamping, kSlidingFriction, kTangentialDamping, kMeanForce, kAxialMoment,
  kQuantityCount
};
inline const char* quantity_name(int q) {
  static const char* names[] = {"fmax_N", "tc_s", "restitution", "power_W", "wrench_rms_N",
                                "wall_work_J", "normal_damping_J", "sliding_friction_J",
                                "tangential_damping_J", "mean_force_N", "axial_moment_Nm"};
  static_assert(sizeof names / sizeof names[0] == kQuantityCount);
  return names[q];
}

// Wall and CPU time since construction. CPU time is reported next to wall time because the
// machine may be shared: under load the wall time grows, the process' CPU time much less.
class Stopwatch {
 public:
  Stopwatch() : wall0_(std::chrono::steady_clock::now()), cpu0_(cpu_now()) {}
  double wall() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
  }
  double cpu() const { return cpu_now() - cpu0_; }

 private:
  static double cpu_now() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  }
  std::chrono::steady_clock::time_point wall0_;
  double cpu0_;
};

struct Values {
  std::array<double, kQuantityCount> q;
  Values() { q.fill(kNaN); }
};

// (x - ref) / ref per quantity; NaN where either is missing.
Values relative_difference(const Values& x, const Values& ref);
// The largest |relative error| over the quantities present (NaN if none).
double worst(const Values& err);

struct Row {
  std::string case_name, config, family;
  std::string role = "sweep";  // sweep | reference | seed2 | perturbed
  std::string backend, precision, normal, tangential;
  double young_scale = 1, lsd_stiffness = kNaN;  // lsd_stiffness only for LSD
  double steps_per_contact = 0, dt = 0;           // nominal 1/fraction, and the step used
  int seed = 0;                                   // PMB packing seed (0: none)
  double wall_s = kNaN, cpu_s = kNaN;
  uint64_t steps = 0;
  std::string status = "ok", reference;  // reference: the config the errors are against
  Values value, error;
};

// reference.csv: converged values, and differences between references (kind says which).
struct ReferenceRow {
  std::string kind;  // reference | closed_form | model_difference | seed_spread | perturbation_spread
  std::string case_name, config, versus, note;
  Values value, difference;  // difference: (config - versus) / versus
};

struct SweepOptions {
  SolverOptions solver;
  std::vector<double> steps_per_contact{16, 32, 64, 128, 256};
  double hertz_reference = 1024;  // steps per contact of the impact's converged references
  int hertz_repeat = 3;           // best wall time of this many identical impacts
  std::string pmb_scene;          // scenarios/pmb-cylinder.pbtxt
  double pmb_periods = 1;         // excited window, in periods of the motion
  double pmb_settle = 0.2;        // s, the scenario's settling (once per seed, cached)
  double pmb_max_steps = 1.5e6;   // runs needing more steps are skipped (cost cap)
  bool pmb_noise = true;          // second seed and a perturbed bed
  double pmb_reference = 0;       // steps per contact of the references (0: the finest that fits)
  std::vector<std::string> pmb_models;  // only these (LSD-COULOMB, HERTZ-MINDLIN, ...); empty: all
  std::string rotating_scene;     // bench/float/spinning-holes.pbtxt
  int rotating_holes = 3;         // the scene's first holes kept
  int rotating_beads = 200;       // per hole
  double rotating_periods = 1;    // window, in periods of the torsional vibration
  double rotating_reference = 256;  // steps per contact of the converged reference
  bool rotating_noise = true;     // the reference from a bed moved by 1 nm
  std::string out_dir;
};

struct SweepResult {
  std::vector<Row> rows;
  std::vector<ReferenceRow> references;
};

SweepResult run_hertz_case(const SweepOptions& options);
SweepResult run_pmb_case(const SweepOptions& options);
SweepResult run_rotating_case(const SweepOptions& options);

// What both bed cases share: every grain moved by `by` (m) in a fixed pseudo-random direction
// (the spread a step change alone can cause, by chaos), and the step nearest `dt` that divides
// `interval` into whole steps.
std::vector<V3d> perturbed_bed(std::vector<V3d> bed, double by);
double step_dividing(double interval, double dt);
// a's values and their difference from b's, as a reference.csv row of a's case.
ReferenceRow compare(const std::string& kind, const Row& a, const Row& b, const std::string& note);

void write_rows_csv(const std::string& path, const std::vector<Row>& rows);
void write_references_csv(const std::string& path, const std::vector<ReferenceRow>& refs);

}  // namespace pdsim::accuracy
