// `holistic import`: detector outputs and dataset files to a scene document of 2D
// observations (init/adapters.h).
#include <iostream>

#include "commands.h"
#include "import_cli.h"
#include "scene/io.h"

namespace holistic::cli {
namespace {

struct ImportCmdArgs {
  std::shared_ptr<ImportArgs> import = std::make_shared<ImportArgs>();
  std::string output, truth;
  bool quiet = false;
};

int run_import(const ImportCmdArgs& a) {
  std::string why;
  if (!finish_import_args(a.import.get(), &why) || !a.import->options.validate(&why)) {
    std::cerr << "holistic import: " << why << "\n";
    return kExitBadInput;
  }
  const ImportOptions& o = a.import->options;
  if (!a.truth.empty() && o.sunrgbd_label.empty()) {
    std::cerr << "holistic import: --truth needs --sunrgbd-calib and --sunrgbd-label\n";
    return kExitBadInput;
  }
  ImportReport report;
  Scene scene, truth;
  try {
    scene = import_observations(o, folder_of(a.output), &report);
    if (!a.truth.empty()) truth = import_sunrgbd_truth(o.sunrgbd_calib, o.sunrgbd_label, o);
  } catch (const InputError& e) {
    std::cerr << "holistic import: " << e.what() << "\n";
    return kExitBadInput;
  }
  try {
    // Written through the reader's checks: what import writes, init can read.
    parse_scene_json(scene_to_json(scene), a.output);
    if (!a.truth.empty()) write_scene_file(a.truth, truth);
    write_scene_file(a.output, scene);
  } catch (const std::exception& e) {
    std::cerr << "holistic import: " << e.what() << "\n";
    return kExitBadInput;
  }
  for (const std::string& w : report.warnings) std::cerr << "warning: " << w << "\n";
  if (!a.quiet) {
    for (const std::string& s : report.sources) std::cout << "read " << s << "\n";
    std::cout << "wrote " << a.output << " (" << scene.objects.size() << " objects, " << scene.humans.size()
              << " people)" << (a.truth.empty() ? "" : " and " + a.truth) << "\n";
  }
  return kExitOk;
}

}  // namespace

Runner register_import(CLI::App& app);
HOLISTIC_COMMAND("import", "Turn detector outputs and dataset files into a scene document of 2D observations",
                 register_import, 50);

Runner register_import(CLI::App& app) {
  auto a = std::make_shared<ImportCmdArgs>();
  add_import_options(app, a->import);
  app.add_option("-o,--output", a->output, "Where to write the observations (scene document)")->required();
  app.add_option("--truth", a->truth,
                 "SUN RGB-D only: also write the label's 3D boxes and the calib's camera as a truth document");
  app.add_flag("-q,--quiet", a->quiet, "Print nothing on success (warnings still go to stderr)");
  app.footer(
      "Sources merge into one document: objects from detections (Total3D, COCO, SUN RGB-D 2D\n"
      "boxes), people from keypoints (OpenPose, COCO). K comes from cam_K.txt, --K or the SUN\n"
      "RGB-D calib; without one, a 60 degree field of view across the longer image side is\n"
      "assumed (a warning says so). Class names map onto the category table; unknown names are\n"
      "kept with the generic prior (a warning says so).\n"
      "Examples:\n"
      "  holistic import --total3d ../shared/data/total3d-demo/1 -o obs.json\n"
      "  holistic import --coco results.json --coco-image-id 785 --image 000000000785.jpg -o obs.json\n"
      "  holistic import --sunrgbd-calib calib/000001.txt --sunrgbd-label label/000001.txt \\\n"
      "      --image image/000001.jpg -o obs.json --truth truth.json");
  return [a]() { return run_import(*a); };
}

}  // namespace holistic::cli
