// Speed of `holistic render` (issue 5's figure): a 20-object, 2-person room drawn as
// overlay.png, topdown.png and scene.glb, each on its own (drawing and encoding, no disk)
// and all outputs together, as render_outputs() produces them for the command.
#include <benchmark/benchmark.h>

#include "render/image_io.h"
#include "render/gltf.h"
#include "render/overlay.h"
#include "render/render.h"
#include "render/style.h"
#include "render/topdown.h"
#include "synth/builder.h"

namespace holistic::render {
namespace {

const Scene& room20() {
  static const Scene s = [] {
    Scene scene = make_random_scene(20, 2, 7);
    project_observations(&scene);
    return scene;
  }();
  return s;
}

void BM_OverlayPng(benchmark::State& st) {
  const Scene& s = room20();
  for (auto _ : st) benchmark::DoNotOptimize(encode_png(render_overlay(s, cv::Mat())));
}
BENCHMARK(BM_OverlayPng)->Unit(benchmark::kMillisecond);

void BM_TopdownPng(benchmark::State& st) {
  const Scene& s = room20();
  for (auto _ : st) benchmark::DoNotOptimize(encode_png(render_topdown(s).image));
}
BENCHMARK(BM_TopdownPng)->Unit(benchmark::kMillisecond);

void BM_Glb(benchmark::State& st) {
  const Scene& s = room20();
  for (auto _ : st) benchmark::DoNotOptimize(scene_to_glb(s));
}
BENCHMARK(BM_Glb)->Unit(benchmark::kMillisecond);

// Everything the command writes except the copied three.js bundle: overlay, top-down,
// glb, ply and viewer.html (no trace).
void BM_AllOutputs(benchmark::State& st) {
  const Scene& s = room20();
  RenderInputs in;
  in.scene = &s;
  in.title = "room20.json";
  for (auto _ : st) benchmark::DoNotOptimize(render_outputs(in));
}
BENCHMARK(BM_AllOutputs)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace holistic::render
