#include "inference/sampler.h"

#include <algorithm>
#include <cmath>

#include "geometry/rotation.h"

namespace holistic {
namespace {

// Copies what a move of `node` starts from: the member of a NodeValue that the node
// uses, and of a person only the pose, since a move rebuilds the rest (a whole person
// is over a kilobyte, its pose 450 bytes, a box 56).
void copy_node_value(const Problem& problem, NodeId node, const NodeValue& from, NodeValue* to) {
  if (node == kCameraNode) to->camera = from.camera;
  else if (node == kLayoutNode || problem.is_object_node(node)) to->box = from.box;
  else to->human.pose = from.human.pose;
}

bool is_translation(Dynamic d) {
  return d == Dynamic::kTranslateX || d == Dynamic::kTranslateY || d == Dynamic::kTranslateZ ||
         d == Dynamic::kTranslateDepth;
}

}  // namespace

Sampler::Sampler(const Problem& problem, EnergyModel& model, SceneState* state,
                 const InferOptions& options, Rng* rng)
    : problem_(problem), model_(model), state_(state), options_(options), rng_(rng) {
  resync();
}

void Sampler::resync() {
  // Scratch states for the global move, sized once so copies into them never allocate.
  scratch_plus_ = *state_;
  scratch_minus_ = *state_;
  scratch_twice_ = *state_;
  shapes_.assign(state_->humans.size(), HumanShape{});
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
  // t = t_start ratio^(it / n) and the step scale sqrt(t / t_start), advanced by one
  // factor per proposal (a pow and a sqrt per proposal were 3 % of its cost).
  const double per_step = std::pow(ratio, 1.0 / n), per_step_sqrt = std::sqrt(per_step);
  double t = schedule.t_start * std::pow(ratio, static_cast<double>(begin) / n);
  double cooling = std::sqrt(t / schedule.t_start);
  for (int it = begin; it < end; ++it, t *= per_step, cooling *= per_step_sqrt) {
    // Steps shrink as the chain cools, so late proposals refine instead of jump.
    const double step_scale = std::max(options_.steps.min_step_fraction, cooling);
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

template <typename Beyond>
int Sampler::decide(double temperature, double d_plus, double d_minus, Beyond&& beyond) {
  const double p = options_.downhill_probability;
  // Which direction is downhill; a tie picks either with probability 1/2.
  auto choice_probability = [&](double chosen, double other) {
    if (chosen < other) return p;
    if (chosen > other) return 1.0 - p;
    return 0.5;
  };
  const bool take_plus = rng_->uniform() < choice_probability(d_plus, d_minus);
  const double d = take_plus ? d_plus : d_minus;
  const double q_forward = take_plus ? choice_probability(d_plus, d_minus)
                                     : choice_probability(d_minus, d_plus);
  if (!(d < INFINITY)) return 0;  // infeasible or NaN: never accepted

  // From the proposed state, the reverse proposal picks between the current state
  // (energy -d relative to it) and one more step beyond. Its probability is only needed
  // when the acceptance test is not already decided by its two possible values.
  const double boltzmann = std::exp(-d / temperature);
  const double u = rng_->uniform();
  if (u < std::min(1.0, (1.0 - p) / q_forward * boltzmann)) return take_plus ? 1 : -1;
  if (u >= std::min(1.0, p / q_forward * boltzmann)) return 0;
  const double d_beyond = beyond(take_plus ? 1.0 : -1.0);
  const double q_reverse = choice_probability(-d, d_beyond - d);
  if (u < std::min(1.0, q_reverse / q_forward * boltzmann)) return take_plus ? 1 : -1;
  return 0;
}

bool Sampler::step(double temperature, double step_scale) {
  ++stats_.proposals;
  if (options_.scene_scale_probability > 0 &&
      rng_->uniform() < options_.scene_scale_probability * crowd_factor(problem_))
    return global_step(temperature, step_scale);
  const Move move = draw_move(problem_, options_, step_scale, *rng_);
  const NodeId node = move.node;

  // A translated person keeps its shape: placed, not rebuilt.
  const HumanShape* shape = nullptr;
  if (problem_.is_human_node(node)) {
    const int j = problem_.human_index(node);
    const HumanPose& pose = state_->humans[j].pose;
    plus_.human.pose = pose;
    if (is_translation(move.dynamic)) {
      if (!shapes_[j].fits(pose)) shapes_[j] = HumanShape::of(pose);
      shape = &shapes_[j];
    }
  } else {
    load_node(*state_, problem_, node, &plus_);
  }
  copy_node_value(problem_, node, plus_, &minus_);
  apply_move(problem_, move, +1.0, &plus_, shape);
  apply_move(problem_, move, -1.0, &minus_, shape);

  const StateView before(*state_);
  const double e0 = model_.local(before, node);
  double e_plus, e_minus;
  model_.local_pair(StateView(*state_, problem_, node, plus_), StateView(*state_, problem_, node, minus_),
                    node, &e_plus, &e_minus);
  const double d_plus = e_plus - e0, d_minus = e_minus - e0;
  const int sign = decide(temperature, d_plus, d_minus, [&](double dir) {
    copy_node_value(problem_, node, dir > 0 ? plus_ : minus_, &twice_);
    apply_move(problem_, move, dir, &twice_, shape);
    return model_.local(StateView(*state_, problem_, node, twice_), node) - e0;
  });
  if (sign == 0) return false;

  const NodeValue& chosen = sign > 0 ? plus_ : minus_;
  if (trace_) {
    const StateView after(*state_, problem_, node, chosen);
    for (int t = 0; t < kNumTerms; ++t)
      trace_terms_[t] += model_.term(t).local(after, node) - model_.term(t).local(before, node);
  }
  store_node(chosen, problem_, node, state_);
  // The accepted value's local energy is the next proposal's e0 for this node.
  model_.commit(*state_, node, sign > 0 ? e_plus : e_minus);
  const double d = sign > 0 ? d_plus : d_minus;
  energy_ += d;
  ++stats_.accepted;
  if (d > 0) ++stats_.uphill_accepted;
  return true;
}

namespace {

void scale_scene(const SceneState& from, double factor, SceneState* to) {
  // (factor 1 is a plain copy, used to take an accepted scratch state)
  to->camera = from.camera;
  to->layout = from.layout;
  to->layout.center *= factor;
  to->layout.size *= factor;
  for (size_t i = 0; i < from.objects.size(); ++i) {
    to->objects[i] = from.objects[i];
    to->objects[i].center *= factor;
    to->objects[i].size *= factor;
  }
  for (size_t j = 0; j < from.humans.size(); ++j) {
    to->humans[j] = from.humans[j];
    to->humans[j].pose.pelvis_in_world *= factor;
    to->humans[j].pose.scale *= factor;
    to->humans[j].update();
  }
}

}  // namespace

void tilt_scene(const SceneState& from, bool roll, double delta, SceneState* to) {
  const CameraState& c = from.camera;
  // world_from_cam = Rx(pitch) Ry(roll) A^T, so the new camera sees world point M X where
  // the old one saw X: M = Rx(delta) for pitch, Rx(pitch) Ry(delta) Rx(-pitch) for roll.
  const Mat3 M = roll ? Mat3(rot_x(c.pitch_rad) * rot_y(delta) * rot_x(-c.pitch_rad)) : rot_x(delta);
  to->camera.set(c.camera.K, c.pitch_rad + (roll ? 0.0 : delta), c.roll_rad + (roll ? delta : 0.0));
  to->layout = from.layout;
  for (size_t i = 0; i < from.objects.size(); ++i) {
    to->objects[i] = from.objects[i];
    to->objects[i].center = M * from.objects[i].center;
  }
  for (size_t j = 0; j < from.humans.size(); ++j) {
    to->humans[j] = from.humans[j];
    to->humans[j].pose.pelvis_in_world = M * from.humans[j].pose.pelvis_in_world;
    to->humans[j].update();
  }
}

bool Sampler::global_step(double temperature, double step_scale) {
  // A share of the global moves tilts the camera with the scene, the rest scale it.
  const bool tilt = options_.tilt_move_fraction > 0 && rng_->uniform() < options_.tilt_move_fraction;
  const bool roll = tilt && rng_->uniform() < 0.5;
  const double base = tilt ? options_.steps.camera_rad : options_.steps.scene_scale_log;
  const double s = base * step_scale * (0.25 + std::abs(rng_->normal()));
  auto make = [&](double amount, SceneState* to) {
    if (tilt) tilt_scene(*state_, roll, amount, to);
    else scale_scene(*state_, std::exp(amount), to);
  };
  make(s, &scratch_plus_);
  make(-s, &scratch_minus_);
  const double e0 = model_.total(StateView(*state_));
  const double d_plus = model_.total(StateView(scratch_plus_)) - e0;
  const double d_minus = model_.total(StateView(scratch_minus_)) - e0;
  const int sign = decide(temperature, d_plus, d_minus, [&](double dir) {
    make(2.0 * dir * s, &scratch_twice_);
    return model_.total(StateView(scratch_twice_)) - e0;
  });
  if (sign == 0) return false;
  const SceneState& chosen = sign > 0 ? scratch_plus_ : scratch_minus_;
  scale_scene(chosen, 1.0, state_);
  model_.commit_all(*state_);
  energy_ = e0 + (sign > 0 ? d_plus : d_minus);
  if (trace_) trace_terms_ = model_.terms(StateView(*state_));
  ++stats_.accepted;
  return true;
}

}  // namespace holistic
