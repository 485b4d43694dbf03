// `holistic detect`: a photo's 2D observations (objects, people) from the photo
// detectors (photo_detector.h, docs/photo.md), as a scene document `init` and `run` take.
#include <iostream>
#include <map>

#include "commands.h"
#include "import_cli.h"
#include "photo_detector.h"
#include "scene/io.h"

namespace holistic::cli {
namespace {

struct DetectArgs {
  std::string image, output;
  std::shared_ptr<ImportArgs> import = std::make_shared<ImportArgs>();
  bool no_objects = false, no_people = false, quiet = false;
};

int run_detect(const DetectArgs& a) {
  std::string why;
  if (!finish_import_args(a.import.get(), &why)) {
    std::cerr << "holistic detect: " << why << "\n";
    return kExitBadInput;
  }
  const ImportOptions& o = a.import->options;
  if (any_import_source(o) || !o.image.empty()) {
    std::cerr << "holistic detect: takes the photo alone (its detections are the detectors'); use holistic "
                 "import to merge other sources\n";
    return kExitBadInput;
  }
  if (detect_input_kind(a.image) != InputKind::kImage) {
    std::cerr << "holistic detect: " << a.image << ": not a photo (.jpg, .jpeg or .png)\n";
    return kExitBadInput;
  }
  ImportReport report;
  Scene scene;
  double seconds = 0;
  try {
    const PhotoDetections d = run_photo_detector(a.image, !a.no_objects, !a.no_people);
    seconds = d.seconds;
    scene = observations_from_detections(a.image, d, o, folder_of(a.output), &report);
    parse_scene_json(scene_to_json(scene), a.output);
    write_scene_file(a.output, scene);
  } catch (const InputError& e) {
    std::cerr << "holistic detect: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "holistic detect: " << e.what() << "\n";
    return kExitInternal;
  }
  for (const std::string& w : report.warnings) std::cerr << "warning: " << w << "\n";
  if (!a.quiet) {
    std::map<std::string, int> by_label;
    for (const SceneObject& obj : scene.objects) ++by_label[obj.label];
    std::cout << "detected " << scene.objects.size() << " objects";
    std::string sep = " (";
    for (const auto& [label, n] : by_label) std::cout << sep << label << " " << n, sep = ", ";
    if (!by_label.empty()) std::cout << ")";
    char t[64];
    std::snprintf(t, sizeof t, " in %.2f s", seconds);
    std::cout << " and " << scene.humans.size() << " people" << t << "\nwrote " << a.output << "\n";
  }
  return kExitOk;
}

}  // namespace

Runner register_detect(CLI::App& app);
HOLISTIC_COMMAND("detect", "A photo's objects and people (2D) from the photo detectors: observations for init and run",
                 register_detect, 45);

Runner register_detect(CLI::App& app) {
  auto a = std::make_shared<DetectArgs>();
  app.add_option("image", a->image, "The photo (.jpg, .jpeg, .png)")->required();
  app.add_option("-o,--output", a->output, "Where to write the observations (scene document)")->required();
  ImportOptions& o = a->import->options;
  app.add_option("--K", o.intrinsics_file, "Intrinsics: a 3x3 matrix as text (cam_K.txt format)");
  app.add_option("--fov", o.default_fov_deg,
                 "Field of view (degrees, longer side) assumed when no K is given (default 60)");
  app.add_option("--min-score", o.min_score, "Drop detections below this score (default 0.3)");
  app.add_flag("--keep-structure", o.keep_structure, "Keep detections of room structure (see holistic import)");
  app.add_flag("--no-objects", a->no_objects, "Do not run the object detector");
  app.add_flag("--no-people", a->no_people, "Do not run the pose model");
  app.add_flag("-q,--quiet", a->quiet, "Print nothing on success (warnings still go to stderr)");
  app.footer(
      "Runs the photo detectors (photo/detect.mjs under Node.js, offline; install them once with\n"
      "`make photo-deps`): objects as boxes with COCO class names mapped onto the category table,\n"
      "people as COCO-17 keypoints. Without them installed, exits 2 and says how to install them.\n"
      "`holistic run photo.jpg` and `holistic init photo.jpg` run them too. meta.detect names the\n"
      "models. docs/photo.md has their measured accuracy.\n"
      "Example:\n"
      "  holistic detect ../shared/data/total3d-demo/2/img.jpg -o obs.json && holistic run obs.json -o out.json");
  return [a]() { return run_detect(*a); };
}

}  // namespace holistic::cli
