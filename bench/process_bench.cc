// The tool as a user meets it (issue 11): the wall time of whole `holistic` processes,
// spawned and waited for, start-up and exit included. `holistic --version` is the
// start-up alone, /bin/true the machine's floor for a process; `infer` runs the default
// schedule on the bundled example and on rooms of 1, 4 and 17 objects with one person
// (built with the synth library, written once to a temporary folder). Each figure is
// the median of 15 processes. HOLISTIC_BENCH_BIN=/path/to/holistic times another build
// (e.g. an older one, for a before/after ratio in one run); HOLISTIC_BENCH_KEEP=DIR
// writes the scenes into DIR and keeps them (to profile one process by hand).
#include <benchmark/benchmark.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "scene/io.h"
#include "synth/builder.h"

extern char** environ;

namespace holistic {
namespace {

namespace fs = std::filesystem;

// Removed at exit, unless HOLISTIC_BENCH_KEEP names it.
struct WorkDir {
  const char* keep = std::getenv("HOLISTIC_BENCH_KEEP");
  fs::path path = keep && *keep ? fs::path(keep)
                                : fs::temp_directory_path() /
                                      ("holistic_process_bench_" + std::to_string(::getpid()));
  WorkDir() { fs::create_directories(path); }
  ~WorkDir() {
    if (keep && *keep) return;
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};
const fs::path& work_dir() {
  static const WorkDir dir;
  return dir.path;
}

// A room of `objects` objects and one person, its 3D state perturbed (what `holistic
// infer` starts from), as a document on disk.
std::string scene_file(int objects) {
  static std::map<int, std::string> made;
  auto it = made.find(objects);
  if (it != made.end()) return it->second;
  const Scene s = perturb_scene(make_random_scene(objects, 1, 3), {});
  if (static_cast<int>(s.objects.size()) != objects) throw std::runtime_error("the builder made another size");
  const std::string path = (work_dir() / ("objects_" + std::to_string(objects) + ".json")).string();
  write_scene_file(path, s);
  return made[objects] = path;
}

// Spawns argv (stdout and stderr to /dev/null) and waits; throws unless it exits 0.
void run_process(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int err = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (err != 0) throw std::runtime_error("cannot start " + args[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(args[0] + " " + (args.size() > 1 ? args[1] : "") + " failed");
}

void time_process(benchmark::State& st, const std::vector<std::string>& args) {
  try {
    run_process(args);  // once untimed: page cache warm, files exist
    for (auto _ : st) run_process(args);
  } catch (const std::exception& e) {
    st.SkipWithError(e.what());
  }
}

const char* holistic_bin() {
  const char* env = std::getenv("HOLISTIC_BENCH_BIN");
  return env && *env ? env : HOLISTIC_BIN;
}

void BM_True(benchmark::State& st) { time_process(st, {"/bin/true"}); }
void BM_Version(benchmark::State& st) { time_process(st, {holistic_bin(), "--version"}); }
void BM_Validate(benchmark::State& st) {
  time_process(st, {holistic_bin(), "validate", HOLISTIC_SOURCE_DIR "/examples/demo/scene.json"});
}
void BM_InferDemo(benchmark::State& st) {
  time_process(st, {holistic_bin(), "infer", HOLISTIC_SOURCE_DIR "/examples/demo/scene.json", "-o",
                    (work_dir() / "demo_out.json").string(), "-q"});
}
void BM_InferScene(benchmark::State& st) {
  const int objects = static_cast<int>(st.range(0));
  std::string in;
  try {
    in = scene_file(objects);
  } catch (const std::exception& e) {
    st.SkipWithError(e.what());
    return;
  }
  time_process(st, {holistic_bin(), "infer", in, "-o", (work_dir() / "out.json").string(), "-q"});
  st.SetLabel(std::to_string(objects) + " objects, 1 person");
}

#define HOLISTIC_PROCESS_BENCH(b) \
  BENCHMARK(b)->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(15)->ReportAggregatesOnly(true)
HOLISTIC_PROCESS_BENCH(BM_True);
HOLISTIC_PROCESS_BENCH(BM_Version);
HOLISTIC_PROCESS_BENCH(BM_Validate);
HOLISTIC_PROCESS_BENCH(BM_InferDemo);
HOLISTIC_PROCESS_BENCH(BM_InferScene)->Arg(1)->Arg(4)->Arg(17);

}  // namespace
}  // namespace holistic
