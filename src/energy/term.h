// The common interface of every energy term (the paper's section 3, one term per file).
//
// A term is a sum of parts, each reading a few nodes (see state.h for node numbering).
// value() is the full sum; local() the sum of only the parts that read one node, so the
// change of the term when that node alone moves is local(after) - local(before). Terms
// return unweighted values; EnergyModel applies the weights. A term never throws and
// never allocates in value()/local(); an infeasible state scores +infinity.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string_view>
#include <vector>

#include "energy/state.h"

namespace holistic {

class EnergyTerm {
 public:
  virtual ~EnergyTerm() = default;
  virtual std::string_view name() const = 0;

  // Builds the term's parts and indices for this problem and state. Called before
  // sampling and whenever the relations change (support re-chosen, HOI matched). May
  // allocate.
  virtual void bind(const Problem& problem, const SceneState& state) = 0;
  // Full (unweighted) value.
  virtual double value(const StateView& view) const = 0;
  // Sum of the parts that read `node`.
  virtual double local(const StateView& view, NodeId node) const = 0;
  // local() of two views at once, `a` and `b`, each equal (bit for bit) to its own
  // local(): the sampler scores a move's two directions, and a term may share the work
  // of finding the parts (which factors, which neighbours) between them.
  virtual void local_pair(const StateView& a, const StateView& b, NodeId node, double* value_a,
                          double* value_b) const {
    *value_a = local(a, node);
    *value_b = local(b, node);
  }
  // Whether any part reads `node`.
  virtual bool reads(NodeId node) const = 0;
  // Change of value() when `after` (which differs from `before` in node `node` only)
  // replaces `before`.
  double change(const StateView& before, const StateView& after, NodeId node) const {
    return local(after, node) - local(before, node);
  }
  // Told after a move of `node` was accepted into `state` (terms with spatial indices
  // update them here). Must not allocate.
  virtual void commit(const SceneState& state, NodeId node) {}
  // Told just before commit(state, node): sets fresh[n] = 0 for every node n (node
  // itself included) whose local() may differ between the state the term was last told
  // of and `state`, in which only `node` changed; fresh has num_nodes entries. For
  // EnergyModel's cache of local() per node. This default forgets every node; terms
  // that know their parts say less.
  virtual void forget_dependents(const SceneState& state, NodeId node, std::uint8_t* fresh,
                                 int num_nodes) const {
    std::fill(fresh, fresh + num_nodes, std::uint8_t{0});
  }
  // The state whose local() values the term may cache until commit() of a node they
  // read (nullptr: none); clears the cache. EnergyModel::bind tracks its bound state.
  virtual void track_state(const SceneState* state) {}
};

// A term made of small factors, each reading at most three nodes (the GTSAM pattern):
// subclasses add factors in bind() and score one factor in factor_value().
//
// Once told the state it is bound to (track_state(), which EnergyModel::bind does),
// local() on a view of that very state, with no node replaced, reuses each factor's
// value from its last such evaluation until commit() of one of the factor's nodes: the
// sampler scores the current state of the moved node on every proposal, and most of
// those factors have not changed since. The cache relies on the contract above (every
// change of the bound state is committed, or the term rebound); value() never uses it.
class FactorTerm : public EnergyTerm {
 public:
  double value(const StateView& view) const override;
  double local(const StateView& view, NodeId node) const override;
  // One walk over the node's factors for both views (each factor scored on each).
  void local_pair(const StateView& a, const StateView& b, NodeId node, double* value_a,
                  double* value_b) const override;
  bool reads(NodeId node) const override;
  void commit(const SceneState& state, NodeId node) override;
  // The nodes of the factors that read `node`.
  void forget_dependents(const SceneState& state, NodeId node, std::uint8_t* fresh,
                         int num_nodes) const override;
  int num_factors() const { return static_cast<int>(factor_nodes_.size()); }
  void track_state(const SceneState* state) override;

 protected:
  // Score of factor f (its index in the order of add_factor calls).
  virtual double factor_value(int f, const StateView& view) const = 0;
  void clear_factors(int num_nodes);
  // Adds a factor reading the given nodes (-1 entries ignored); returns its index.
  int add_factor(NodeId a, NodeId b = -1, NodeId c = -1);
  // Builds the node -> factor index; call at the end of bind().
  void finish_factors();

 private:
  struct Nodes { NodeId n[3]; };
  std::vector<Nodes> factor_nodes_;
  int num_nodes_ = 0;
  std::vector<int> adjacency_start_;  // CSR: factors of node k are
  std::vector<int> adjacency_;        //   adjacency_[start[k] .. start[k+1])
  const SceneState* tracked_ = nullptr;
  mutable std::vector<double> cached_;        // per factor, valid where fresh_ is 1
  mutable std::vector<std::uint8_t> fresh_;
};

}  // namespace holistic
