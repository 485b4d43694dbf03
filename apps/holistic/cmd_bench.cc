// `holistic bench`: the paper's Tables 1-3 and the physics ablation on synthetic scenes
// (generated, or read from a `holistic synth` folder), in one command.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <memory>
#include <mutex>
#include <thread>

#include "commands.h"
#include "image_module.h"
#include "eval/bench.h"
#include "eval/real_bench.h"
#include "init/scene_init.h"
#include "progress.h"
#include "scene/io.h"
#include "synth/generator.h"

namespace holistic::cli {
namespace {

struct BenchArgs {
  int count = 200;
  std::uint64_t seed = 1;
  std::uint64_t infer_seed = 1;
  bool infer_seed_given = false;
  int threads = 0;
  std::string folder, config, per_scene, save;
  bool json = false, diagnose = false;
  bool from_observations = false;
  bool modal = false;
  std::string real;          // --real DIR: the real-data benchmark on DIR (../shared/data)
  int frames = 12;           // i3DB frames per recording
  int seeds = 1;             // noise seeds of the real benchmark
  std::string route = "all"; // perturbed | observations | all
  bool camera_given = false;
  bool i3db_adult = false;
  bool lines = true;         // the photos' lines as init's camera cue (--real; --no-lines: off)
  std::string world = "model-priors";
  // Options of one kind of benchmark only, to refuse rather than ignore them on the other.
  std::vector<CLI::Option*> synthetic_only, real_only;
};

// The first option given on the command line among `options`, or null.
const CLI::Option* first_given(const std::vector<CLI::Option*>& options) {
  for (const CLI::Option* o : options)
    if (o->count() > 0) return o;
  return nullptr;
}

constexpr const char* kPerSceneHeader =
    "scene,variant,iou2d,iou3d,depth_m,pose3d_m,pose2d_px,miss_rate,violation_m,collision_m3,"
    "energy_result,energy_truth,iou2d_detected,iou3d_detected,depth_detected_m,objects_top_down\n";

// One CSV row per scene and variant of `r`, each led by `lead` (empty, or "route,").
void per_scene_rows(const BenchResult& r, const std::string& lead, std::ostream& out) {
  out.precision(6);
  for (const SceneBench& s : r.scenes)
    for (int v = 0; v < kNumVariants; ++v) {
      const EvalSums& e = s.sums[v];
      out << lead << s.name << ',' << variant_name(v);
      for (const Mean* m : {&e.iou2d, &e.iou3d, &e.depth_m, &e.pose3d_m, &e.pose2d_px, &e.miss, &e.violation_m,
                            &e.collision_m3})
        out << ',' << m->value();
      if (r.diagnosed && v != kInitialState) out << ',' << s.energy[v].result_total << ',' << s.energy[v].truth_total;
      else out << ",,";
      const EvalSums::ObjectMeans d = e.detected();
      out << ',' << d.iou2d.value() << ',' << d.iou3d.value() << ',' << d.depth_m.value() << ','
          << e.top_down_iou3d.n << '\n';
    }
}

std::string per_scene_csv(const BenchResult& r) {
  std::ostringstream out;
  out << kPerSceneHeader;
  per_scene_rows(r, "", out);
  return out.str();
}

// Every route's per-scene rows, each led by its route.
std::string real_per_scene_csv(const RealBenchResult& r) {
  std::ostringstream out;
  out << "route," << kPerSceneHeader;
  for (const RealRoute& route : r.routes) per_scene_rows(route.bench, route.name + ",", out);
  return out.str();
}

// `holistic bench --real DIR`: the real-data benchmark (eval/real_bench.h).
int run_real_command(const BenchArgs& a, const BenchOptions& base) {
  RealBenchOptions o;
  o.data_dir = a.real;
  o.infer = base.infer;
  o.threads = base.threads;
  o.seed = a.seed;
  o.noise_seeds = a.seeds;
  o.i3db.frames_per_recording = a.frames;
  o.diagnose = a.diagnose;
  o.keep_scenes = !a.save.empty();
  o.camera_given = a.camera_given;
  o.i3db.scale_to_adult = a.i3db_adult;
  if (a.lines)
    o.line_segments = [](const std::string& path) {
      std::vector<LineSegment> segments;
      int width = 0, height = 0;
      std::string why;
      // An unreadable photo gives no segments: init then says the lines gave no frame.
      if (!line_segments_via_module(path, &segments, &width, &height, &why)) segments.clear();
      return segments;
    };
  if (a.route != "all" && a.route != "perturbed" && a.route != "observations") {
    std::cerr << "holistic bench: --route: expected perturbed, observations or all, got '" << a.route << "'\n";
    return kExitBadInput;
  }
  o.perturbed = a.route != "observations";
  o.observations = a.route != "perturbed";
  o.total3d = a.route != "perturbed";
  std::string why;
  if (!o.validate(&why)) {
    std::cerr << "holistic bench: " << why << "\n";
    return kExitBadInput;
  }
  if (!std::filesystem::is_directory(o.data_dir)) {
    std::cerr << "holistic bench: " << a.real << ": not a folder (give ../shared/data)\n";
    return kExitBadInput;
  }
  std::unique_ptr<Progress> progress;
  std::string current;
  RealBenchResult r;
  try {
    r = run_real_bench(o, [&](const std::string& route, int done, int total) {
      static std::mutex m;
      std::lock_guard<std::mutex> lock(m);
      if (route != current) {
        if (progress) progress->finish();
        progress = std::make_unique<Progress>("bench --real " + route, total);
        current = route;
      }
      progress->update(done);
    });
  } catch (const std::exception& e) {
    if (progress) progress->finish();
    std::cerr << "holistic bench: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (progress) progress->finish();
  if (!a.per_scene.empty()) {
    try {
      write_text_atomic(a.per_scene, real_per_scene_csv(r));
    } catch (const std::runtime_error& e) {
      std::cerr << "holistic bench: " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  if (!a.save.empty()) {
    try {
      for (const RealRoute& route : r.routes)
        for (const SceneBench& s : route.bench.scenes) {
          const std::filesystem::path d = std::filesystem::path(a.save) / route.name / s.name;
          std::filesystem::create_directories(d);
          write_scene_file((d / "gt.json").string(), s.truth);
          for (int v = 0; v < kNumVariants; ++v)
            write_scene_file((d / (std::string(variant_name(v)) + ".json")).string(), s.scenes[v]);
        }
    } catch (const std::exception& e) {
      std::cerr << "holistic bench: " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  if (a.json) {
    nlohmann::json j = real_bench_json(r);
    j["data"] = a.real;
    j["seed"] = a.seed;
    j["noise_seeds"] = a.seeds;
    j["frames_per_recording"] = a.frames;
    j["lines"] = a.lines;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "Real data from " << a.real << " (i3DB: " << a.frames
              << " frames per recording; "
              << (a.seeds > 1 ? "means over noise seeds " + std::to_string(a.seed) + ", " + std::to_string(a.seed + 100) +
                                    ", ..., " + std::to_string(a.seed + 100 * (a.seeds - 1))
                              : "noise seed " + std::to_string(a.seed))
              << (a.lines ? "; init takes the camera from the photos' lines where there are photos"
                          : "; --no-lines: the photos' lines left out")
              << ")\n\n"
              << real_bench_tables(r);
  }
  return kExitOk;
}

int run_bench_command(const BenchArgs& a) {
  if (const CLI::Option* o = a.real.empty() ? first_given(a.real_only) : first_given(a.synthetic_only)) {
    std::cerr << "holistic bench: " << o->get_name() << " applies "
              << (a.real.empty() ? "with --real only" : "to synthetic scenes, not with --real") << "\n";
    return kExitBadInput;
  }
  BenchOptions options;
  if (!a.config.empty()) {
    try {
      options.infer.update_from_config_file(a.config);
    } catch (const InputError& e) {
      std::cerr << "holistic bench: " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  if (a.infer_seed_given) options.infer.seed = a.infer_seed;
  // run's priors about init's state (docs/init.md), unless the config chose others.
  if (a.from_observations) options.infer = run_infer_options(options.infer, SceneInitOptions{});
  options.threads = a.threads > 0 ? a.threads : std::max(1u, std::thread::hardware_concurrency());
  options.diagnose = a.diagnose;
  options.keep_scenes = !a.save.empty();
  std::string why;
  SynthOptions synth;
  if (!parse_synth_world(a.world, &synth.world))
    why = "--world must be model-priors or shifted (got \"" + a.world + "\")";
  else if (!a.folder.empty() && synth.world != SynthWorld::kModelPriors)
    why = "--world applies to generated scenes; a --folder's scenes were made by holistic synth already";
  else if (a.count < 1 && a.folder.empty()) why = "--count must be at least 1";
  else options.validate(&why);
  if (!why.empty()) {
    std::cerr << "holistic bench: " << (a.config.empty() ? "options" : a.config) << ": " << why << "\n";
    return kExitBadInput;
  }

  if (!a.real.empty()) return run_real_command(a, options);

  std::function<BenchCase(int)> make_case;
  int count = a.count;
  std::vector<std::filesystem::path> dirs;
  synth.seed = a.seed;
  synth.detection.modal = a.modal;
  if (!a.folder.empty()) {
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(a.folder, ec))
      if (e.is_directory() && std::filesystem::exists(e.path() / "gt.json") &&
          std::filesystem::exists(e.path() / (a.from_observations ? "obs.json" : "init.json")))
        dirs.push_back(e.path());
    if (ec || dirs.empty()) {
      std::cerr << "holistic bench: " << a.folder << ": no scene folders with "
                << (a.from_observations ? "obs.json" : "init.json") << " and gt.json\n";
      return kExitBadInput;
    }
    std::sort(dirs.begin(), dirs.end());
    count = static_cast<int>(dirs.size());
    const bool obs = a.from_observations;
    make_case = [&dirs, obs](int k) {
      if (obs)
        return BenchCase{dirs[k].filename().string(),
                         initial_from_observations(read_scene_file((dirs[k] / "obs.json").string()), SceneInitOptions{}),
                         read_scene_file((dirs[k] / "gt.json").string())};
      return BenchCase{dirs[k].filename().string(), read_scene_file((dirs[k] / "init.json").string()),
                       read_scene_file((dirs[k] / "gt.json").string())};
    };
  } else {
    const bool obs = a.from_observations;
    make_case = [&synth, obs](int k) {
      SynthScene s = generate_scene(synth, k);
      if (obs) return BenchCase{s.name, initial_from_observations(s.observations, SceneInitOptions{}), std::move(s.truth)};
      return BenchCase{s.name, std::move(s.initial), std::move(s.truth)};
    };
  }

  Progress progress("bench", count);
  BenchResult result;
  try {
    result = run_bench(count, make_case, options, [&](int done, int total) { progress.update(done); });
  } catch (const InputError& e) {
    progress.finish();
    std::cerr << "holistic bench: " << e.what() << "\n";
    return kExitBadInput;
  }
  progress.finish();
  if (!a.per_scene.empty()) {
    try {
      write_text_atomic(a.per_scene, per_scene_csv(result));
    } catch (const std::runtime_error& e) {
      std::cerr << "holistic bench: " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  if (!a.save.empty()) {
    try {
      for (const SceneBench& s : result.scenes) {
        const std::filesystem::path d = std::filesystem::path(a.save) / s.name;
        std::filesystem::create_directories(d);
        write_scene_file((d / "gt.json").string(), s.truth);
        for (int v = 0; v < kNumVariants; ++v)
          write_scene_file((d / (std::string(variant_name(v)) + ".json")).string(), s.scenes[v]);
      }
    } catch (const std::exception& e) {
      std::cerr << "holistic bench: " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  if (a.json) {
    nlohmann::json j = bench_json(result);
    j["scene_source"] = a.folder.empty() ? "synth seeds " + std::to_string(a.seed) + ".." +
                                               std::to_string(a.seed + count - 1)
                                         : a.folder;
    if (a.folder.empty()) j["world"] = synth_world_name(synth.world);
    j["infer_seed"] = options.infer.seed;
    j["initial_state"] = a.from_observations ? "init from obs.json" : "init.json";
    std::cout << j.dump(2) << "\n";
  } else {
    if (a.folder.empty())
      std::cout << "Synthetic scenes" << (synth.world == SynthWorld::kShifted ? " (shifted world)" : "")
                << ", seeds " << a.seed << ".." << a.seed + count - 1 << "; inference seed " << options.infer.seed
                << " + scene index\n\n";
    else
      std::cout << "Scenes from " << a.folder << "; inference seed " << options.infer.seed << " + scene index\n\n";
    if (a.from_observations)
      std::cout << "Initial state: holistic init on the 2D observations alone (obs.json); the full\n"
                   "model is what holistic run returns.\n\n";
    std::cout << bench_tables(result);
  }
  return kExitOk;
}

}  // namespace

Runner register_bench(CLI::App& app);
HOLISTIC_COMMAND("bench", "Run the paper's Tables 1-3 and the physics ablation on synthetic scenes", register_bench,
                 80);

Runner register_bench(CLI::App& app) {
  auto a = std::make_shared<BenchArgs>();
  a->synthetic_only.push_back(
      app.add_option("-n,--count", a->count, "Number of generated scenes (default 200, the published benchmark)"));
  app.add_option("--seed", a->seed, "Seed of the first generated scene (default 1: seeds 1..200); with --real, of the perturbations and the detector-like noise");
  app.add_option("--infer-seed", a->infer_seed, "Inference seed of the first scene (default 1)")
      ->each([a](const std::string&) { a->infer_seed_given = true; });
  a->synthetic_only.push_back(
      app.add_option("--folder", a->folder, "Read DIR/*/init.json and DIR/*/gt.json instead of generating scenes"));
  a->synthetic_only.push_back(
      app.add_flag("--from-observations", a->from_observations,
                   "Start from `holistic init` on the 2D observations (obs.json) instead of the perturbed truth "
                   "(init.json): the full model is then what `holistic run` returns (with --real: --route)"));
  a->synthetic_only.push_back(
      app.add_flag("--modal", a->modal,
                   "Generated scenes with modal detections (the visible part of each object, as real detectors "
                   "report; see holistic synth --modal) instead of the whole projection"));
  app.add_option("--real", a->real,
                 "The real-data benchmark on DIR (../shared/data: i3db/, sunrgbd-samples/, total3d-demo/) "
                 "instead of synthetic scenes; see docs/benchmark.md, \"Real data\"");
  a->real_only.push_back(app.add_option("--frames", a->frames, "With --real: i3DB frames per recording, evenly spread (default 12; 0: all)"));
  a->real_only.push_back(app.add_option("--seeds", a->seeds,
                 "With --real: run at N noise seeds (--seed, --seed + 100, ...) and report the means over all "
                 "of them (default 1); one seed's 28 scenes can flatter a variant by a few hundredths")
                 ->check(CLI::Range(1, 100)));
  a->real_only.push_back(app.add_option("--route", a->route,
                 "With --real: perturbed (infer from a perturbed truth), observations (init, then run's "
                 "inference, from 2D alone) or all (default)"));
  a->real_only.push_back(app.add_flag("--i3db-adult-scale", a->i3db_adult,
               "With --real: scale each i3DB recording about the camera so its people have the stature prior's size "
               "(its 3D is monocular; the prior is measured on i3DB's skeletons, so the factors are near 1; docs/benchmark.md)"));
  a->real_only.push_back(app.add_flag("--lines,!--no-lines", a->lines,
               "With --real: init takes the camera's pitch and roll and the room's yaw from the photo's straight "
               "lines where there is a photo (SUN RGB-D, Total3D), as holistic init and run do by default "
               "(default: on; --no-lines leaves the photos out, the camera then comes from the boxes alone)"));
  a->real_only.push_back(app.add_flag("--camera-given", a->camera_given,
               "With --real: give init the true camera (rotation and height) on the observations route, to "
               "see what the objects and people reach when the camera is right"));
  a->synthetic_only.push_back(app.add_option("--world", a->world,
                 "Generated scenes' world: model-priors (default, the published benchmark: sizes, camera heights "
                 "and poses from the model's own tables) or shifted (the generator's own tables, which the model "
                 "never sees; see holistic synth --world and docs/benchmark.md)"));
  app.add_option("-j,--threads", a->threads, "Worker threads (default: all cores)");
  app.add_option("--config", a->config, "JSON file of inference options for the full model (see holistic infer)");
  app.add_flag("--json", a->json, "Print the results as JSON instead of tables");
  app.add_flag("--diagnose", a->diagnose,
               "Also compare each result's energy with the truth's (sampler or model at fault?)");
  app.add_option("--save", a->save,
                 "Write DIR/<scene>/{gt,initial,full,no_hoi,no_physics}.json (for holistic eval --folder)");
  app.add_option("--per-scene", a->per_scene, "Write per-scene, per-variant metrics as CSV to this file (with --real, a row per route, scene and variant)");
  app.footer(
      "Variants: the initial state (init.json as is), the full model, w/o HOI (no interaction\n"
      "energy, matching or top-down sampling) and w/o physics (no support or collision energy).\n"
      "Table 1 compares the detected objects, which every variant holds; objects the detector\n"
      "missed and inference sampled top-down are scored on a row of their own.\n"
      "Results are the same for the same seeds whatever the number of threads.\n"
      "--world shifted measures the model on scenes its priors did not make (no inverse crime).\n"
      "Example: holistic bench --count 200 --seed 1 --diagnose [--world shifted]");
  return [a]() { return run_bench_command(*a); };
}

}  // namespace holistic::cli
