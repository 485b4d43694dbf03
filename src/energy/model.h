// The total energy: a weighted sum of the terms (the paper's eq. 1 with its balancing
// factors), and the node -> term index that lets a proposal re-score only the terms
// that read the moved node.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "energy/hoi_prior.h"
#include "energy/object_2d.h"
#include "energy/term.h"

namespace holistic {

enum TermId : int { kSupport = 0, kCollision, kHoi, kObjects2d, kHumans2d, kPrior, kEvidence, kNumTerms };
std::string_view term_name(int term);

// Balancing factors. Units: support per (1 + metre), collision per m^3, hoi per nat,
// objects_2d per (1 - GIoU), humans_2d per pixel, prior per nat, evidence per nat. objects_2d stays at 4
// though 8 fits amodal synthetic boxes better (depth 0.235 -> 0.232 m): a real
// detector's box of a table behind chairs stops above its hidden legs, and at 8 the fit
// to it lifts the table off the floor (0.28 m on Total3D demo 2).
struct EnergyWeights {
  double support = 2.0;
  double collision = 20.0;
  double hoi = 1.0;
  double objects_2d = 4.0;
  double humans_2d = 1.0;
  double prior = 0.5;
  double evidence = 1.0;
  // Each finite and >= 0; on failure returns false and says why.
  bool validate(std::string* error) const;
  double operator[](int term) const;
};

using TermValues = std::array<double, kNumTerms>;

class EnergyModel {
 public:
  explicit EnergyModel(const EnergyWeights& weights = {},
                       const HoiPriors& priors = HoiPriors::builtin(),
                       Object2dShape objects_2d_shape = Object2dShape::kRect);
  // Switches a term off (weight 0 and not read), for the ablations.
  void set_enabled(int term, bool enabled) { enabled_[term] = enabled; }
  bool enabled(int term) const { return enabled_[term]; }
  const EnergyWeights& weights() const { return weights_; }

  // Binds every term to the problem and builds the node index. Call again whenever the
  // problem's relations change. Allocates.
  void bind(const Problem& problem, const SceneState& state);

  // Unweighted value of each term.
  TermValues terms(const StateView& view) const;
  // Weighted total over the enabled terms.
  double total(const StateView& view) const;
  // Weighted sum over enabled terms of the parts that read `node`; the total changes by
  // local(after) - local(before) when only `node` moves. On a view of the bound state
  // itself (no node replaced) the value is cached per node until a commit of a node it
  // depends on: the sampler scores the moved node's current value on every proposal.
  double local(const StateView& view, NodeId node) const;
  // local() of two views at once (each bit for bit its own local()): a move's two
  // directions, scored with one walk over the node's terms.
  void local_pair(const StateView& a, const StateView& b, NodeId node, double* value_a,
                  double* value_b) const;
  // Tells the terms that `node` of the bound state changed (every change of it must be
  // told, or the model rebound). With `local_after`, that value is what local() of the
  // node in `state` now is (the sampler computed it, scoring the accepted proposal):
  // it is kept instead of computed again.
  void commit(const SceneState& state, NodeId node);
  void commit(const SceneState& state, NodeId node, double local_after);
  // Every node of the bound state changed (the whole-scene moves).
  void commit_all(const SceneState& state);

  const EnergyTerm& term(int t) const { return *terms_[t]; }

 private:
  EnergyWeights weights_;
  std::array<double, kNumTerms> weight_of_{};  // weights_ by term id, without the switch
  std::array<std::unique_ptr<EnergyTerm>, kNumTerms> terms_;
  std::array<bool, kNumTerms> enabled_{};
  // node -> enabled terms reading it, as a fixed array per node.
  std::vector<std::array<std::int8_t, kNumTerms>> node_terms_;
  std::vector<std::int8_t> node_term_count_;
  // local() of the bound state per node, valid where local_fresh_ is 1.
  const SceneState* tracked_ = nullptr;
  mutable std::vector<double> local_cache_;
  mutable std::vector<std::uint8_t> local_fresh_;
};

}  // namespace holistic
