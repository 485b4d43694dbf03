#include "inference/contact.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "inference/relations.h"

namespace holistic {
namespace {

// The support edge of object i, or nullptr.
const SupportEdge* edge_of_object(const Problem& problem, int i) {
  const NodeId node = problem.object_node(i);
  for (const SupportEdge& e : problem.support)
    if (e.child == node) return &e;
  return nullptr;
}

// True when following parents up from object `from` reaches object `target`.
bool supports_chain_reaches(const Problem& problem, int from, int target) {
  int node = from;
  for (int steps = 0; node >= 0 && steps <= problem.num_objects(); ++steps) {
    if (node == target) return true;
    const SupportEdge* e = edge_of_object(problem, node);
    node = (e && e->parent == ParentKind::kObject) ? e->parent_object : -1;
  }
  return false;
}

// What the move of `node` to `value` adds to the (weighted) 2D likelihood of the image:
// 0 when that term is off.
double image_cost(const EnergyModel& model, const SceneState& state, const Problem& problem, NodeId node,
                  const NodeValue& value) {
  if (!model.enabled(kObjects2d) || model.weights().objects_2d == 0.0) return 0.0;
  const EnergyTerm& t = model.term(kObjects2d);
  return model.weights().objects_2d *
         (t.local(StateView(state, problem, node, value), node) - t.local(StateView(state), node));
}

}  // namespace

ContactReport rest_on_supports(const InferOptions& options, EnergyModel& model, Problem* problem,
                               SceneState* state) {
  constexpr double kContactToleranceM = 0.005;
  constexpr int kSlideSteps = 8;
  constexpr int kRefitRounds = 24;
  ContactReport report;
  const int no = problem->num_objects();
  const std::vector<bool> held = held_objects(*problem);
  // Unsupported objects rest on the highest box below them whose footprint overlaps
  // theirs, or on the floor when a slide within reach puts them there; one that floats
  // over nothing detected (its table went undetected) is left where the image put it.
  for (int i = 0; i < no; ++i) {
    if (held[i] || edge_of_object(*problem, i)) continue;
    const YawBox& box = state->objects[i];
    SupportEdge e{problem->object_node(i), ParentKind::kFloor, -1};
    double best_top = -INFINITY;
    for (int j = 0; j < no; ++j) {
      const YawBox& other = state->objects[j];
      if (j == i || other.top_z() > box.center.z() || other.top_z() <= best_top) continue;
      if (footprint_intersection_area(box, other) <= 0 || supports_chain_reaches(*problem, j, i)) continue;
      best_top = other.top_z();
      e.parent = ParentKind::kObject;
      e.parent_object = j;
    }
    if (e.parent == ParentKind::kFloor && !slide_in_reach(slide_factor_to(box, state->layout.bottom_z()), options))
      continue;
    problem->support.push_back(e);
    ++report.supports_added;
  }
  if (report.supports_added > 0) model.bind(*problem, *state);

  // Parents first: depth in the support forest, then problem order.
  std::vector<std::pair<int, const SupportEdge*>> edges;
  for (const SupportEdge& e : problem->support) {
    if (!problem->is_object_node(e.child)) continue;
    int depth = 0;
    for (const SupportEdge* up = &e; up && up->parent == ParentKind::kObject && depth <= no; ++depth)
      up = edge_of_object(*problem, up->parent_object);
    edges.emplace_back(depth, &e);
  }
  std::stable_sort(edges.begin(), edges.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  // The floor first: where the objects standing on it put it, when the model agrees.
  {
    std::vector<double> gaps;
    for (const auto& [depth, e] : edges)
      if (e->parent == ParentKind::kFloor)
        gaps.push_back(state->objects[problem->object_index(e->child)].bottom_z() - state->layout.bottom_z());
    if (!gaps.empty()) {
      std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
      const double shift = gaps[gaps.size() / 2];
      NodeValue room;
      room.box = state->layout;
      room.box.size.z() -= shift;
      room.box.center.z() += 0.5 * shift;
      if (std::abs(shift) > kContactToleranceM && room.box.size.z() > 0.5 &&
          model.local(StateView(*state, *problem, kLayoutNode, room), kLayoutNode) <
              model.local(StateView(*state), kLayoutNode)) {
        state->layout = room.box;
        model.commit(*state, kLayoutNode);
      }
    }
  }
  // Pass 0 and 1 may also close a gap from below: the parent's height stretched (its
  // bottom kept) to meet the child, which is right when the parent's top is what is off (a
  // table too low under a well-placed book); the last pass moves children only, so every
  // edge ends closed.
  constexpr int kPasses = 3;
  std::vector<Vec3> start(no);
  for (int i = 0; i < no; ++i) start[i] = state->objects[i].center;
  std::vector<bool> moved(no, false);
  NodeValue candidate;
  // Object i's support edge turned to the floor, and the box slid (by the cheapest of the
  // slides within reach) and moved onto it, when that keeps its image within the cap;
  // otherwise nothing changes.
  auto rest_on_floor_instead = [&](int i) {
    SupportEdge* edge = nullptr;
    for (SupportEdge& e : problem->support)
      if (e.child == problem->object_node(i)) edge = &e;
    const YawBox box = state->objects[i];
    const double floor_z = state->layout.bottom_z();
    const double k_end = slide_factor_to(box, floor_z);
    if (!edge || !slide_in_reach(k_end, options)) return false;
    const SupportEdge old = *edge;
    edge->parent = ParentKind::kFloor;
    edge->parent_object = -1;
    model.bind(*problem, *state);
    const NodeId node = problem->object_node(i);
    const double now = model.local(StateView(*state), node);
    double best_cost = INFINITY;
    YawBox best = box;
    for (int step = 0; step <= kSlideSteps; ++step) {
      YawBox b = slid(box, std::pow(k_end, static_cast<double>(step) / kSlideSteps));
      b.center.z() += floor_z - b.bottom_z();
      candidate.box = b;
      const double cost = model.local(StateView(*state, *problem, node, candidate), node) - now;
      if (cost < best_cost) {
        best_cost = cost;
        best = b;
      }
    }
    candidate.box = best;
    if (best_cost < INFINITY && image_cost(model, *state, *problem, node, candidate) <= options.contact_max_image_cost) {
      state->objects[i] = best;
      model.commit(*state, node);
      return true;
    }
    *edge = old;
    model.bind(*problem, *state);
    return false;
  };
  for (int pass = 0; pass < kPasses; ++pass) {
    for (const auto& [depth, e] : edges) {
      const int i = problem->object_index(e->child);
      const YawBox box = state->objects[i];
      const bool wall = e->parent == ParentKind::kWall;
      const double top = wall                                ? NAN
                         : e->parent == ParentKind::kFloor ? state->layout.bottom_z()
                                                           : state->objects[e->parent_object].top_z();
      // The box on its support: moved up or down (or onto the wall) after a slide by k.
      auto onto_support = [&](YawBox b) {
        if (wall) {
          // A panel (a picture, a mirror: under 15 cm deep and a third as deep as wide)
          // lies flat on the wall, its thin side along the wall's normal: the 2D term may
          // turn it to make up for a camera or wall a little off, which its image hardly
          // shows.
          const double thin = std::min(b.size.x(), b.size.y()), wide = std::max(b.size.x(), b.size.y());
          if (thin < 0.15 && thin < wide / 3) {
            const NearestWall w0 = nearest_wall(b, state->layout);
            const double normal = std::atan2(w0.normal.y(), w0.normal.x());
            const double flat = b.size.y() <= b.size.x() ? normal - 0.5 * M_PI : normal;
            b.yaw = flat + M_PI * std::round((b.yaw - flat) / M_PI);
          }
          const NearestWall w = nearest_wall(b, state->layout);
          b.center.head<2>() += (w.offset_m - w.reach_m) * w.normal;
        } else {
          b.center.z() += top - b.bottom_z();
        }
        return b;
      };
      auto rested = [&](double k) { return onto_support(k == 1.0 ? box : slid(box, k)); };
      const YawBox straight = rested(1.0);
      if ((straight.center - box.center).norm() <= kContactToleranceM &&
          std::abs(std::remainder(straight.yaw - box.yaw, M_PI)) < 1e-3)
        continue;
      // The image fixes a box only up to a slide, the support only its height (or its
      // wall side): of the slides between none and the one that alone would rest it, the
      // cheapest under the model.
      double k_end = 1.0;
      if (!wall) {
        k_end = slide_factor_to(box, top);
      } else {
        // The camera is at the origin, so a slide by k scales the reach by k.
        const NearestWall w = nearest_wall(box, state->layout);
        if (w.reach_m > 1e-6 && w.offset_m > 0) k_end = w.offset_m / w.reach_m;
      }
      k_end = std::clamp(k_end, 1.0 / options.max_slide_factor, options.max_slide_factor);
      const double child_now = model.local(StateView(*state), e->child);
      YawBox best = straight;
      double best_cost = INFINITY;
      for (int step = 0; step <= kSlideSteps; ++step) {
        candidate.box = rested(std::pow(k_end, static_cast<double>(step) / kSlideSteps));
        const double cost = model.local(StateView(*state, *problem, e->child, candidate), e->child) - child_now;
        if (cost < best_cost) {
          best_cost = cost;
          best = candidate.box;
        }
      }
      if (pass + 1 < kPasses && wall) {
        // Or the wall meets the object (the opposite wall kept).
        const NearestWall w = nearest_wall(box, state->layout);
        YawBox room = state->layout;
        room.size[w.axis] += w.reach_m - w.offset_m;
        room.center.head<2>() += 0.5 * (w.reach_m - w.offset_m) * w.normal;
        if (room.size[w.axis] > 0.5) {
          candidate.box = room;
          const double cost = model.local(StateView(*state, *problem, kLayoutNode, candidate), kLayoutNode) -
                              model.local(StateView(*state), kLayoutNode);
          if (cost < best_cost) {
            state->layout = room;
            model.commit(*state, kLayoutNode);
            continue;
          }
        }
      }
      if (pass + 1 < kPasses && e->parent == ParentKind::kObject) {
        const int j = e->parent_object;
        const NodeId parent = problem->object_node(j);
        YawBox stretched = state->objects[j];
        const double height = box.bottom_z() - stretched.bottom_z();
        if (height > 0.05 * stretched.size.z()) {
          stretched.center.z() = stretched.bottom_z() + 0.5 * height;
          stretched.size.z() = height;
          candidate.box = stretched;
          const double cost = model.local(StateView(*state, *problem, parent, candidate), parent) -
                              model.local(StateView(*state), parent);
          if (cost < best_cost &&
              image_cost(model, *state, *problem, parent, candidate) <= options.contact_max_image_cost) {
            state->objects[j] = stretched;
            model.commit(*state, parent);
            moved[j] = true;
            continue;
          }
        }
      }
      // Then the box re-fits its evidence on its support: a pattern search over its
      // footprint position and its sizes, contact kept.
      {
        double step_m = 0.04, step_log = 0.04;
        for (int round = 0; round < kRefitRounds; ++round) {
          bool improved = false;
          for (int coord = 0; coord < 5; ++coord)
            for (double sign : {1.0, -1.0}) {
              YawBox b = best;
              if (coord < 2)
                b.center[coord] += sign * step_m;
              else
                b.size[coord - 2] *= std::exp(sign * step_log);
              candidate.box = onto_support(b);
              const double cost = model.local(StateView(*state, *problem, e->child, candidate), e->child) - child_now;
              if (cost < best_cost) {
                best_cost = cost;
                best = candidate.box;
                improved = true;
              }
            }
          if (!improved) {
            step_m *= 0.5;
            step_log *= 0.5;
          }
        }
      }
      // Contact whose cheapest way takes the box out of its own image is not forced; a
      // box refused by an object may rest on the floor instead (a bottle the detector
      // saw beside a bed, its table unseen), when a slide within reach puts it there at
      // no more cost to its image.
      candidate.box = best;
      if (!(image_cost(model, *state, *problem, e->child, candidate) <= options.contact_max_image_cost)) {
        if (pass + 1 == kPasses && e->parent == ParentKind::kObject && rest_on_floor_instead(i)) moved[i] = true;
        continue;
      }
      state->objects[i] = best;
      model.commit(*state, e->child);
      moved[i] = true;
    }
  }
  for (int i = 0; i < no; ++i) {
    if (!moved[i]) continue;
    ++report.moved;
    report.max_shift_m = std::max(report.max_shift_m, (state->objects[i].center - start[i]).norm());
  }
  return report;
}

}  // namespace holistic
