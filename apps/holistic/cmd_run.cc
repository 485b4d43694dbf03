// `holistic run`: init and joint inference in one go (init/scene_init.h init_and_infer).
#include <cmath>
#include <fstream>
#include <iostream>
#include <vector>

#include "commands.h"
#include "import_cli.h"
#include "pipeline.h"
#include "scene/io.h"

namespace holistic::cli {
namespace {

struct RunArgs {
  std::string input, output, init_output, trace;
  std::shared_ptr<ImportArgs> import = std::make_shared<ImportArgs>();
  PipelineFlags flags;
  bool quiet = false;
};

int run_run(const RunArgs& a) {
  SceneInitOptions init_options;
  init_options.seed = a.flags.seed;
  InferOptions infer_options;
  std::string why;
  if (!make_infer_options(a.flags, true, &infer_options, &why) || !init_options.validate(&why)) {
    std::cerr << "holistic run: " << why << "\n";
    return kExitBadInput;
  }
  infer_options.record_trace = !a.trace.empty();
  ImportReport imported;
  RunResult result;
  try {
    result = run_file(a.input, a.output, a.import.get(), init_options, infer_options, &imported);
  } catch (const InputError& e) {
    std::cerr << "holistic run: " << e.what() << "\n";
    return kExitBadInput;
  }
  for (const std::string& w : imported.warnings) std::cerr << "warning: " << w << "\n";
  // Every output or none: a failure leaves the files from before as they were.
  try {
    std::vector<std::pair<std::string, std::string>> files;
    if (!a.init_output.empty()) files.emplace_back(a.init_output, scene_to_text(result.initial));
    files.emplace_back(a.output, scene_to_text(result.scene));
    if (!a.trace.empty()) files.emplace_back(a.trace, trace_csv(result.infer.trace));
    write_texts_atomic(files, Sync::kNone);
  } catch (const std::exception& e) {
    std::cerr << "holistic run: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (!a.quiet) {
    std::cout << describe(result.init);
    char line[160];
    std::snprintf(line, sizeof line, "inference: energy %.4f -> %.4f (%lld proposals, seed %llu)\n",
                  result.infer.total_before, result.infer.total_after,
                  static_cast<long long>(result.infer.proposals), static_cast<unsigned long long>(a.flags.seed));
    std::cout << line;
    std::cout << "wrote " << a.output << (a.init_output.empty() ? "" : ", " + a.init_output)
              << (a.trace.empty() ? "" : ", " + a.trace) << "\n";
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
  app.add_option("--seed", a->flags.seed, "Random seed (default 1); same input and seed, same output")
      ->each([a](const std::string&) { a->flags.seed_given = true; });
  app.add_option("--config", a->flags.config,
                 "JSON file of inference options, as for `holistic infer` (docs/inference.md)");
  app.add_option("--init-output", a->init_output, "Also write the scene as init left it");
  app.add_option("--trace", a->trace, "Write inference's annealing trace (energy per accepted proposal) as CSV");
  app.add_flag("--no-hoi", a->flags.no_hoi, "Ablation: no interaction energy, matching or top-down sampling");
  app.add_flag("--no-physics", a->flags.no_physics, "Ablation: no support or collision energy");
  add_import_options(app, a->import);
  app.add_flag("-q,--quiet", a->quiet, "Print nothing on success");
  app.footer(
      "Runs `holistic init` then `holistic infer` (infer's options and schedule). Detections\n"
      "cut by the image border are shown to inference with their cut sides extended to init's\n"
      "projection, since the energy compares uncut projections; the output keeps the given\n"
      "boxes. People without enough keypoints to place take no part and come back as they were.\n"
      "Init's boxes and camera are held as loose evidence (box3d_std, camera.pose_std; see\n"
      "docs/init.md). Example: holistic run ../shared/data/total3d-demo/1 -o out.json --seed 7");
  return [a]() { return run_run(*a); };
}

}  // namespace holistic::cli
