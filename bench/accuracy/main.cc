// pdsim-speed-vs-error: wall time against error for step size, precision, contact model and
// softened stiffness, on the Hertz impact, the PMB cylinder and a spinning disk's holes (the
// rotating frame). Writes OUT/speed_vs_error.csv and OUT/reference.csv; bench/accuracy/run.sh
// plots them. Usage:
//   pdsim-speed-vs-error [--backend auto|cpu|cuda] [--case hertz|pmb|rotating|all] [--out DIR]
//                        [--steps-per-contact 16,32,64,128,256] [--hertz-reference 1024]
//                        [--hertz-repeat 3] [--pmb-scene FILE] [--pmb-periods 1]
//                        [--pmb-settle 0.2] [--pmb-max-steps 1.5e6] [--pmb-noise 1|0]
//                        [--pmb-reference 0] [--pmb-models LSD-COULOMB,HERTZ-MINDLIN,...]
//                        [--rotating-scene FILE] [--rotating-holes 3] [--rotating-beads 200]
//                        [--rotating-periods 1] [--rotating-reference 256] [--rotating-noise 1|0]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

#include "bench/accuracy/backend_flag.h"
#include "bench/accuracy/sweep.h"
#include "bench/bench_args.h"
#include "dem/core/format.h"
#include "dem/scene/scene_io.h"

namespace {

using pdsim::accuracy::SweepOptions;

constexpr const char* kProgram = "pdsim-speed-vs-error";

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(item);
  return out;
}

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> out;
  for (const std::string& item : split(s)) out.push_back(std::stod(item));
  return out;
}

// bench::parse_count has said why on stderr; main only has to exit 2.
struct FlagRefused {};

int count(const std::string& flag, const std::string& value, int least, const char* what) {
  int v = 0;
  if (!pdsim::bench::parse_count(kProgram, flag, value, least, what, &v)) throw FlagRefused{};
  return v;
}

// --pmb-models: each a model the PMB sweep has.
std::vector<std::string> pmb_models(const std::string& value) {
  const std::vector<std::string> known{"LSD-COULOMB", "LSD-MINDLIN", "HERTZ-COULOMB", "HERTZ-MINDLIN"};
  std::vector<std::string> out = split(value);
  for (const std::string& m : out)
    if (std::find(known.begin(), known.end(), m) == known.end())
      throw std::invalid_argument("--pmb-models '" + value + "': '" + m +
                                  "' is not a model of the PMB sweep; give a comma-separated list of "
                                  "LSD-COULOMB, LSD-MINDLIN, HERTZ-COULOMB, HERTZ-MINDLIN");
  return out;
}

struct Flags {
  SweepOptions sweep;
  std::string which = "all";
};

// Throws std::invalid_argument for a bad flag or value.
Flags parse_flags(int argc, char** argv) {
  Flags f;
  f.sweep.out_dir = "speed-vs-error";
  f.sweep.pmb_scene = std::string(PDSIM_SOURCE_DIR) + "/scenarios/pmb-cylinder.pbtxt";
  f.sweep.rotating_scene = std::string(PDSIM_SOURCE_DIR) + "/bench/float/spinning-holes.pbtxt";
  for (int i = 1; i < argc; i += 2) {
    const std::string a = argv[i];
    if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
    const std::string v = argv[i + 1];
    SweepOptions& o = f.sweep;
    if (a == "--backend") o.solver.backend = pdsim::accuracy::backend_from_flag(v);
    else if (a == "--case") f.which = v;
    else if (a == "--out") o.out_dir = v;
    else if (a == "--steps-per-contact") o.steps_per_contact = parse_list(v);
    else if (a == "--hertz-reference") o.hertz_reference = std::stod(v);
    else if (a == "--hertz-repeat") o.hertz_repeat = std::stoi(v);
    else if (a == "--pmb-scene") o.pmb_scene = v;
    else if (a == "--pmb-periods") o.pmb_periods = std::stod(v);
    else if (a == "--pmb-settle") o.pmb_settle = std::stod(v);
    else if (a == "--pmb-max-steps") o.pmb_max_steps = std::stod(v);
    else if (a == "--pmb-noise") o.pmb_noise = v != "0";
    else if (a == "--pmb-reference") o.pmb_reference = std::stod(v);
    else if (a == "--pmb-models") o.pmb_models = pmb_models(v);
    else if (a == "--rotating-scene") o.rotating_scene = v;
    else if (a == "--rotating-holes") o.rotating_holes = count(a, v, 1, "the holes kept");
    else if (a == "--rotating-beads") o.rotating_beads = count(a, v, 1, "the beads per hole");
    else if (a == "--rotating-periods") o.rotating_periods = std::stod(v);
    else if (a == "--rotating-reference") o.rotating_reference = std::stod(v);
    else if (a == "--rotating-noise") o.rotating_noise = v != "0";
    else throw std::invalid_argument("unknown flag " + a);
  }
  if (f.which != "hertz" && f.which != "pmb" && f.which != "rotating" && f.which != "all")
    throw std::invalid_argument("--case " + f.which + ": use hertz, pmb, rotating or all");
  if (!(f.sweep.rotating_periods > 0))
    throw std::invalid_argument(pdsim::strf("--rotating-periods %g: give the window in periods of the vibration, > 0",
                                     f.sweep.rotating_periods));
  return f;
}

void append(pdsim::accuracy::SweepResult* all, pdsim::accuracy::SweepResult part) {
  all->rows.insert(all->rows.end(), part.rows.begin(), part.rows.end());
  all->references.insert(all->references.end(), part.references.begin(), part.references.end());
}

}  // namespace

int main(int argc, char** argv) {
  Flags f;
  try {
    f = parse_flags(argc, argv);
  } catch (const FlagRefused&) {
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdsim-speed-vs-error: %s\n", e.what());
    return 2;
  }
  const auto t0 = std::chrono::steady_clock::now();
  try {
    std::filesystem::create_directories(f.sweep.out_dir);
    pdsim::accuracy::SweepResult all;
    auto runs = [&](const char* which) { return f.which == which || f.which == "all"; };
    if (runs("hertz")) {
      std::fprintf(stderr, "Hertz impact (steel bead r 1.5 mm, rigid flat, 0.2 m/s, e 0.6)\n");
      append(&all, pdsim::accuracy::run_hertz_case(f.sweep));
    }
    if (runs("pmb")) {
      std::fprintf(stderr, "PMB cylinder (%s, %g periods excited)\n", f.sweep.pmb_scene.c_str(),
                   f.sweep.pmb_periods);
      append(&all, pdsim::accuracy::run_pmb_case(f.sweep));
    }
    if (runs("rotating")) {
      std::fprintf(stderr, "Spinning disk (%s: %d holes of %d beads, %g periods of the vibration)\n",
                   f.sweep.rotating_scene.c_str(), f.sweep.rotating_holes, f.sweep.rotating_beads,
                   f.sweep.rotating_periods);
      append(&all, pdsim::accuracy::run_rotating_case(f.sweep));
    }
    pdsim::accuracy::write_rows_csv(f.sweep.out_dir + "/speed_vs_error.csv", all.rows);
    pdsim::accuracy::write_references_csv(f.sweep.out_dir + "/reference.csv", all.references);
  } catch (const pdsim::SceneError& e) {
    std::fprintf(stderr, "pdsim-speed-vs-error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdsim-speed-vs-error: %s\n", e.what());
    return 2;
  }
  std::fprintf(stderr, "done in %.1f s; results in %s\n",
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
               f.sweep.out_dir.c_str());
  return 0;
}
