// `holistic run`: init and joint inference in one go (init/scene_init.h init_and_infer).
#include <cmath>
#include <fstream>
#include <iostream>

#include "commands.h"
#include "import_cli.h"
#include "init/scene_init.h"
#include "scene/io.h"

#ifndef HOLISTIC_VERSION
#define HOLISTIC_VERSION "0.0.0"
#endif

namespace holistic::cli {
namespace {

struct RunArgs {
  std::string input, output, config, init_output;
  std::shared_ptr<ImportArgs> import = std::make_shared<ImportArgs>();
  std::uint64_t seed = 1;
  bool seed_given = false;
  bool no_hoi = false, no_physics = false, quiet = false;
};

bool read_config(const std::string& path, InferOptions* o, std::string* why) {
  std::ifstream in(path);
  if (!in) {
    *why = path + ": cannot open the config file";
    return false;
  }
  try {
    o->update_from_json(nlohmann::json::parse(in));
  } catch (const nlohmann::json::parse_error& e) {
    *why = path + ": not JSON: " + e.what();
    return false;
  } catch (const std::runtime_error& e) {
    *why = path + ": " + e.what();
    return false;
  }
  return true;
}

int run_run(const RunArgs& a) {
  Scene obs;
  ImportReport imported;
  try {
    obs = load_observations(a.input, a.import.get(), a.output, &imported);
  } catch (const InputError& e) {
    std::cerr << "holistic run: " << e.what() << "\n";
    return kExitBadInput;
  }
  for (const std::string& w : imported.warnings) std::cerr << "warning: " << w << "\n";
  SceneInitOptions init_options;
  init_options.seed = a.seed;
  InferOptions infer_options;
  std::string why;
  if (!a.config.empty() && !read_config(a.config, &infer_options, &why)) {
    std::cerr << "holistic run: " << why << "\n";
    return kExitBadInput;
  }
  if (a.seed_given || a.config.empty()) infer_options.seed = a.seed;
  if (a.no_hoi) infer_options.use_hoi = false;
  if (a.no_physics) infer_options.use_physics = false;
  if (!infer_options.validate(&why) || !init_options.validate(&why)) {
    std::cerr << "holistic run: " << (a.config.empty() ? "options" : a.config) << ": " << why << "\n";
    return kExitBadInput;
  }
  RunResult result = init_and_infer(obs, init_options, infer_options);
  result.scene.meta["tool"] = "holistic " HOLISTIC_VERSION;
  result.initial.meta["tool"] = "holistic " HOLISTIC_VERSION;
  try {
    if (!a.init_output.empty()) write_scene_file(a.init_output, result.initial);
    write_scene_file(a.output, result.scene);
  } catch (const std::exception& e) {
    std::cerr << "holistic run: " << e.what() << "\n";
    if (!a.init_output.empty()) std::remove(a.init_output.c_str());
    return kExitBadInput;
  }
  if (!a.quiet) {
    std::cout << describe(result.init);
    char line[160];
    std::snprintf(line, sizeof line, "inference: energy %.4f -> %.4f (%lld proposals, seed %llu)\n",
                  result.infer.total_before, result.infer.total_after,
                  static_cast<long long>(result.infer.proposals), static_cast<unsigned long long>(a.seed));
    std::cout << line;
    std::cout << "wrote " << a.output << (a.init_output.empty() ? "" : " and " + a.init_output) << "\n";
  }
  return kExitOk;
}

}  // namespace

Runner register_run(CLI::App& app);
HOLISTIC_COMMAND("run", "Init and joint inference in one go: from 2D observations to the parse graph",
                 register_run, 40);

Runner register_run(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  app.add_option("input", a->input,
                 "A scene document, a Total3D-style folder, or a detections / OpenPose / COCO / SUN RGB-D "
                 "label file")
      ->required();
  app.add_option("-o,--output", a->output, "Where to write the parse graph (scene document)")->required();
  app.add_option("--seed", a->seed, "Random seed (default 1); same input and seed, same output")
      ->each([a](const std::string&) { a->seed_given = true; });
  app.add_option("--config", a->config,
                 "JSON file of inference options, as for `holistic infer` (docs/inference.md)");
  app.add_option("--init-output", a->init_output, "Also write the scene as init left it");
  app.add_flag("--no-hoi", a->no_hoi, "Ablation: no interaction energy, matching or top-down sampling");
  app.add_flag("--no-physics", a->no_physics, "Ablation: no support or collision energy");
  add_import_options(app, a->import);
  app.add_flag("-q,--quiet", a->quiet, "Print nothing on success");
  app.footer(
      "Runs `holistic init` then `holistic infer` (infer's options and schedule). Detections\n"
      "cut by the image border are shown to inference with their cut sides extended to init's\n"
      "projection, since the energy compares uncut projections; the output keeps the given\n"
      "boxes. People without enough keypoints to place take no part and come back as they were.\n"
      "Example: holistic run ../shared/data/total3d-demo/1 -o out.json --seed 7");
  return [a]() { return run_run(*a); };
}

}  // namespace holistic::cli
