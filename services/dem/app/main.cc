// pdsim-dem: the particle solver's command line.
//   pdsim-dem run SCENE.pbtxt --out DIR [--backend auto|cpu|cuda] [--restart CHECKPOINT]
//                                       [--allow-unsafe-step] [--force] [--quiet] [--progress]
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "dem/app/run_command.h"

namespace {

constexpr const char* kUsage =
    "usage: pdsim-dem run SCENE.pbtxt --out DIR [--backend auto|cpu|cuda] [--restart CHECKPOINT]\n"
    "                 [--allow-unsafe-step] [--force] [--quiet] [--progress]\n";

int usage_error(const std::string& what) {
  std::fprintf(stderr, "pdsim-dem: %s\n%s", what.c_str(), kUsage);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  if (std::strcmp(argv[1], "run") != 0) return usage_error(std::string("unknown command `") + argv[1] + "`");
  pdsim::RunOptions opt;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* flag) -> const char* {
      if (i + 1 >= argc) return nullptr;
      (void)flag;
      return argv[++i];
    };
    if (a == "--out" || a == "--backend" || a == "--restart") {
      const char* v = value(a.c_str());
      if (!v) return usage_error(a + " needs a value");
      (a == "--out" ? opt.out_dir : a == "--backend" ? opt.backend : opt.restart) = v;
    } else if (a == "--quiet") {
      opt.quiet = true;
    } else if (a == "--progress") {
      opt.progress = true;
    } else if (a == "--allow-unsafe-step") {
      opt.allow_unsafe_step = true;
    } else if (a == "--force") {
      opt.force = true;
    } else if (!a.empty() && a[0] == '-') {
      return usage_error("unknown flag `" + a + "`");
    } else if (opt.scene_path.empty()) {
      opt.scene_path = a;
    } else {
      return usage_error("unexpected argument `" + a + "`");
    }
  }
  if (opt.scene_path.empty()) return usage_error("missing the scene file");
  if (opt.out_dir.empty()) return usage_error("missing --out DIR (where the results go)");
  if (opt.quiet) spdlog::set_level(spdlog::level::warn);
  return pdsim::run_scene(opt);
}
