#include "eval/bench.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

#include "energy/hoi_prior.h"
#include "inference/convert.h"
#include "inference/infer.h"
#include "scene/categories.h"

namespace holistic {
namespace {

InferOptions variant_options(const BenchOptions& o, int variant, int k) {
  InferOptions v = o.infer;
  v.seed = o.infer.seed + static_cast<std::uint64_t>(k);
  v.use_hoi = v.use_hoi && variant != kWithoutHoi;
  v.use_physics = v.use_physics && variant != kWithoutPhysics;
  return v;
}

SceneBench run_case(const BenchCase& c, const BenchOptions& o, int k) {
  SceneBench out;
  out.name = c.name;
  out.sums[kInitialState] = evaluate_scene(c.initial, c.truth, o.eval);
  if (o.keep_scenes) {
    out.scenes[kInitialState] = c.initial;
    out.truth = c.truth;
  }
  for (int v = kFullModel; v < kNumVariants; ++v) {
    const InferOptions io = variant_options(o, v, k);
    const InferResult r = infer(c.initial, io);
    out.sums[v] = evaluate_scene(r.scene, c.truth, o.eval);
    if (o.keep_scenes) out.scenes[v] = r.scene;
    if (o.diagnose) {
      EnergyCheck& e = out.energy[v];
      e.result_total = scene_energy(r.scene, io, &e.result);
      e.truth_total = scene_energy(truth_in(r.scene, c.truth), io, &e.truth);
    }
  }
  return out;
}

}  // namespace

std::string_view variant_name(int v) {
  static constexpr std::string_view kNames[] = {"initial", "full", "no_hoi", "no_physics"};
  return kNames[v];
}

bool BenchOptions::validate(std::string* error) const {
  if (threads < 1 || threads > 256) {
    if (error) *error = "threads must be in [1, 256]";
    return false;
  }
  return infer.validate(error) && eval.validate(error);
}

Scene truth_in(const Scene& result, const Scene& truth) {
  Scene s = result;
  for (SceneObject& o : s.objects) {
    const int t = truth.find_object(o.id);
    if (t >= 0 && truth.objects[t].box3d) o.box3d = truth.objects[t].box3d;
  }
  for (SceneHuman& h : s.humans) {
    const int t = truth.find_human(h.id);
    if (t >= 0 && truth.humans[t].pose) h.pose = truth.humans[t].pose;
  }
  if (truth.has_rotation) {
    s.camera.cam_from_world = truth.camera.cam_from_world;
    s.has_rotation = true;
  }
  if (truth.layout) s.layout = truth.layout;
  return s;
}

double scene_energy(const Scene& scene, const InferOptions& options, TermValues* terms) {
  ConvertedScene c = to_problem(scene, CategoryTable::builtin());
  // The walls' and yaws' priors and the 3D evidence are about the state inference
  // started from, which a lone document does not have; its own would score 0 for every
  // scene alike.
  c.problem.has_layout_observation = false;
  c.problem.yaw_init_std_rad = 0;
  c.problem.hoi_outlier_nats = options.hoi_outlier_nats;
  c.problem.human_collision_fraction = options.human_collision_fraction;
  EnergyModel model(options.weights, HoiPriors::builtin(),
                    options.objects_2d_hull ? Object2dShape::kHull : Object2dShape::kRect);
  if (!options.use_physics) {
    model.set_enabled(kSupport, false);
    model.set_enabled(kCollision, false);
  }
  if (!options.use_hoi) model.set_enabled(kHoi, false);
  model.bind(c.problem, c.state);
  const StateView view(c.state);
  if (terms) *terms = model.terms(view);
  return model.total(view);
}

BenchResult run_bench(int count, const std::function<BenchCase(int)>& make_case, const BenchOptions& options,
                      const std::function<void(int, int)>& progress) {
  std::string why;
  if (!options.validate(&why)) throw std::invalid_argument(why);
  BenchResult result;
  result.threads = std::max(1, std::min(options.threads, count));
  result.diagnosed = options.diagnose;
  result.scenes.resize(std::max(count, 0));
  const auto start = std::chrono::steady_clock::now();
  std::atomic<int> next{0}, done{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&]() {
    for (int k = next++; k < count; k = next++) {
      try {
        result.scenes[k] = run_case(make_case(k), options, k);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = count;  // stop handing out work
      }
      const int d = ++done;
      if (progress) progress(d, count);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < result.threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // In scene order, whatever order the threads finished in.
  for (const SceneBench& s : result.scenes)
    for (int v = 0; v < kNumVariants; ++v) result.total[v].merge(s.sums[v]);
  return result;
}

}  // namespace holistic
