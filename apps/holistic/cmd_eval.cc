// `holistic eval`: the paper's metrics of a prediction against its ground truth, for one
// scene or averaged over a folder of scenes.
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "eval/metrics.h"
#include "scene/io.h"

namespace holistic::cli {
namespace {

struct EvalArgs {
  std::string pred, gt, folder, pred_name;
  EvalOptions options;
  bool json = false;
};

int run_eval(const EvalArgs& a) {
  std::string why;
  if (!a.options.validate(&why)) {
    std::cerr << "holistic eval: " << why << "\n";
    return kExitBadInput;
  }
  const bool folder_mode = !a.folder.empty();
  if (folder_mode == (!a.pred.empty() || !a.gt.empty()) || (folder_mode && a.pred_name.empty()) ||
      (!folder_mode && (a.pred.empty() || a.gt.empty()))) {
    std::cerr << "holistic eval: give either PRED GT, or --folder DIR --pred NAME\n";
    return kExitBadInput;
  }
  EvalSums sums;
  int skipped = 0;
  try {
    if (!folder_mode) {
      sums = evaluate_scene(read_scene_file(a.pred), read_scene_file(a.gt), a.options);
    } else {
      namespace fs = std::filesystem;
      std::error_code ec;
      std::vector<fs::path> dirs;
      for (const auto& e : fs::directory_iterator(a.folder, ec))
        if (e.is_directory() && fs::exists(e.path() / "gt.json")) dirs.push_back(e.path());
      if (ec) {
        std::cerr << "holistic eval: " << a.folder << ": cannot read the folder: " << ec.message() << "\n";
        return kExitBadInput;
      }
      std::sort(dirs.begin(), dirs.end());
      for (const fs::path& d : dirs) {
        if (!fs::exists(d / a.pred_name)) {
          ++skipped;
          continue;
        }
        sums.merge(evaluate_scene(read_scene_file((d / a.pred_name).string()),
                                  read_scene_file((d / "gt.json").string()), a.options));
      }
      if (sums.scenes == 0) {
        std::cerr << "holistic eval: " << a.folder << ": no scene folder has both gt.json and " << a.pred_name
                  << "\n";
        return kExitBadInput;
      }
    }
  } catch (const InputError& e) {
    std::cerr << "holistic eval: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (skipped > 0) std::cerr << "holistic eval: skipped " << skipped << " folder(s) without " << a.pred_name << "\n";
  if (a.json) std::cout << summary_json(sums).dump(2) << "\n";
  else std::cout << summary_table(sums);
  return kExitOk;
}

}  // namespace

Runner register_eval(CLI::App& app);
HOLISTIC_COMMAND("eval", "Score a predicted scene against its ground truth (the paper's metrics)", register_eval, 70);

Runner register_eval(CLI::App& app) {
  auto a = std::make_shared<EvalArgs>();
  app.add_option("pred", a->pred, "Predicted scene document");
  app.add_option("gt", a->gt, "Ground-truth scene document");
  app.add_option("--folder", a->folder, "Average over DIR/*/NAME against DIR/*/gt.json");
  app.add_option("--pred", a->pred_name, "File name of the prediction in each scene folder (with --folder)");
  app.add_option("--match-radius", a->options.match_radius_m,
                 "Centre distance (m) within which an unmatched object still counts as found (0.3)");
  app.add_flag("--json", a->json, "Print one flat JSON object instead of the table");
  app.footer(
      "Objects and people are matched by id where ids agree, otherwise by an assignment on 3D\n"
      "IoU (people: on mean joint distance), then by centre distance for objects of the same\n"
      "category; the table says how many were matched each way. JSON keys: iou2d, iou3d, depth_m,\n"
      "pose3d_m, pose2d_px, miss_rate, violation_m, collision_m3, layout_iou, pitch_err_deg,\n"
      "roll_err_deg (IoUs and the miss rate as fractions, null where nothing was measured);\n"
      "camera_height_err_m, camera_height_bias_m (predicted minus true camera height, from the\n"
      "layouts' floors), depth_bias_m (objects: predicted minus true distance from the camera),\n"
      "root_err_m, root_depth_bias_m (people's pelvis: distance, and predicted minus true\n"
      "distance from the camera);\n"
      "iou2d_detected, iou3d_detected, depth_detected_m: the same without objects sampled\n"
      "top-down (source \"top_down\"), to compare a result with the state it started from;\n"
      "objects_top_down: how many matches were sampled top-down.\n"
      "Examples: holistic eval out.json gt.json --json\n"
      "          holistic eval --folder bench-scenes --pred init.json");
  return [a]() { return run_eval(*a); };
}

}  // namespace holistic::cli
