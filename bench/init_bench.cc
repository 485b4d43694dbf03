// `holistic init` speed: the whole step on a 10-object, 2-person synthetic scene
// (observations only), and its scene stages alone.
#include <benchmark/benchmark.h>

#include "init/scene_init.h"
#include "synth/builder.h"

namespace holistic {
namespace {

Scene observations(int objects, int humans, std::uint64_t seed) {
  return observations_only(make_random_scene(objects, humans, seed));
}

// Seeds whose scenes keep all 10 objects and both people in view.
const std::vector<Scene>& scenes() {
  static const std::vector<Scene> all = [] {
    std::vector<Scene> v;
    for (std::uint64_t seed = 1; v.size() < 8 && seed < 200; ++seed) {
      Scene s = observations(10, 2, seed);
      int people = 0;
      for (const SceneHuman& h : s.humans) people += h.keypoint_layout.has_value();
      if (s.objects.size() == 10 && people == 2) v.push_back(std::move(s));
    }
    return v;
  }();
  return all;
}

void BM_InitScene(benchmark::State& state) {
  const SceneInitOptions options;
  size_t k = 0;
  double camera = 0, objects = 0, humans = 0, layout = 0;
  for (auto _ : state) {
    InitResult r = init_scene(scenes()[k++ % scenes().size()], options);
    benchmark::DoNotOptimize(r.scene.objects.data());
    camera += r.report.camera_ms;
    objects += r.report.objects_ms;
    humans += r.report.humans_ms;
    layout += r.report.layout_ms;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["camera_ms"] = camera / n;
  state.counters["objects_ms"] = objects / n;
  state.counters["people_ms"] = humans / n;
  state.counters["room_relations_ms"] = layout / n;
  state.SetLabel("10 objects, 2 people");
}
BENCHMARK(BM_InitScene)->Unit(benchmark::kMillisecond);

void BM_CameraFirstPass(benchmark::State& state) {
  const CameraInitOptions options;
  size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(estimate_camera(scenes()[k++ % scenes().size()], options).pitch_rad);
}
BENCHMARK(BM_CameraFirstPass)->Unit(benchmark::kMillisecond);

void BM_ObjectsAtKnownCamera(benchmark::State& state) {
  const ObjectInitOptions options;
  size_t k = 0;
  for (auto _ : state) {
    Scene s = scenes()[k++ % scenes().size()];
    s.camera.cam_from_world = cam_from_world_from_pitch_roll(-0.35, 0.0);
    benchmark::DoNotOptimize(init_objects(&s, -1.4, options).objects.size());
  }
}
BENCHMARK(BM_ObjectsAtKnownCamera)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace holistic
