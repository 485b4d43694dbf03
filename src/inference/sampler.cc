#include "inference/sampler.h"

#include <algorithm>
#include <cmath>

namespace holistic {

Sampler::Sampler(const Problem& problem, EnergyModel& model, SceneState* state,
                 const InferOptions& options, Rng* rng)
    : problem_(problem), model_(model), state_(state), options_(options), rng_(rng) {
  resync();
}

void Sampler::resync() {
  const StateView view(*state_);
  energy_ = model_.total(view);
  if (trace_) trace_terms_ = model_.terms(view);
}

void Sampler::set_trace(std::vector<TraceRow>* trace) {
  trace_ = trace;
  if (trace_) trace_terms_ = model_.terms(StateView(*state_));
}

void Sampler::run(const PhaseSchedule& schedule, int begin, int end, int phase_id) {
  const int n = std::max(schedule.iterations, 1);
  const double ratio = schedule.t_end / schedule.t_start;
  for (int it = begin; it < end; ++it) {
    const double progress = static_cast<double>(it) / n;
    const double t = schedule.t_start * std::pow(ratio, progress);
    // Steps shrink as the chain cools, so late proposals refine instead of jump.
    const double step_scale =
        std::max(options_.steps.min_step_fraction, std::sqrt(t / schedule.t_start));
    if (step(t, step_scale) && trace_) {
      TraceRow row;
      row.phase = phase_id;
      row.iteration = it;
      row.temperature = t;
      row.total = energy_;
      row.terms = trace_terms_;
      trace_->push_back(row);
    }
  }
}

bool Sampler::step(double temperature, double step_scale) {
  const Move move = draw_move(problem_, options_, step_scale, *rng_);
  const NodeId node = move.node;
  ++stats_.proposals;

  load_node(*state_, problem_, node, &plus_);
  minus_ = plus_;
  apply_move(problem_, move, +1.0, &plus_);
  apply_move(problem_, move, -1.0, &minus_);

  const StateView before(*state_);
  const double e0 = model_.local(before, node);
  const double d_plus = model_.local(StateView(*state_, problem_, node, plus_), node) - e0;
  const double d_minus = model_.local(StateView(*state_, problem_, node, minus_), node) - e0;

  const double p = options_.downhill_probability;
  // Which direction is downhill; a tie picks either with probability 1/2.
  auto choice_probability = [&](double chosen, double other) {
    if (chosen < other) return p;
    if (chosen > other) return 1.0 - p;
    return 0.5;
  };
  const bool take_plus = [&] {
    const double q_plus = choice_probability(d_plus, d_minus);
    return rng_->uniform() < q_plus;
  }();
  const double sign = take_plus ? 1.0 : -1.0;
  const double d = take_plus ? d_plus : d_minus;
  const double q_forward = take_plus ? choice_probability(d_plus, d_minus)
                                     : choice_probability(d_minus, d_plus);
  if (!(d < INFINITY)) return false;  // infeasible or NaN: never accepted

  // From the proposed state, the reverse proposal picks between the current state
  // (energy -d relative to it) and one more step beyond (d_twice - d). Its probability
  // is only needed when the acceptance test is not already decided by the bounds.
  const double boltzmann = std::exp(-d / temperature);
  const double u = rng_->uniform();
  const double accept_low = std::min(1.0, (1.0 - p) / q_forward * boltzmann);
  const double accept_high = std::min(1.0, p / q_forward * boltzmann);
  bool accept;
  if (u < accept_low) {
    accept = true;
  } else if (u >= accept_high) {
    accept = false;
  } else {
    twice_ = take_plus ? plus_ : minus_;
    apply_move(problem_, move, sign, &twice_);
    const double d_twice = model_.local(StateView(*state_, problem_, node, twice_), node) - e0;
    // Reverse choice: "back" has energy 0 - d, "beyond" has d_twice - d (relative to x').
    const double q_reverse = choice_probability(-d, d_twice - d);
    accept = u < std::min(1.0, q_reverse / q_forward * boltzmann);
  }
  if (!accept) return false;

  const NodeValue& chosen = take_plus ? plus_ : minus_;
  if (trace_) {
    const StateView after(*state_, problem_, node, chosen);
    for (int t = 0; t < kNumTerms; ++t)
      trace_terms_[t] += model_.term(t).local(after, node) - model_.term(t).local(before, node);
  }
  store_node(chosen, problem_, node, state_);
  model_.commit(*state_, node);
  energy_ += d;
  ++stats_.accepted;
  if (d > 0) ++stats_.uphill_accepted;
  return true;
}

}  // namespace holistic
