// The benchmark behind the paper's Tables 1-3: every scene is scored in its initial state
// and after inference with the full model, without interactions (w/o HOI) and without
// physics (w/o physics), on all cores. Results do not depend on thread scheduling: each
// scene's runs are independent and sums are merged in scene order.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "energy/model.h"
#include "eval/metrics.h"
#include "inference/options.h"
#include "scene/scene.h"

namespace holistic {

struct BenchCase {
  std::string name;
  Scene initial;  // observations plus a rough 3D state (init.json)
  Scene truth;    // gt.json
};

enum BenchVariant : int { kInitialState = 0, kFullModel, kWithoutHoi, kWithoutPhysics, kNumVariants };
std::string_view variant_name(int variant);  // "initial", "full", "no_hoi", "no_physics"

struct BenchOptions {
  InferOptions infer;  // the full model; scene k runs with seed infer.seed + k
  int threads = 2;
  EvalOptions eval;
  // Also score each inferred scene's energy with its parts (objects matched by id,
  // people, camera, layout) moved to the truth: a truth of lower energy than the result
  // means the sampler fell short, a higher one that the model prefers the wrong scene.
  bool diagnose = false;
  bool keep_scenes = false;  // keep every variant's scene and the truth in SceneBench
  bool validate(std::string* error) const;
};

struct EnergyCheck {
  TermValues result{}, truth{};        // unweighted terms
  double result_total = 0, truth_total = 0;  // weighted, over the variant's enabled terms
};

struct SceneBench {
  std::string name;
  std::array<EvalSums, kNumVariants> sums;
  std::array<EnergyCheck, kNumVariants> energy;  // filled by diagnose for inferred variants
  std::array<Scene, kNumVariants> scenes;        // with keep_scenes: initial state, results
  Scene truth;                                   // with keep_scenes
};

struct BenchResult {
  std::array<EvalSums, kNumVariants> total;
  std::vector<SceneBench> scenes;  // in case order
  double seconds = 0;
  int threads = 1;
  bool diagnosed = false;
};

// Runs `count` cases, made on the worker threads by make_case(k) (which must be safe to
// call concurrently). progress(done, count) is called after each scene, from any thread.
BenchResult run_bench(int count, const std::function<BenchCase(int)>& make_case, const BenchOptions& options,
                      const std::function<void(int, int)>& progress = {});

// Tables 1-3, the physics comparison and the throughput, as text.
std::string bench_tables(const BenchResult& result);
// Per variant the flat metrics of summary_json, Table 3 per interaction type, the
// throughput and (when diagnosed) the energy comparison.
nlohmann::json bench_json(const BenchResult& result);

// The scene `result` with its objects matched by id, its people, camera and layout set
// to the truth's (relations and anything else kept), for energy comparisons.
Scene truth_in(const Scene& result, const Scene& truth);
// The energy of a scene under its own relations: unweighted terms and the weighted total
// with the options' ablations applied.
double scene_energy(const Scene& scene, const InferOptions& options, TermValues* terms);

}  // namespace holistic
