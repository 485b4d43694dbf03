#include "energy/term.h"

#include <algorithm>

namespace holistic {

double FactorTerm::value(const StateView& view) const {
  double sum = 0.0;
  for (int f = 0; f < num_factors(); ++f) sum += factor_value(f, view);
  return sum;
}

double FactorTerm::local(const StateView& view, NodeId node) const {
  if (node < 0 || node >= num_nodes_) return 0.0;
  double sum = 0.0;
  if (tracked_ && view.shows(*tracked_)) {
    for (int k = adjacency_start_[node]; k < adjacency_start_[node + 1]; ++k) {
      const int f = adjacency_[k];
      if (!fresh_[f]) {
        cached_[f] = factor_value(f, view);
        fresh_[f] = 1;
      }
      sum += cached_[f];
    }
    return sum;
  }
  for (int k = adjacency_start_[node]; k < adjacency_start_[node + 1]; ++k)
    sum += factor_value(adjacency_[k], view);
  return sum;
}

void FactorTerm::local_pair(const StateView& a, const StateView& b, NodeId node, double* value_a,
                            double* value_b) const {
  // A view of the tracked state reads the cache: local() knows how.
  if (node < 0 || node >= num_nodes_ || (tracked_ && (a.shows(*tracked_) || b.shows(*tracked_)))) {
    EnergyTerm::local_pair(a, b, node, value_a, value_b);
    return;
  }
  double sa = 0.0, sb = 0.0;
  for (int k = adjacency_start_[node]; k < adjacency_start_[node + 1]; ++k) {
    const int f = adjacency_[k];
    sa += factor_value(f, a);
    sb += factor_value(f, b);
  }
  *value_a = sa;
  *value_b = sb;
}

void FactorTerm::commit(const SceneState&, NodeId node) {
  if (!tracked_ || node < 0 || node >= num_nodes_) return;
  for (int k = adjacency_start_[node]; k < adjacency_start_[node + 1]; ++k) fresh_[adjacency_[k]] = 0;
}

void FactorTerm::forget_dependents(const SceneState&, NodeId node, std::uint8_t* fresh, int) const {
  if (node < 0 || node >= num_nodes_) return;
  for (int k = adjacency_start_[node]; k < adjacency_start_[node + 1]; ++k)
    for (const NodeId n : factor_nodes_[adjacency_[k]].n)
      if (n >= 0 && n < num_nodes_) fresh[n] = 0;
}

void FactorTerm::track_state(const SceneState* state) {
  tracked_ = state;
  cached_.assign(factor_nodes_.size(), 0.0);
  fresh_.assign(factor_nodes_.size(), 0);
}

bool FactorTerm::reads(NodeId node) const {
  return node >= 0 && node < num_nodes_ && adjacency_start_[node + 1] > adjacency_start_[node];
}

void FactorTerm::clear_factors(int num_nodes) {
  // New factors: nothing cached is meaningful any more (EnergyModel::bind tracks again).
  tracked_ = nullptr;
  factor_nodes_.clear();
  num_nodes_ = num_nodes;
  adjacency_start_.assign(num_nodes + 1, 0);
  adjacency_.clear();
}

int FactorTerm::add_factor(NodeId a, NodeId b, NodeId c) {
  factor_nodes_.push_back({{a, b, c}});
  return num_factors() - 1;
}

void FactorTerm::finish_factors() {
  // A factor listing the same node twice is indexed once, so local() counts it once.
  std::vector<int> count(num_nodes_, 0);
  auto for_each_node = [&](const Nodes& nodes, auto&& fn) {
    for (int i = 0; i < 3; ++i) {
      const NodeId n = nodes.n[i];
      if (n < 0 || n >= num_nodes_) continue;
      if (std::find(nodes.n, nodes.n + i, n) != nodes.n + i) continue;
      fn(n);
    }
  };
  for (const Nodes& nodes : factor_nodes_) for_each_node(nodes, [&](NodeId n) { ++count[n]; });
  adjacency_start_.assign(num_nodes_ + 1, 0);
  for (int k = 0; k < num_nodes_; ++k) adjacency_start_[k + 1] = adjacency_start_[k] + count[k];
  adjacency_.assign(adjacency_start_[num_nodes_], 0);
  std::vector<int> fill(adjacency_start_.begin(), adjacency_start_.end() - 1);
  for (int f = 0; f < num_factors(); ++f)
    for_each_node(factor_nodes_[f], [&](NodeId n) { adjacency_[fill[n]++] = f; });
}

}  // namespace holistic
