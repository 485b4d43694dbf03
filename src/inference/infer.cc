#include "inference/infer.h"

#include <sstream>
#include <stdexcept>

#include "energy/hoi_prior.h"
#include "inference/convert.h"
#include "inference/relations.h"
#include "inference/rng.h"

namespace holistic {
namespace {

class Pipeline {
 public:
  Pipeline(const Scene& scene, const InferOptions& options)
      : options_(options), categories_(CategoryTable::builtin()), priors_(HoiPriors::builtin()),
        converted_(to_problem(scene, categories_, priors_)),
        model_(options.weights, priors_, options.objects_2d_hull ? Object2dShape::kHull : Object2dShape::kRect),
        rng_(options.seed) {
    if (!options.use_physics) {
      model_.set_enabled(kSupport, false);
      model_.set_enabled(kCollision, false);
    }
    if (!options.use_hoi) converted_.problem.hoi.clear();
    converted_.problem.layout_wall_std_m = options.layout_wall_std_m;
    converted_.problem.yaw_init_std_rad = options.yaw_init_std_rad;
    converted_.problem.size_prior_nu = options.size_prior_nu;
    converted_.problem.hoi_outlier_nats = options.hoi_outlier_nats;
    converted_.problem.human_collision_fraction = options.human_collision_fraction;
    set_evidence(scene, options.evidence, &converted_);
  }

  InferReport run() {
    Problem& P = converted_.problem;
    SceneState& S = converted_.state;
    // Phase 1 leaves the interaction energy out, but a person sitting in a chair must not
    // push it away as a collision: interactions matched on the initial state hold the
    // relations (collision exemptions, who sits on what) until phase 2 re-matches them.
    if (options_.use_hoi)
      match_interactions(S, options_, priors_, categories_, converted_.fixed_hoi_edges, &P);
    if (!converted_.support_given || options_.use_hoi) choose_support(S, options_, categories_, &P);
    model_.bind(P, S);
    settle_on_supports(P, options_, model_, &S);
    Sampler sampler(P, model_, &S, options_, &rng_);
    if (options_.record_trace) sampler.set_trace(&report_.trace);
    report_.terms_before = model_.terms(StateView(S));
    report_.total_before = sampler.energy();

    // Phase 1: interactions play no part yet. Objects in someone's hands are held where
    // they are: with no support and a 10 cm box, nothing else fixes their depth, and a
    // free random walk would carry them out of reach of the matching in phase 2.
    model_.set_enabled(kHoi, false);
    P.reset_movable();
    std::erase_if(P.movable, [&](NodeId n) {
      if (!P.is_object_node(n)) return false;
      for (const HoiEdge& e : P.hoi)
        if (e.object == P.object_index(n) && (e.action == kRead || e.action == kCall || e.action == kHold))
          return true;
      return false;
    });
    rebind(sampler);
    anneal(sampler, options_.phase1, 1, "physics_and_likelihood");
    P.reset_movable();

    if (options_.use_hoi) {
      PhaseReport p2{"match_interactions"};
      p2.energy_before = sampler.energy();
      p2.matched = match_interactions(S, options_, priors_, categories_, converted_.fixed_hoi_edges, &P);
      choose_support(S, options_, categories_, &P);
      model_.set_enabled(kHoi, true);
      rebind(sampler);
      settle(sampler);
      p2.energy_after = sampler.energy();
      report_.phases.push_back(p2);
    } else if (!converted_.support_given) {
      // The ablation leaves the interactions out, not the physics: the supports are
      // chosen again on phase 1's state, as the full model does between its phases.
      choose_support(S, options_, categories_, &P);
      rebind(sampler);
      settle(sampler);
    }
    anneal(sampler, options_.phase3, 3, "full_energy");

    if (options_.use_hoi) {
      const int before = P.num_objects();
      created_ = sample_top_down(options_, priors_, categories_, &S, &P);
      if (!created_.empty()) {
        choose_support(S, options_, categories_, &P);
        P.reset_movable();
        rebind(sampler);
        settle(sampler);
        anneal(sampler, options_.phase4, 4, "top_down_refine");
        report_.phases.back().matched = P.num_objects() - before;
      }
    }
    if (options_.use_physics && options_.rest_on_supports) report_.contact = rest_on_supports(options_, model_, &P, &S);
    report_.terms_after = model_.terms(StateView(S));
    report_.total_after = model_.total(StateView(S));
    report_.proposals = sampler.stats().proposals;
    return report_;
  }

  const ConvertedScene& converted() const { return converted_; }
  const std::vector<TopDownObject>& created() const { return created_; }

 private:
  void rebind(Sampler& sampler) {
    model_.bind(converted_.problem, converted_.state);
    sampler.resync();
  }

  // Objects whose new parent is a slide away are moved onto it when that lowers the
  // energy; the chain alone would take many small steps against the 2D term to get there.
  void settle(Sampler& sampler) {
    if (settle_on_supports(converted_.problem, options_, model_, &converted_.state) > 0) sampler.resync();
  }

  void anneal(Sampler& sampler, const PhaseSchedule& schedule, int phase_id, const char* name) {
    PhaseReport rep{name};
    rep.energy_before = sampler.energy();
    const SamplerStats start = sampler.stats();
    const int chunk = options_.support_reselect_every > 0 ? options_.support_reselect_every
                                                          : std::max(schedule.iterations, 1);
    for (int begin = 0; begin < schedule.iterations; begin += chunk) {
      const int end = std::min(schedule.iterations, begin + chunk);
      sampler.run(schedule, begin, end, phase_id);
      if (options_.support_reselect_every > 0 && end < schedule.iterations &&
          choose_support(converted_.state, options_, categories_, &converted_.problem)) {
        rebind(sampler);
        settle(sampler);
      }
    }
    sampler.resync();  // drop accumulated rounding
    rep.energy_after = sampler.energy();
    rep.proposals = sampler.stats().proposals - start.proposals;
    rep.accepted = sampler.stats().accepted - start.accepted;
    report_.phases.push_back(rep);
  }

  const InferOptions& options_;
  const CategoryTable& categories_;
  const HoiPriors& priors_;
  ConvertedScene converted_;
  EnergyModel model_;
  Rng rng_;
  InferReport report_;
  std::vector<TopDownObject> created_;
};

}  // namespace

InferResult infer(const Scene& scene, const InferOptions& options) {
  std::string why;
  if (!options.validate(&why)) throw std::invalid_argument(why);
  Pipeline pipeline(scene, options);
  InferResult result;
  result.report = pipeline.run();
  result.scene = scene;
  const Problem& P = pipeline.converted().problem;
  const CategoryTable& categories = CategoryTable::builtin();
  int next_id = 1;
  for (const TopDownObject& t : pipeline.created()) {
    SceneObject o;
    do {
      o.id = "td" + std::to_string(next_id++);
    } while (result.scene.find_object(o.id) >= 0 || result.scene.find_human(o.id) >= 0);
    o.category = P.objects[t.object_index].category;
    o.label = categories[o.category].name;
    o.score = P.objects[t.object_index].score;
    o.source = "top_down";
    result.scene.objects.push_back(o);
  }
  from_state(pipeline.converted().state, P, &result.scene);
  const InferReport& r = result.report;
  result.scene.energy_terms.clear();
  for (int t = 0; t < kNumTerms; ++t) result.scene.energy_terms[std::string(term_name(t))] = r.terms_after[t];
  result.scene.energy_total = r.total_after;
  nlohmann::json phases = nlohmann::json::array();
  for (const PhaseReport& p : r.phases)
    phases.push_back({{"name", p.name}, {"proposals", p.proposals}, {"accepted", p.accepted},
                      {"energy_before", p.energy_before}, {"energy_after", p.energy_after},
                      {"matched", p.matched}});
  result.scene.meta["seed"] = options.seed;
  result.scene.meta["phases"] = phases;
  result.scene.meta["contact"] = {{"moved", r.contact.moved},
                                   {"supports_added", r.contact.supports_added},
                                   {"max_shift_m", r.contact.max_shift_m}};
  result.scene.meta["ablation"] = {{"use_hoi", options.use_hoi}, {"use_physics", options.use_physics}};
  return result;
}

std::string trace_csv(const std::vector<TraceRow>& trace) {
  std::ostringstream out;
  out.precision(10);
  out << "phase,iteration,temperature,total";
  for (int t = 0; t < kNumTerms; ++t) out << ',' << term_name(t);
  out << '\n';
  for (const TraceRow& r : trace) {
    out << r.phase << ',' << r.iteration << ',' << r.temperature << ',' << r.total;
    for (double v : r.terms) out << ',' << v;
    out << '\n';
  }
  return out.str();
}

}  // namespace holistic
