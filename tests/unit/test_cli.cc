// The command line of pdsim-dem: every bad flag or file gets a message that names it and says
// what to do, with exit code 2; a guard stop exits 3 with the state dumped; a run writes its
// files; --restart continues a run bit for bit.
#include <gtest/gtest.h>

#include "dem/core/solver.h"
#include "process/spawn.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
const std::string kExe = PDSIM_BINARY_DIR "/services/dem/pdsim-dem";

struct Result {
  int code;
  std::string output;
};

// pdsim-dem with these arguments, its stdout and stderr captured in one file.
Result run_args(const std::vector<std::string>& args) {
  // One file per process: ctest runs these tests in parallel.
  const std::string out = fs::temp_directory_path() / ("pdsim-cli-" + std::to_string(getpid()) + ".txt");
  std::vector<std::string> argv{kExe};
  argv.insert(argv.end(), args.begin(), args.end());
  int status = -1;
  {
    const pdsim::process::UniqueFd file = pdsim::process::open_output_file(out);
    pdsim::process::SpawnOptions options;
    options.stdout_fd = options.stderr_fd = file.get();
    status = pdsim::process::run_to_end(argv, options, std::chrono::minutes(5));
  }
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
}

// The same with the arguments as one line, split at spaces (no quoting: every path here is
// free of spaces).
Result run(const std::string& line) {
  std::vector<std::string> args;
  std::istringstream words(line);
  for (std::string word; words >> word;) args.push_back(word);
  return run_args(args);
}

std::string write_scene(const std::string& name, const std::string& text) {
  const std::string path = fs::temp_directory_path() / (std::to_string(getpid()) + "-" + name);
  std::ofstream(path) << text;
  return path;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

// 27 grains with friction and Mindlin history in a shaken box.
std::string box_scene(double duration, const std::string& time_step = "") {
  return R"(
name: "cli-box"
material { name: "glass" density: 2500 youngs_modulus: 1e8 poisson_ratio: 0.25 }
interaction { material_a: "glass" material_b: "glass" restitution: 0.7 friction: 0.4 }
interaction { material_a: "glass" material_b: "wall" restitution: 0.7 friction: 0.4 }
contact { normal: HERTZ tangential: MINDLIN }
gravity { z: -9.81 }
body { name: "box" motion { translation { axis { z: 1 } amplitude: 0.002 frequency: 20 } }
       cavity { name: "b" box { half_extents { x: 0.01 y: 0.01 z: 0.01 } } } }
particles { name: "g" cavity: "b" material: "glass" radius: 0.002 count: 27 packing { seed: 3 }
            probes: [0, 13] }
)" + time_step + "\nduration: " + std::to_string(duration) + "\noutputs { interval: 0.002 }\n";
}

TEST(Cli, NoArgumentsPrintsUsage) {
  const Result r = run("");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("usage: pdsim-dem run SCENE.pbtxt --out DIR"), std::string::npos);
}

TEST(Cli, UnknownCommand) {
  const Result r = run("simulate x.pbtxt");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("pdsim-dem: unknown command `simulate`"), std::string::npos) << r.output;
}

TEST(Cli, UnknownFlag) {
  const Result r = run("run x.pbtxt --out /tmp/x --fast");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("pdsim-dem: unknown flag `--fast`"), std::string::npos) << r.output;
}

TEST(Cli, MissingOut) {
  const Result r = run("run x.pbtxt");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("missing --out DIR (where the results go)"), std::string::npos);
}

TEST(Cli, FlagWithoutValue) {
  const Result r = run("run x.pbtxt --out");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--out needs a value"), std::string::npos) << r.output;
}

TEST(Cli, UnknownBackend) {
  const Result r = run("run " PDSIM_SOURCE_DIR "/scenarios/hertz-steel-bead.pbtxt --out /tmp/x --backend gpu");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--backend gpu: unknown backend; use auto, cpu or cuda"), std::string::npos)
      << r.output;
}

// Where no card is present, asking for CUDA is refused with the reason and the way out.
TEST(Cli, CudaWithoutDeviceIsRefused) {
  std::string card;
  if (pdsim::cuda_device_present(&card)) GTEST_SKIP() << "a CUDA device is present: " << card;
  const Result r = run("run " PDSIM_SOURCE_DIR "/scenarios/hertz-steel-bead.pbtxt --out /tmp/x --backend cuda");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--backend cuda: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("run with --backend cpu (or auto)"), std::string::npos) << r.output;
}

TEST(Cli, MissingSceneFileIsNamed) {
  const Result r = run("run /nonexistent/scene.pbtxt --out /tmp/x");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("/nonexistent/scene.pbtxt"), std::string::npos) << r.output;
}

TEST(Cli, SyntaxErrorGivesLineAndColumn) {
  const std::string path = write_scene("cli-syntax.pbtxt", "name: \"x\"\nmaterial { name: \"a\" densty: 1 }\n");
  const Result r = run("run " + path + " --out /tmp/x");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(path + ":2:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("densty"), std::string::npos) << r.output;
}

TEST(Cli, UnsafeStepIsRefusedUnlessAllowed) {
  const std::string path = write_scene("cli-unsafe.pbtxt", box_scene(0.01, "time_step { fraction_of_contact: 0.5 }"));
  const std::string out = fs::temp_directory_path() / "pdsim-cli-unsafe";
  fs::remove_all(out);
  const Result r = run("run " + path + " --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("field `time_step`: dt ="), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("allow_unsafe: true"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out + "/summary.json")) << "nothing is written for a refused scene";
  const Result allowed = run("run " + path + " --out " + out + " --allow-unsafe-step --quiet");
  EXPECT_NE(allowed.code, 2) << allowed.output;
}

TEST(Cli, GuardStopExitsThreeAndDumpsTheState) {
  // A grain shot at a wall at 300 m/s: over guards.max_speed (100 m/s) at once.
  const std::string path = write_scene("cli-guard.pbtxt", R"(
name: "cli-guard"
material { name: "steel" density: 7850 youngs_modulus: 2.1e11 poisson_ratio: 0.3 }
interaction { material_a: "steel" material_b: "wall" restitution: 0.9 friction: 0 }
body { name: "b" motion { at_rest: true } cavity { name: "c" box { half_extents { x: 0.01 y: 0.01 z: 0.01 } } } }
particles { name: "p" cavity: "c" material: "steel" radius: 0.001
            explicit { position { x: 0 } velocity { x: 300 } } }
time_step { characteristic_speed: 1 }
duration: 0.001
)");
  const std::string out = fs::temp_directory_path() / "pdsim-cli-guard";
  fs::remove_all(out);
  const Result r = run("run " + path + " --out " + out + " --quiet");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("guard `speed` stopped the run at step 1"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out + "/guard-dump.csv"));
  const std::string summary = read(out + "/summary.json");
  EXPECT_NE(summary.find("\"completed\": false"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"guard\": \"speed\""), std::string::npos) << summary;
}

TEST(Cli, RunWritesItsFiles) {
  const std::string out = fs::temp_directory_path() / "pdsim-cli-bead";
  fs::remove_all(out);
  const Result r = run("run " PDSIM_SOURCE_DIR "/scenarios/hertz-steel-bead.pbtxt --out " + out + " --quiet");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"summary.json", "wrench.csv", "energy.csv", "particles.csv", "cavity.vtk", "checkpoint.bin"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  EXPECT_EQ(read(out + "/wrench.csv").substr(0, 20), "t,fx,fy,fz,mx,my,mz\n");
  EXPECT_NE(read(out + "/summary.json").find("\"completed\": true"), std::string::npos);
  // Its energy ledger closes (50 steps per contact): no warning, in the log or the summary.
  EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
  EXPECT_NE(read(out + "/summary.json").find("\"ledger_warning\": \"\""), std::string::npos);
}

// Progress lines asked for where stderr is no terminal (a log): one at the motion's end at least,
// with the simulated time, the share done, the particle-steps per second and the ETA; without
// --progress, none.
TEST(Cli, ProgressLinesWhenAskedFor) {
  const std::string out = fs::temp_directory_path() / "pdsim-cli-progress";
  fs::remove_all(out);
  const std::string run_line = "run " PDSIM_SOURCE_DIR "/scenarios/hertz-steel-bead.pbtxt --out " + out;
  const Result asked = run(run_line + " --progress");
  ASSERT_EQ(asked.code, 0) << asked.output;
  for (const char* part : {" / 3.2e-05 s  100.0%", "particle-steps/s", "ETA 0 s\n"})
    EXPECT_NE(asked.output.find(part), std::string::npos) << part << " missing from: " << asked.output;
  const Result plain = run(run_line + " --force");
  ASSERT_EQ(plain.code, 0) << plain.output;
  EXPECT_EQ(plain.output.find("ETA"), std::string::npos) << plain.output;
}

// The same bead at 10 steps per contact, the coarsest step the guard allows: the elastic bounce
// then misses its energy by 0.5%, and the run says so at its end, in the log and the summary.
TEST(Cli, LedgerThatDoesNotCloseIsAWarning) {
  std::string scene = read(PDSIM_SOURCE_DIR "/scenarios/hertz-steel-bead.pbtxt");
  const std::string given = "fraction_of_contact: 0.02";
  ASSERT_NE(scene.find(given), std::string::npos);
  scene.replace(scene.find(given), given.size(), "fraction_of_contact: 0.1");
  const std::string path = write_scene("cli-coarse-bead.pbtxt", scene);
  const std::string out = fs::temp_directory_path() / "pdsim-cli-coarse-bead";
  fs::remove_all(out);
  const Result r = run("run " + path + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;  // a warning, not a failure: the results are written
  const std::string warning = "[warning] the run's energy ledger: the energy balance misses by ";
  EXPECT_NE(r.output.find(warning), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("halve the time step (time_step.fraction_of_contact)"), std::string::npos) << r.output;
  const std::string summary = read(out + "/summary.json");
  EXPECT_NE(summary.find("\"ledger_warning\": \"the run's energy ledger: the energy balance misses by "),
            std::string::npos)
      << summary;
  const size_t at = summary.find("\"ledger_residual_share\": ");
  ASSERT_NE(at, std::string::npos) << summary;
  EXPECT_GT(std::atof(summary.c_str() + at + 25), 1e-3) << summary;
}

TEST(Cli, RestartContinuesBitForBit) {
  const std::string full = write_scene("cli-full.pbtxt", box_scene(0.04));
  const std::string half = write_scene("cli-half.pbtxt", box_scene(0.02));
  const std::string tmp = fs::temp_directory_path();
  for (const char* d : {"/pdsim-cli-full", "/pdsim-cli-half", "/pdsim-cli-rest"}) fs::remove_all(tmp + d);
  ASSERT_EQ(run("run " + full + " --out " + tmp + "/pdsim-cli-full --quiet").code, 0);
  ASSERT_EQ(run("run " + half + " --out " + tmp + "/pdsim-cli-half --quiet").code, 0);
  const Result r = run("run " + full + " --out " + tmp + "/pdsim-cli-rest --quiet --restart " + tmp +
                       "/pdsim-cli-half/checkpoint.bin");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(last_line(tmp + "/pdsim-cli-rest/particles.csv"), last_line(tmp + "/pdsim-cli-full/particles.csv"));
  EXPECT_EQ(last_line(tmp + "/pdsim-cli-rest/energy.csv"), last_line(tmp + "/pdsim-cli-full/energy.csv"));
  // A checkpoint of another scene is refused, naming the fix.
  const std::string other = write_scene("cli-other.pbtxt", box_scene(0.04, "time_step { fraction_of_contact: 0.01 }"));
  fs::remove_all(tmp + "/pdsim-cli-other");
  const Result refused = run("run " + other + " --out " + tmp + "/pdsim-cli-other --quiet --restart " + tmp +
                             "/pdsim-cli-half/checkpoint.bin");
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.output.find("restart from a checkpoint of the same scene file"), std::string::npos)
      << refused.output;
}

// ---- Runs refused before they start, and a guard while settling ------------------------------

// A directory read as a scene was an empty file, validated as one.
TEST(CliInputs, DirectoryAsSceneIsRefused) {
  const Result r = run("run " + fs::temp_directory_path().string() + " --out " +
                       (fs::temp_directory_path() / "pdsim-cli-dir").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("cannot read scene file `" + fs::temp_directory_path().string() +
                          "`: it is a directory; give a scene file"),
            std::string::npos)
      << r.output;
}

// 1e-7 s is less than one step: the run ended "done: 0 steps" with exit 0.
TEST(CliInputs, ZeroStepRunIsRefused) {
  std::string text = box_scene(0.01);
  text.replace(text.find("duration: 0.010000"), 18, "duration: 1e-7");
  const std::string path = write_scene("cli-zero.pbtxt", text);
  const std::string out = fs::temp_directory_path() / "pdsim-cli-zero";
  fs::remove_all(out);
  const Result r = run("run " + path + " --out " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("field `duration` = 1e-7: the run would take no step of dt = "), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("(1e-7 s of motion); make it at least one step long"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out)) << "nothing is written for a refused run";
}

// More steps than time_step.max_steps: refused with the count; raised, the run goes.
TEST(CliInputs, StepLimitIsNamedAndCanBeRaised) {
  const std::string capped = write_scene("cli-capped.pbtxt", box_scene(0.01, "time_step { max_steps: 100 }"));
  const std::string out = fs::temp_directory_path() / "pdsim-cli-capped";
  fs::remove_all(out);
  const Result r = run("run " + capped + " --out " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("field `duration` = 0.01: the run would take "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(0.01 s of motion), more than the limit of 100 steps; shorten the run, or raise "
                          "time_step.max_steps (0: 1e9) if it is meant to be that long"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
  const std::string raised = write_scene("cli-raised.pbtxt", box_scene(0.01, "time_step { max_steps: 100000 }"));
  EXPECT_EQ(run("run " + raised + " --out " + out + " --quiet").code, 0);
}

// A guard while the packing settles stops the run as one during the motion does: exit 3, the
// state dumped, the summary saying so (it exited 2 with neither).
TEST(CliInputs, GuardWhileSettlingExitsThreeAndDumpsTheState) {
  const std::string path = write_scene("cli-settle-guard.pbtxt", R"(
name: "cli-settle-guard"
material { name: "steel" density: 7850 youngs_modulus: 2.1e11 poisson_ratio: 0.3 }
interaction { material_a: "steel" material_b: "wall" restitution: 0.9 friction: 0 }
interaction { material_a: "steel" material_b: "steel" restitution: 0.9 friction: 0 }
body { name: "b" motion { translation { axis { z: 1 } amplitude: 0.001 frequency: 20 } }
       cavity { name: "c" box { half_extents { x: 0.01 y: 0.01 z: 0.01 } } } }
particles { name: "p" cavity: "c" material: "steel" radius: 0.001
            explicit { position { x: 0 } velocity { x: 300 } } explicit { position { x: 0.005 } }
            packing { settle: true settle_time: 0.001 } }
time_step { characteristic_speed: 1 }
duration: 0.001
)");
  const std::string out = fs::temp_directory_path() / "pdsim-cli-settle-guard";
  fs::remove_all(out);
  const Result r = run("run " + path + " --out " + out + " --quiet");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("while settling the packing, before the motion: guard `speed` stopped the run at step 1"),
            std::string::npos)
      << r.output;
  EXPECT_TRUE(fs::exists(out + "/guard-dump.csv"));
  const std::string summary = read(out + "/summary.json");
  EXPECT_NE(summary.find("\"completed\": false"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"message\": \"while settling the packing, before the motion: guard `speed`"),
            std::string::npos)
      << summary;
}

}  // namespace
