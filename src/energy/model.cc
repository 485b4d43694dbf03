#include "energy/model.h"

#include <cmath>

#include "energy/collision.h"
#include "energy/evidence.h"
#include "energy/hoi.h"
#include "energy/human_2d.h"
#include "energy/object_2d.h"
#include "energy/prior.h"
#include "energy/support.h"

namespace holistic {

std::string_view term_name(int t) {
  static constexpr std::array<std::string_view, kNumTerms> names = {
      "support", "collision", "hoi", "objects_2d", "humans_2d", "prior", "evidence"};
  return names[t];
}

double EnergyWeights::operator[](int t) const {
  switch (t) {
    case kSupport: return support;
    case kCollision: return collision;
    case kHoi: return hoi;
    case kObjects2d: return objects_2d;
    case kHumans2d: return humans_2d;
    case kPrior: return prior;
    case kEvidence: return evidence;
  }
  return 0.0;
}

bool EnergyWeights::validate(std::string* error) const {
  for (int t = 0; t < kNumTerms; ++t) {
    const double w = (*this)[t];
    if (!std::isfinite(w) || w < 0) {
      if (error) *error = "weight of term '" + std::string(term_name(t)) + "' must be finite and >= 0";
      return false;
    }
  }
  return true;
}

EnergyModel::EnergyModel(const EnergyWeights& weights, const HoiPriors& priors, Object2dShape shape)
    : weights_(weights) {
  for (int t = 0; t < kNumTerms; ++t) weight_of_[t] = weights_[t];
  terms_[kSupport] = std::make_unique<SupportTerm>();
  terms_[kCollision] = std::make_unique<CollisionTerm>();
  terms_[kHoi] = std::make_unique<HoiTerm>(priors);
  terms_[kObjects2d] = std::make_unique<Object2dTerm>(shape);
  terms_[kHumans2d] = std::make_unique<Human2dTerm>();
  terms_[kPrior] = std::make_unique<PriorTerm>();
  terms_[kEvidence] = std::make_unique<EvidenceTerm>();
  enabled_.fill(true);
}

void EnergyModel::bind(const Problem& problem, const SceneState& state) {
  for (auto& t : terms_) {
    t->bind(problem, state);
    t->track_state(&state);
  }
  const int n = problem.num_nodes();
  tracked_ = &state;
  local_cache_.assign(n, 0.0);
  local_fresh_.assign(n, 0);
  node_terms_.assign(n, {});
  node_term_count_.assign(n, 0);
  for (NodeId node = 0; node < n; ++node)
    for (int t = 0; t < kNumTerms; ++t)
      if (enabled_[t] && weights_[t] != 0.0 && terms_[t]->reads(node))
        node_terms_[node][node_term_count_[node]++] = static_cast<std::int8_t>(t);
}

TermValues EnergyModel::terms(const StateView& view) const {
  TermValues v{};
  for (int t = 0; t < kNumTerms; ++t) v[t] = terms_[t]->value(view);
  return v;
}

double EnergyModel::total(const StateView& view) const {
  double sum = 0.0;
  for (int t = 0; t < kNumTerms; ++t)
    if (enabled_[t] && weights_[t] != 0.0) sum += weights_[t] * terms_[t]->value(view);
  return sum;
}

double EnergyModel::local(const StateView& view, NodeId node) const {
  const bool cache = tracked_ && view.shows(*tracked_);
  if (cache && local_fresh_[node]) return local_cache_[node];
  double sum = 0.0;
  const int count = node_term_count_[node];
  for (int k = 0; k < count; ++k) {
    const int t = node_terms_[node][k];
    sum += weight_of_[t] * terms_[t]->local(view, node);
  }
  if (cache) {
    local_cache_[node] = sum;
    local_fresh_[node] = 1;
  }
  return sum;
}

void EnergyModel::local_pair(const StateView& a, const StateView& b, NodeId node, double* value_a,
                             double* value_b) const {
  if (tracked_ && (a.shows(*tracked_) || b.shows(*tracked_))) {
    *value_a = local(a, node);
    *value_b = local(b, node);
    return;
  }
  double sa = 0.0, sb = 0.0;
  const int count = node_term_count_[node];
  for (int k = 0; k < count; ++k) {
    const int t = node_terms_[node][k];
    double va, vb;
    terms_[t]->local_pair(a, b, node, &va, &vb);
    sa += weight_of_[t] * va;
    sb += weight_of_[t] * vb;
  }
  *value_a = sa;
  *value_b = sb;
}

void EnergyModel::commit(const SceneState& state, NodeId node) {
  // Every term says whose values change, the disabled ones too (cheap, and a term's
  // reads do not depend on its switch).
  if (tracked_ == &state)
    for (auto& t : terms_) t->forget_dependents(state, node, local_fresh_.data(), static_cast<int>(local_fresh_.size()));
  else
    std::fill(local_fresh_.begin(), local_fresh_.end(), 0);
  for (auto& t : terms_) t->commit(state, node);
}

void EnergyModel::commit(const SceneState& state, NodeId node, double local_after) {
  commit(state, node);
  if (tracked_ == &state) {
    local_cache_[node] = local_after;
    local_fresh_[node] = 1;
  }
}

void EnergyModel::commit_all(const SceneState& state) {
  std::fill(local_fresh_.begin(), local_fresh_.end(), 0);
  for (NodeId n = 0; n < static_cast<NodeId>(local_fresh_.size()); ++n)
    for (auto& t : terms_) t->commit(state, n);
}

}  // namespace holistic
