// `holistic init`: from 2D observations to a first 3D parse graph (init/scene_init.h).
#include <cmath>
#include <iostream>

#include "commands.h"
#include "import_cli.h"
#include "init/scene_init.h"
#include "pipeline.h"
#include "scene/io.h"

#ifndef HOLISTIC_VERSION
#define HOLISTIC_VERSION "0.0.0"
#endif

namespace holistic::cli {
namespace {

struct InitArgs {
  std::string input, output;
  std::shared_ptr<ImportArgs> import = std::make_shared<ImportArgs>();
  std::uint64_t seed = 1;
  InitCameraArgs camera;
  bool quiet = false;
};

int run_init(const InitArgs& a) {
  Scene obs;
  ImportReport imported;
  try {
    obs = load_observations(a.input, a.import.get(), a.output, &imported);
  } catch (const InputError& e) {
    std::cerr << "holistic init: " << e.what() << "\n";
    return kExitBadInput;
  }
  for (const std::string& w : imported.warnings) std::cerr << "warning: " << w << "\n";
  SceneInitOptions options;
  std::string why;
  options.seed = a.seed;
  if (!apply_camera_args(a.camera, &obs, &options, &why) || !options.validate(&why)) {
    std::cerr << "holistic init: " << why << "\n";
    return kExitBadInput;
  }
  ImageCues cues;
  try {
    cues = image_cues(obs, a.output, a.import->lines);
  } catch (const InputError& e) {
    std::cerr << "holistic init: " << e.what() << "\n";
    return kExitBadInput;
  }
  InitResult result = init_scene(obs, options, cues);
  result.scene.meta["tool"] = "holistic " HOLISTIC_VERSION;
  try {
    write_scene_file(a.output, result.scene, Sync::kNone);
  } catch (const std::exception& e) {
    std::cerr << "holistic init: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (!a.quiet) {
    std::cout << describe(result.report);
    std::cout << "wrote " << a.output << "\n";
  }
  return kExitOk;
}

}  // namespace

Runner register_init(CLI::App& app);
HOLISTIC_COMMAND("init", "From 2D observations to a first 3D parse graph: camera, objects, people, room",
                 register_init, 30);

Runner register_init(CLI::App& app) {
  auto a = std::make_shared<InitArgs>();
  app.add_option("input", a->input,
                 "Observations: a scene document, or a Total3D folder / detections, OpenPose, COCO or "
                 "SUN RGB-D label file (as `holistic import` reads them)")
      ->required();
  app.add_option("-o,--output", a->output, "Where to write the initialised scene document")->required();
  app.add_option("--seed", a->seed, "Seed handed to the people's step (default 1); init is deterministic");
  app.add_option("--pitch", a->camera.pitch_deg, "Known camera pitch in degrees (positive looks up); with --roll");
  app.add_option("--roll", a->camera.roll_deg, "Known camera roll in degrees; with --pitch");
  app.add_option("--height", a->camera.height_m, "Known camera height above the floor in metres");
  app.add_flag("--no-refine-camera", a->camera.no_refine, "Skip the camera's second pass from the placed objects");
  add_import_options(app, a->import);
  app.add_flag("-q,--quiet", a->quiet, "Print nothing on success");
  app.footer(
      "Fills what the input lacks, keeping what it has: camera pitch, roll and height (from\n"
      "people and floor furniture, after Hoiem et al.'s 'putting objects in perspective'), a\n"
      "3D box per detection on its support, 3D poses and actions of people, the room, and the\n"
      "objects' support relations. The report goes to meta.init. See docs/init.md.\n"
      "Example: holistic init obs.json -o init.json && holistic infer init.json -o out.json");
  return [a]() { return run_init(*a); };
}

}  // namespace holistic::cli
