// `holistic synth`: synthetic scenes with ground truth for the benchmark.
#include <iostream>

#include "commands.h"
#include "progress.h"
#include "synth/generator.h"

namespace holistic::cli {
namespace {

struct SynthArgs {
  std::string out;
  int count = 10;
  SynthOptions options;
  double init_scale = 1.0;
  std::string world = "model-priors";
  bool quiet = false;
};

void scale_init(InitNoise* n, double f) {
  for (double* v : {&n->object_translate_m, &n->object_depth_m, &n->object_yaw_rad, &n->object_scale_log,
                    &n->human_translate_m, &n->human_depth_m, &n->human_yaw_rad, &n->human_scale_log,
                    &n->joint_m, &n->camera_height_m, &n->camera_angle_rad, &n->wall_m, &n->layout_yaw_rad})
    *v *= f;
}

int run_synth(SynthArgs a) {
  scale_init(&a.options.init, a.init_scale);
  std::string why;
  if (!parse_synth_world(a.world, &a.options.world))
    why = "--world must be model-priors or shifted (got \"" + a.world + "\")";
  else if (a.count < 1) why = "--count must be at least 1";
  else if (!(a.init_scale >= 0 && a.init_scale <= 10)) why = "--init-noise must be in [0, 10]";
  else a.options.validate(&why);
  if (!why.empty()) {
    std::cerr << "holistic synth: " << why << "\n";
    return kExitBadInput;
  }
  Progress progress("synth", a.count);
  int objects = 0, humans = 0, hoi = 0, detected = 0;
  for (int i = 0; i < a.count; ++i) {
    const SynthScene s = generate_scene(a.options, i);
    try {
      write_synth_scene(a.out, s);
    } catch (const std::runtime_error& e) {
      progress.finish();
      std::cerr << "holistic synth: " << e.what() << "\n";
      return kExitBadInput;
    }
    objects += static_cast<int>(s.truth.objects.size());
    humans += static_cast<int>(s.truth.humans.size());
    hoi += static_cast<int>(s.truth.hoi.size());
    for (const SceneObject& o : s.observations.objects) detected += o.id.rfind("fp", 0) == 0 ? 0 : 1;
    progress.update(i + 1);
  }
  progress.finish();
  if (!a.quiet)
    std::cout << "wrote " << a.count << " scenes (seeds " << a.options.seed << ".." << a.options.seed + a.count - 1
              << (a.options.world == SynthWorld::kShifted ? ", shifted world" : "") << ") to " << a.out << ": "
              << objects << " objects (" << detected << " detected), " << humans << " people, " << hoi
              << " interactions\n";
  return kExitOk;
}

}  // namespace

Runner register_synth(CLI::App& app);
HOLISTIC_COMMAND("synth", "Generate synthetic scenes with ground truth (obs.json, init.json, gt.json)",
                 register_synth, 10);

Runner register_synth(CLI::App& app) {
  auto a = std::make_shared<SynthArgs>();
  DetectionNoise& d = a->options.detection;
  app.add_option("-o,--out", a->out, "Folder to write DIR/<scene>/{obs,init,gt}.json into")->required();
  app.add_option("-n,--count", a->count, "Number of scenes (default 10)");
  app.add_option("--seed", a->options.seed,
                 "Seed of the first scene (default 1); scene i has seed SEED+i and is named scene_<seed>");
  app.add_option("--world", a->world,
                 "Where sizes, camera heights and people come from: model-priors (default, the published "
                 "benchmark: the model's own category table, camera 1.0-1.8 m, init's pose library) or shifted "
                 "(the generator's own tables: shifted sizes with wider spreads, cameras 0.8-2.3 m, statures "
                 "1.50-1.95 m, postures from joint angles; see docs/benchmark.md)");
  app.add_option("--min-people", a->options.min_humans, "Fewest people per scene (default 1)");
  app.add_option("--max-people", a->options.max_humans, "Most people per scene (default 3)");
  app.add_option("--box-jitter", d.box_jitter, "Std of each detected box edge, fraction of the box size (0.04)");
  app.add_option("--miss-small", d.miss_small, "Miss probability of small boxes (0.45)");
  app.add_option("--miss-large", d.miss_large, "Miss probability of large boxes (0.03)");
  app.add_option("--false-positives", d.false_positives, "Expected false detections per scene (0.3)");
  app.add_option("--keypoint-px", d.keypoint_px, "Std of keypoint noise, pixels (3)");
  app.add_option("--keypoint-missing", d.keypoint_missing, "Probability that a visible joint is missing (0.05)");
  app.add_option("--action-noise", d.action_noise, "Probability of a missed or a wrong action label (0.05)");
  app.add_flag("--modal", d.modal,
               "Modal boxes: each detection bounds the object's visible part (what no nearer object or "
               "person hides); objects under 10 % visible are missed. Default: the whole projection");
  app.add_option("--init-noise", a->init_scale, "Scale of the rough 3D state's noise (1 = the defaults)");
  app.add_option("--camera-noise", a->options.init.camera_angle_rad,
                 "Std of the rough state's pitch and roll, rad (0.02; before --init-noise scaling)");
  app.add_option("--size-noise", a->options.init.object_scale_log,
                 "Std of the log of the rough state's object sizes (0.12; before --init-noise scaling)");
  app.add_flag("-q,--quiet", a->quiet, "Print nothing on success");
  app.footer(
      "obs.json holds what detectors report: K and image size, 2D boxes with scores (small\n"
      "objects are missed more often, some boxes are false), keypoints (h36m17) and action\n"
      "probabilities; no camera rotation, layout or 3D. init.json adds a rough 3D state (the\n"
      "truth perturbed) to start `holistic infer` from. gt.json is the truth with relations.\n"
      "--world shifted makes scenes the model's priors did not make (no inverse crime); their\n"
      "obs.json, init.json and gt.json say \"world\": \"shifted\" in meta.\n"
      "Example: holistic synth --out bench-scenes --count 200 --seed 1 [--world shifted]");
  return [a]() { return run_synth(*a); };
}

}  // namespace holistic::cli
