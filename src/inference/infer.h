// Joint inference (the paper's Algorithm 1): from a scene with 2D observations and a
// rough 3D state to the MAP parse graph, in four phases:
//   1. physics + likelihood, no interactions (annealed MCMC, support re-chosen);
//   2. match each person's confident interactions to objects;
//   3. the full energy (annealed MCMC);
//   4. top-down sampling of interacted objects the detector missed, then refinement.
// The same scene, options and seed give the same result, bit for bit.
#pragma once

#include <string>
#include <vector>

#include "energy/model.h"
#include "inference/contact.h"
#include "inference/options.h"
#include "inference/sampler.h"
#include "scene/scene.h"

namespace holistic {

struct PhaseReport {
  std::string name;
  std::int64_t proposals = 0;
  std::int64_t accepted = 0;
  double energy_before = 0.0, energy_after = 0.0;
  int matched = 0;   // phase 2: interactions matched; phase 4: objects created
};

struct InferReport {
  TermValues terms_before{}, terms_after{};  // unweighted
  double total_before = 0.0, total_after = 0.0;  // weighted
  std::vector<PhaseReport> phases;
  std::int64_t proposals = 0;
  ContactReport contact;  // the final contact step (options.rest_on_supports)
  std::vector<TraceRow> trace;  // when options.record_trace
};

struct InferResult {
  Scene scene;  // the input with box3d, joints3d, camera, layout, relations, energy filled
  InferReport report;
};

// Throws std::invalid_argument when the options do not validate, SceneNotReady when the
// scene lacks a 3D state. Never throws from inside the sampling loop.
InferResult infer(const Scene& scene, const InferOptions& options);

// The trace as CSV: phase,iteration,temperature,total,<term>... (unweighted terms).
std::string trace_csv(const std::vector<TraceRow>& trace);

}  // namespace holistic
