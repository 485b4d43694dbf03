#include "energy/collision.h"

#include <algorithm>
#include <cmath>

#include "geometry/trig.h"

namespace holistic {
namespace {

constexpr int kMaxCellsPerSide = 64;
constexpr double kMinCellM = 0.5;
// Up to this many entities value() sums every pair: sorting for the sweep costs more
// than it saves. (Neighbour queries use the lists at every size: a scan of every stored
// bound, which small rooms once took, cost 13 % more instructions a proposal at 20
// objects and 2 people, 5 % at 10 / 2 and 2.5 % at 5 / 1.)
constexpr int kPlainValueMaxEntities = 24;
// How far an entity's bounds may drift (m) before its neighbour list is rebuilt: a few
// proposal steps, so that most proposals are answered by the list, while the list holds
// few entities beyond those that overlap.
constexpr double kListMarginM = 0.2;

// Bounds as CollisionTerm keeps them (x0, y0, x1, y1). Written as "not outside", so a
// NaN bound meets nothing and lies within nothing.
template <typename B>
inline bool meets(const B& o, const B& b) {
  return o.x0 <= b.x1 && b.x0 <= o.x1 && o.y0 <= b.y1 && b.y0 <= o.y1;
}
template <typename B>
inline bool within(const B& b, const B& g) {
  return b.x0 >= g.x0 && b.y0 >= g.y0 && b.x1 <= g.x1 && b.y1 <= g.y1;
}
// The union of two bounds into *u; false when either holds a NaN (which would poison
// the min and max: a NaN bound meets nothing, the union of it with another must not).
template <typename B>
inline bool union_of(const B& a, const B& b, B* u) {
  auto has_nan = [](const B& q) { return q.x0 != q.x0 || q.y0 != q.y0 || q.x1 != q.x1 || q.y1 != q.y1; };
  if (has_nan(a) || has_nan(b)) return false;
  *u = B{std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
  return true;
}
template <typename B>
inline B grown(const B& b) {
  return B{b.x0 - kListMarginM, b.y0 - kListMarginM, b.x1 + kListMarginM, b.y1 + kListMarginM};
}

double parts_overlap(const HumanGeometry& h, const YawBox& box) {
  if (h.top_z <= box.bottom_z() || box.top_z() <= h.bottom_z) return 0.0;
  const double dx = h.bound_center.x() - box.center.x(), dy = h.bound_center.y() - box.center.y();
  const double r = h.bound_radius + box.footprint_radius();
  if (dx * dx + dy * dy >= r * r) return 0.0;
  double v = 0.0;
  for (const YawBox& p : h.parts) v += intersection_volume(p, box);
  return v;
}

}  // namespace

void CollisionTerm::bind(const Problem& problem, const SceneState& state) {
  problem_ = &problem;
  const int no = problem.num_objects();
  num_entities_ = no + problem.num_humans();
  exempt_.assign(static_cast<size_t>(num_entities_) * num_entities_, 0);
  for (int a = 0; a < num_entities_; ++a) {
    for (int b = 0; b < num_entities_; ++b) {
      bool ex = (a == b);
      if (a < no && b < no) ex = ex || problem.objects[a].container || problem.objects[b].container;
      if (a >= no && b >= no) ex = true;  // the paper penalises no human-human overlap
      if (a < no && b >= no) ex = ex || problem.interacts(b - no, a);
      if (a >= no && b < no) ex = ex || problem.interacts(a - no, b);
      exempt_[static_cast<size_t>(a) * num_entities_ + b] = ex;
    }
  }

  on_floor_.assign(num_entities_, 0);
  for (const SupportEdge& e : problem.support) {
    if (e.parent != ParentKind::kFloor) continue;
    const int entity = entity_of(e.child);
    if (entity >= 0 && entity < no) on_floor_[entity] = 1;
  }

  const StateView view(state);
  plain_value_ = num_entities_ <= kPlainValueMaxEntities;
  stored_bounds_.assign(num_entities_, Bounds{0, 0, 0, 0});
  // Grid over the room (plus a margin); entities outside it land in the border cells,
  // which keeps every overlap query correct.
  const YawBox& L = state.layout;
  const double r = L.footprint_radius() + 1.0;
  origin_x_ = L.center.x() - r;
  origin_y_ = L.center.y() - r;
  const double span = 2.0 * r;
  // Cells about as wide as the mean entity: a query then touches about four cells
  // however large the room (much smaller cells only add empty cells to every query and
  // copies of each entity to every cell it spans).
  double mean_diameter = 0.0;
  for (int e = 0; e < num_entities_; ++e) {
    const Bounds b = entity_bounds(view, e);
    if (std::isfinite(b.x1 - b.x0)) mean_diameter += (b.x1 - b.x0) / num_entities_;
  }
  cell_m_ = std::max({kMinCellM, span / kMaxCellsPerSide, mean_diameter});
  inv_cell_m_ = 1.0 / cell_m_;
  nx_ = ny_ = std::clamp(static_cast<int>(std::ceil(span / cell_m_)), 1, kMaxCellsPerSide);
  cells_.assign(static_cast<size_t>(nx_) * ny_, {});
  for (auto& c : cells_) c.reserve(num_entities_);
  stamp_.assign(num_entities_, 0);
  neighbours_.assign(num_entities_, 0);
  sweep_bounds_.assign(num_entities_, Bounds{0, 0, 0, 0});
  sweep_order_.assign(num_entities_, 0);
  query_ = 0;
  grown_.assign(num_entities_, Bounds{0, 0, 0, 0});
  lists_.assign(num_entities_, {});
  for (auto& l : lists_) l.reserve(num_entities_);
  for (int e = 0; e < num_entities_; ++e) {
    stored_bounds_[e] = entity_bounds(view, e);
    grown_[e] = grown(stored_bounds_[e]);
    insert(e);
  }
  for (int e = 0; e < num_entities_; ++e) {
    const int n = grid_query(grown_[e], e, false);
    lists_[e].assign(neighbours_.begin(), neighbours_.begin() + n);
  }
}

CollisionTerm::Bounds CollisionTerm::entity_bounds(const StateView& view, int e) const {
  const int no = problem_->num_objects();
  if (e < no) {
    const YawBox& b = view.object(e);
    const double r = b.footprint_radius();
    return {b.center.x() - r, b.center.y() - r, b.center.x() + r, b.center.y() + r};
  }
  const HumanGeometry& h = view.human(e - no);
  const double r = h.bound_radius;
  return {h.bound_center.x() - r, h.bound_center.y() - r, h.bound_center.x() + r,
          h.bound_center.y() + r};
}

void CollisionTerm::cell_range(const Bounds& b, int* i0, int* j0, int* i1, int* j1) const {
  auto cell = [&](double v, double o, int n) {
    // Truncation is the floor here, as negatives (and NaN) are sent to cell 0 first;
    // std::floor is a library call on baseline x86-64.
    const double t = (v - o) * inv_cell_m_;
    if (!(t >= 0)) return 0;
    return t >= n - 1 ? n - 1 : static_cast<int>(t);
  };
  *i0 = cell(b.x0, origin_x_, nx_);
  *i1 = cell(b.x1, origin_x_, nx_);
  *j0 = cell(b.y0, origin_y_, ny_);
  *j1 = cell(b.y1, origin_y_, ny_);
}

void CollisionTerm::insert(int e) {
  int i0, j0, i1, j1;
  cell_range(grown_[e], &i0, &j0, &i1, &j1);
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) cells_[static_cast<size_t>(j) * nx_ + i].push_back(e);
}

void CollisionTerm::remove(int e) {
  int i0, j0, i1, j1;
  cell_range(grown_[e], &i0, &j0, &i1, &j1);
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      auto& c = cells_[static_cast<size_t>(j) * nx_ + i];
      auto it = std::find(c.begin(), c.end(), e);
      if (it != c.end()) {
        *it = c.back();
        c.pop_back();
      }
    }
  }
}

YawBox CollisionTerm::without_floor(const YawBox& room) {
  YawBox r = room;
  r.size.z() += kBelowFloorM;
  r.center.z() -= 0.5 * kBelowFloorM;
  return r;
}

int CollisionTerm::entity_of(NodeId node) const {
  if (problem_->is_object_node(node)) return problem_->object_index(node);
  if (problem_->is_human_node(node)) return problem_->num_objects() + problem_->human_index(node);
  return -1;
}

double CollisionTerm::pair_volume(const StateView& view, int a, int b) const {
  if (exempt_[static_cast<size_t>(a) * num_entities_ + b]) return 0.0;
  const int no = problem_->num_objects();
  if (a >= no) std::swap(a, b);  // a is an object from here on
  if (b < no) return intersection_volume(view.object(a), view.object(b));
  return problem_->human_collision_fraction * parts_overlap(view.human(b - no), view.object(a));
}

double CollisionTerm::outside_volume(const StateView& view, int e) const {
  const int no = problem_->num_objects();
  const YawBox& room = view.layout();
  if (e < no) {
    // What the floor supports meets the floor through its support edge alone (collision.h).
    if (on_floor_[e]) return volume_outside(view.object(e), without_floor(room));
    return volume_outside(view.object(e), room);
  }
  const HumanGeometry& h = view.human(e - no);
  // The whole body well inside the room (the usual case): no part can be outside.
  if (h.bottom_z >= room.bottom_z() && h.top_z <= room.top_z()) {
    double c, s;
    cached_sincos(room.yaw, &s, &c);
    const double dx = h.bound_center.x() - room.center.x(), dy = h.bound_center.y() - room.center.y();
    if (std::abs(c * dx + s * dy) + h.bound_radius <= 0.5 * room.size.x() &&
        std::abs(-s * dx + c * dy) + h.bound_radius <= 0.5 * room.size.y())
      return 0.0;
  }
  double v = 0.0;
  for (const YawBox& p : h.parts) v += volume_outside(p, room);
  return v;
}

double CollisionTerm::value(const StateView& view) const {
  double sum = 0.0;
  for (int a = 0; a < num_entities_; ++a) sum += outside_volume(view, a);
  // Large rooms: sort and sweep along x over the bounds of this view (the whole-scene
  // move scores scaled copies of the state, so the stored bounds do not apply), instead
  // of all n^2 / 2 pairs. Non-finite bounds (degenerate states) take the plain loop.
  bool sweep = !plain_value_;
  for (int e = 0; sweep && e < num_entities_; ++e) {
    sweep_bounds_[e] = entity_bounds(view, e);
    const Bounds& b = sweep_bounds_[e];
    sweep = std::isfinite(b.x0) && std::isfinite(b.x1) && std::isfinite(b.y0) && std::isfinite(b.y1);
    sweep_order_[e] = e;
  }
  if (!sweep) {
    for (int a = 0; a < num_entities_; ++a)
      for (int b = a + 1; b < num_entities_; ++b) sum += pair_volume(view, a, b);
    return sum;
  }
  std::sort(sweep_order_.begin(), sweep_order_.end(), [&](int a, int b) {
    return sweep_bounds_[a].x0 < sweep_bounds_[b].x0 || (sweep_bounds_[a].x0 == sweep_bounds_[b].x0 && a < b);
  });
  for (int i = 0; i < num_entities_; ++i) {
    const int a = sweep_order_[i];
    const Bounds& ba = sweep_bounds_[a];
    for (int j = i + 1; j < num_entities_; ++j) {
      const int b = sweep_order_[j];
      const Bounds& bb = sweep_bounds_[b];
      if (bb.x0 > ba.x1) break;  // this and every later one start right of a
      if (bb.y0 <= ba.y1 && ba.y0 <= bb.y1) sum += pair_volume(view, std::min(a, b), std::max(a, b));
    }
  }
  return sum;
}

bool CollisionTerm::reads(NodeId node) const {
  return node == kLayoutNode || entity_of(node) >= 0;
}

int CollisionTerm::find_neighbours(const Bounds& b, int e) const {
  // Within the entity's grown bounds every entity that can meet `b` is on its list
  // (their stored bounds lie within their grown bounds, and grown bounds that meet are
  // listed both ways); the list is ascending already.
  if (e >= 0 && within(b, grown_[e])) {
    int* out = neighbours_.data();
    int n = 0;
    for (const int other : lists_[e]) {
      out[n] = other;
      n += meets(stored_bounds_[other], b);
    }
    return n;
  }
  return grid_query(b, e, true);
}

int CollisionTerm::grid_query(const Bounds& b, int e, bool stored_too) const {
  if (++query_ == 0) {  // wrapped: reset the stamps so none matches by accident
    std::fill(stamp_.begin(), stamp_.end(), 0);
    query_ = 1;
  }
  if (e >= 0) stamp_[e] = query_;
  int* out = neighbours_.data();
  int n = 0;
  int i0, j0, i1, j1;
  cell_range(b, &i0, &j0, &i1, &j1);
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      for (int other : cells_[static_cast<size_t>(j) * nx_ + i]) {
        // Cell-mates whose bounds miss the query's are dropped before the de-duplication
        // (most of them, with cells as wide as an entity).
        if (!meets(stored_too ? stored_bounds_[other] : grown_[other], b)) continue;
        if (stamp_[other] == query_) continue;
        stamp_[other] = query_;
        out[n++] = other;
      }
    }
  }
  // Ascending, as the lists hold them (a handful: insertion sort). A cell's order
  // depends on which entities moved through it before.
  for (int k = 1; k < n; ++k) {
    const int v = out[k];
    int m = k;
    for (; m > 0 && out[m - 1] > v; --m) out[m] = out[m - 1];
    out[m] = v;
  }
  return n;
}

void CollisionTerm::regrow(int e, const Bounds& b) {
  remove(e);
  grown_[e] = grown(b);
  insert(e);
  const int n = grid_query(grown_[e], e, false);
  // Walk the old list and the new (both ascending): e leaves the lists of those it no
  // longer meets and joins those of the new ones.
  const std::vector<int>& old = lists_[e];
  size_t k = 0;
  int m = 0;
  while (k < old.size() || m < n) {
    const int a = k < old.size() ? old[k] : num_entities_;
    const int c = m < n ? neighbours_[m] : num_entities_;
    if (a == c) {
      ++k, ++m;
    } else if (a < c) {
      std::vector<int>& l = lists_[a];
      l.erase(std::lower_bound(l.begin(), l.end(), e));
      ++k;
    } else {
      std::vector<int>& l = lists_[c];
      l.insert(std::lower_bound(l.begin(), l.end(), e), e);
      ++m;
    }
  }
  lists_[e].assign(neighbours_.begin(), neighbours_.begin() + n);
}

double CollisionTerm::local(const StateView& view, NodeId node) const {
  if (node == kLayoutNode) {
    double sum = 0.0;
    for (int e = 0; e < num_entities_; ++e) sum += outside_volume(view, e);
    return sum;
  }
  const int e = entity_of(node);
  if (e < 0) return 0.0;
  double sum = outside_volume(view, e);
  const int n = find_neighbours(entity_bounds(view, e), e);
  for (int k = 0; k < n; ++k) sum += pair_volume(view, e, neighbours_[k]);
  return sum;
}

void CollisionTerm::local_pair(const StateView& a, const StateView& b, NodeId node, double* value_a,
                               double* value_b) const {
  const int e = entity_of(node);
  if (e < 0) {
    EnergyTerm::local_pair(a, b, node, value_a, value_b);
    return;
  }
  const Bounds ba = entity_bounds(a, e), bb = entity_bounds(b, e);
  Bounds u;
  if (!union_of(ba, bb, &u)) {
    EnergyTerm::local_pair(a, b, node, value_a, value_b);
    return;
  }
  double sa = outside_volume(a, e), sb = outside_volume(b, e);
  // The union's neighbours, ascending, are a superset of each view's: kept where the
  // stored bounds meet that view's, they are each view's own, in local()'s order.
  const int n = find_neighbours(u, e);
  for (int k = 0; k < n; ++k) {
    const int other = neighbours_[k];
    if (meets(stored_bounds_[other], ba)) sa += pair_volume(a, e, other);
    if (meets(stored_bounds_[other], bb)) sb += pair_volume(b, e, other);
  }
  *value_a = sa;
  *value_b = sb;
}

void CollisionTerm::forget_dependents(const SceneState& state, NodeId node, std::uint8_t* fresh,
                                      int num_nodes) const {
  auto forget_every_entity = [&] {
    for (int e = 0; e < num_entities_; ++e) fresh[kFirstObjectNode + e] = 0;
  };
  if (node == kLayoutNode) {
    fresh[kLayoutNode] = 0;
    forget_every_entity();
    return;
  }
  const int e = entity_of(node);
  if (e < 0) return;
  fresh[kLayoutNode] = 0;
  fresh[node] = 0;
  // One query for the bounds before and after together (their union: a few entities
  // more than needed, forgotten needlessly, is harmless).
  Bounds u;
  if (!union_of(stored_bounds_[e], entity_bounds(StateView(state), e), &u)) {
    forget_every_entity();
    return;
  }
  const int n = find_neighbours(u, e);
  for (int k = 0; k < n; ++k) fresh[kFirstObjectNode + neighbours_[k]] = 0;
}

void CollisionTerm::commit(const SceneState& state, NodeId node) {
  const int e = entity_of(node);
  if (e < 0) return;
  const Bounds b = entity_bounds(StateView(state), e);
  stored_bounds_[e] = b;
  if (!within(b, grown_[e])) regrow(e, b);
}

}  // namespace holistic
