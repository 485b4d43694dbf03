// Speed of the sampler (issues 2 and 11): proposals per second on rooms of 5 to 100
// objects with 1-4 people (objects/people 5/1, 10/2, 20/2, 20/4, 100/1, 100/4); full inference with the default schedule on a 10-object,
// 2-person scene; the incremental evaluation of one proposal against a full recompute.
#include <benchmark/benchmark.h>

#include "energy/model.h"
#include "inference/convert.h"
#include "inference/infer.h"
#include "inference/moves.h"
#include "inference/relations.h"
#include "inference/sampler.h"
#include "synth/builder.h"

namespace holistic {
namespace {

struct Prepared {
  ConvertedScene c;
  InferOptions options;
  explicit Prepared(int objects, int humans) {
    const Scene init = perturb_scene(make_random_scene(objects, humans, 3), {});
    c = to_problem(init, CategoryTable::builtin());
    choose_support(c.state, options, CategoryTable::builtin(), &c.problem);
  }
};

// Proposals per second of the MH sampler (each proposal scores both directions of a
// move and, when the acceptance test needs it, one step beyond). The proposals run in
// blocks of kBlock, as infer() runs them (a block per support re-choice): a call per
// proposal would time run()'s set-up (two pow and a sqrt) with every proposal, which
// infer() pays once per block.
constexpr int kBlock = 1000;
void BM_Proposals(benchmark::State& st) {
  Prepared p(static_cast<int>(st.range(0)), static_cast<int>(st.range(1)));
  EnergyModel model(p.options.weights);
  model.bind(p.c.problem, p.c.state);
  Rng rng(1);
  Sampler sampler(p.c.problem, model, &p.c.state, p.options, &rng);
  const PhaseSchedule schedule{1000000, 0.1, 0.01};
  int it = 0;
  for (auto _ : st) {
    sampler.run(schedule, it % 1000000, it % 1000000 + kBlock, 1);
    it += kBlock;
  }
  st.SetItemsProcessed(st.iterations() * kBlock);
  st.counters["accept_rate"] = static_cast<double>(sampler.stats().accepted) / sampler.stats().proposals;
}
// A fixed number of proposals (500k): the chain's state, and with it the cost of a
// proposal, changes as it runs, so letting the library pick the count (it picked 616k in
// one run and 754k in the next) moved the figure by a third between identical binaries.
BENCHMARK(BM_Proposals)->Args({5, 1})->Args({10, 2})->Args({20, 2})->Args({20, 4})->Args({100, 1})->Args({100, 4})
    ->Iterations(500000 / kBlock);

// The default four-phase schedule end to end (scene conversion and writing back included).
void BM_FullInference(benchmark::State& st) {
  const Scene init = perturb_scene(make_random_scene(static_cast<int>(st.range(0)), static_cast<int>(st.range(1)), 3), {});
  InferOptions options;
  for (auto _ : st) benchmark::DoNotOptimize(infer(init, options));
  st.SetLabel("default schedule");
}
BENCHMARK(BM_FullInference)->Args({10, 2})->Unit(benchmark::kMillisecond);

// One proposal's scoring, incremental (only the terms reading the moved node) against a
// full recompute of the total energy, on the same random moves.
void BM_ScoreMove(benchmark::State& st) {
  Prepared p(static_cast<int>(st.range(0)), 2);
  EnergyModel model(p.options.weights);
  model.bind(p.c.problem, p.c.state);
  const bool incremental = st.range(1) != 0;
  Rng rng(2);
  NodeValue v;
  double sink = 0;
  for (auto _ : st) {
    const Move m = draw_move(p.c.problem, p.options, 1.0, rng);
    load_node(p.c.state, p.c.problem, m.node, &v);
    apply_move(p.c.problem, m, 1.0, &v);
    const StateView after(p.c.state, p.c.problem, m.node, v);
    sink += incremental ? model.local(after, m.node) - model.local(StateView(p.c.state), m.node)
                        : model.total(after) - model.total(StateView(p.c.state));
  }
  benchmark::DoNotOptimize(sink);
  st.SetLabel(incremental ? "incremental" : "full recompute");
}
BENCHMARK(BM_ScoreMove)->Args({10, 1})->Args({10, 0})->Args({100, 1})->Args({100, 0});

}  // namespace
}  // namespace holistic
