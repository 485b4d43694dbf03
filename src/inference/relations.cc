#include "inference/relations.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "energy/prior.h"
#include "energy/support.h"
#include "inference/convert.h"

namespace holistic {
namespace {

// How far (m) a child's bottom may be from a candidate parent's top, and its centre
// beyond the parent's footprint, for the parent to be considered.
constexpr double kSupportReachM = 0.3;

double sit_probability(const Problem& problem, int human) {
  return problem.humans[human].actions[kSit];
}

// The object a person is matched to for `action`, or -1.
int matched_object(const Problem& problem, int human, Action action) {
  for (const HoiEdge& e : problem.hoi)
    if (e.human == human && e.action == action) return e.object;
  return -1;
}

bool slide_in_reach(double factor, const InferOptions& options) {
  return factor <= options.max_slide_factor && factor >= 1.0 / options.max_slide_factor;
}

// Two objects may each be the other's best parent from different slides; in each cycle
// the member lowest now is handed to the floor or wall instead.
void break_support_cycles(const SceneState& state, const Problem* problem, std::vector<SupportEdge>* chosen,
                          const std::vector<SupportEdge>* fallback) {
  std::vector<int> edge_of(problem->num_objects(), -1);
  for (size_t k = 0; k < chosen->size(); ++k) edge_of[problem->object_index((*chosen)[k].child)] = static_cast<int>(k);
  for (size_t start = 0; start < chosen->size(); ++start) {
    // Walk up from this edge's child; a walk longer than the number of objects loops.
    std::vector<int> path;
    int node = problem->object_index((*chosen)[start].child);
    while (node >= 0 && path.size() <= chosen->size()) {
      if (std::find(path.begin(), path.end(), node) != path.end()) {
        const auto first = std::find(path.begin(), path.end(), node);
        const int lowest = *std::min_element(first, path.end(), [&](int a, int b) {
          return state.objects[a].center.z() < state.objects[b].center.z();
        });
        (*chosen)[edge_of[lowest]] = (*fallback)[edge_of[lowest]];
        path.clear();
        node = problem->object_index((*chosen)[start].child);  // walk again: more loops?
        continue;
      }
      path.push_back(node);
      const int k = edge_of[node];
      node = (k >= 0 && (*chosen)[k].parent == ParentKind::kObject) ? (*chosen)[k].parent_object : -1;
    }
  }
}

// Objects in someone's hands (read, call, hold): they rest on nothing.
std::vector<bool> held_objects(const Problem& problem) {
  std::vector<bool> held(problem.num_objects(), false);
  for (const HoiEdge& e : problem.hoi)
    if (e.action == kRead || e.action == kCall || e.action == kHold) held[e.object] = true;
  return held;
}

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

}  // namespace

double slide_factor_to(const YawBox& box, double z) {
  // The camera is at height 0: a bottom at or above it, or a target above it, cannot be
  // reached by scaling about the camera.
  const double bottom = box.bottom_z();
  if (bottom > -1e-3 || z > -1e-3) return 1.0;
  return z / bottom;
}

YawBox slid(const YawBox& box, double factor) {
  YawBox out = box;
  out.center *= factor;
  out.size *= factor;
  return out;
}

bool choose_support(const SceneState& state, const InferOptions& options,
                    const CategoryTable& categories, Problem* problem) {
  const StateView view(state);
  std::vector<SupportEdge> chosen, fallback;
  const int no = problem->num_objects();
  const std::vector<bool> held = held_objects(*problem);
  // Size-prior change in support-energy units (the support choice is unweighted).
  const double size_rate =
      options.weights.support > 0 ? options.weights.prior / options.weights.support : 0.0;
  NodeValue moved;
  const int unknown = categories.find("unknown");
  for (int i = 0; i < no; ++i) {
    // An object in a person's hands rests on neither furniture nor floor.
    if (held[i]) continue;
    const NodeId child = problem->object_node(i);
    const int cat = problem->objects[i].category;
    const ObjectObservation& obs = problem->objects[i];
    const YawBox& box = state.objects[i];
    const double size_now = PriorTerm::size_energy(box.size, obs.size_mean_m, obs.size_std_m);
    SupportEdge best{child, ParentKind::kFloor, -1};
    double best_score = INFINITY;
    SupportEdge best_fixed{child, ParentKind::kFloor, -1};  // best of floor and wall
    double best_fixed_score = INFINITY;
    // Each parent is scored where the child is and, when the parent's top is within
    // reach of a slide, where the child would rest on it: the image fixes an object
    // only up to this slide, so a rough depth must not decide what it stands on.
    auto consider = [&](const SupportEdge& e, std::string_view parent_name, double top_z) {
      // The prior counts how often this child stands on the parent compared with an
      // average object (the table's "unknown" pools them all), raised to `lift`: a
      // coffee table is a rare supporter overall, so a book seldom lies on one in the
      // counts, yet given a coffee table under it a book most likely does.
      const double log_p = std::log(categories.support_probability(cat, parent_name)) -
                           options.support_prior_lift * std::log(categories.support_probability(unknown, parent_name));
      double score = SupportTerm::edge_energy(*problem, e, view);
      const double k = std::isfinite(top_z) ? slide_factor_to(box, top_z) : 1.0;
      if (k != 1.0 && slide_in_reach(k, options)) {
        moved.box = slid(box, k);
        const double size_then = PriorTerm::size_energy(moved.box.size, obs.size_mean_m, obs.size_std_m);
        score = std::min(score, SupportTerm::edge_energy(*problem, e, StateView(state, *problem, child, moved)) +
                                    size_rate * (size_then - size_now));
      }
      score -= options.support_lambda * log_p;
      if (score < best_score) {
        best_score = score;
        best = e;
      }
      if (e.parent != ParentKind::kObject && score < best_fixed_score) {
        best_fixed_score = score;
        best_fixed = e;
      }
    };
    consider({child, ParentKind::kFloor, -1}, "floor", view.floor_z());
    consider({child, ParentKind::kWall, -1}, "wall", INFINITY);
    for (int j = 0; j < no; ++j) {
      if (j == i) continue;
      const YawBox& other = state.objects[j];
      // The parent's centre lies below the child's, where the child is or would rest.
      // The parent must be near, where the child is now or where a slide would put it.
      const double k = slide_factor_to(box, other.top_z());
      const YawBox there = slide_in_reach(k, options) ? slid(box, k) : box;
      auto near = [&](const YawBox& b) {
        if (std::abs(b.bottom_z() - other.top_z()) > kSupportReachM) return false;
        const double dx = b.center.x() - other.center.x(), dy = b.center.y() - other.center.y();
        const double reach = other.footprint_radius() + kSupportReachM;
        return dx * dx + dy * dy <= reach * reach;
      };
      const bool below_now = other.center.z() < box.center.z();
      const bool below_there = other.center.z() < there.center.z();
      if (!(below_now && near(box)) && !(below_there && near(there))) continue;
      consider({child, ParentKind::kObject, j}, categories[problem->objects[j].category].name, other.top_z());
    }
    // No parent fits well (its supporter went undetected, say): a support edge to the
    // floor would slide the object down its ray to the floor, far from where it is.
    if (best_score > options.support_none_score) continue;
    chosen.push_back(best);
    fallback.push_back(best_fixed);
  }
  break_support_cycles(state, problem, &chosen, &fallback);
  for (int h = 0; h < problem->num_humans(); ++h) {
    SupportEdge e{problem->human_node(h), ParentKind::kFloor, -1};
    const int seat = matched_object(*problem, h, kSit);
    if (seat >= 0 && sit_probability(*problem, h) >= options.hoi_action_threshold) {
      e.parent = ParentKind::kObject;
      e.parent_object = seat;
    }
    chosen.push_back(e);
  }
  const bool changed =
      chosen.size() != problem->support.size() ||
      !std::equal(chosen.begin(), chosen.end(), problem->support.begin(), [](const auto& a, const auto& b) {
        return a.child == b.child && a.parent == b.parent && a.parent_object == b.parent_object;
      });
  problem->support = std::move(chosen);
  return changed;
}

int settle_on_supports(const Problem& problem, const InferOptions& options, EnergyModel& model,
                       SceneState* state) {
  // Parents first, so a cup follows the book it lies on.
  std::vector<const SupportEdge*> edges;
  for (const SupportEdge& e : problem.support)
    if (problem.is_object_node(e.child) && e.parent != ParentKind::kWall) edges.push_back(&e);
  std::stable_sort(edges.begin(), edges.end(), [&](const SupportEdge* a, const SupportEdge* b) {
    return state->objects[problem.object_index(a->child)].center.z() <
           state->objects[problem.object_index(b->child)].center.z();
  });
  int moved_count = 0;
  NodeValue moved;
  for (const SupportEdge* e : edges) {
    const int i = problem.object_index(e->child);
    const YawBox& box = state->objects[i];
    const double top = e->parent == ParentKind::kFloor ? state->layout.bottom_z()
                                                       : state->objects[e->parent_object].top_z();
    const double k = slide_factor_to(box, top);
    if (k == 1.0 || !slide_in_reach(k, options)) continue;
    moved.box = slid(box, k);
    const StateView before(*state);
    const double d = model.local(StateView(*state, problem, e->child, moved), e->child) - model.local(before, e->child);
    if (!(d < 0)) continue;
    state->objects[i] = moved.box;
    model.commit(*state, e->child);
    ++moved_count;
  }
  return moved_count;
}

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
          if (cost < best_cost) {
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

int match_interactions(const SceneState& state, const InferOptions& options,
                       const HoiPriors& priors, const CategoryTable& categories, int fixed_edges,
                       Problem* problem) {
  problem->hoi.resize(std::min<size_t>(problem->hoi.size(), fixed_edges));
  struct Candidate {
    double energy;
    int human;
    Action action;
    int object;
  };
  std::vector<Candidate> candidates;
  for (int h = 0; h < problem->num_humans(); ++h) {
    const HumanGeometry& g = state.humans[h];
    for (int a = 0; a < kNumInteractions; ++a) {
      const Action action = static_cast<Action>(a);
      if (!priors.has(action) || problem->humans[h].actions[a] < options.hoi_action_threshold) continue;
      if (matched_object(*problem, h, action) >= 0) continue;  // given in the input
      const HoiPrior& prior = priors[action];
      // The gate is a distance, not an energy: before inference the state is off by
      // decimetres, many standard deviations of a hand-held object's prior.
      const Vec3 best = prior.best_anchor(g.joints, g.pose.yaw);
      for (int i = 0; i < problem->num_objects(); ++i) {
        if (!categories.takes_part_in(problem->objects[i].category, action_name(a))) continue;
        const Vec3 anchor = prior.anchor_of(state.objects[i], problem->objects[i].seat_height_fraction);
        if ((anchor - best).norm() > options.hoi_match_radius_m) continue;
        const double k = prior.energy(g.joints, g.pose.yaw, anchor);
        candidates.push_back({k, h, action, i});
      }
    }
  }
  // Greedy by energy: each (person, action) once; a seat holds one sitter.
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    return std::tie(x.energy, x.human, x.action, x.object) < std::tie(y.energy, y.human, y.action, y.object);
  });
  int matched = 0;
  for (const Candidate& c : candidates) {
    if (matched_object(*problem, c.human, c.action) >= 0) continue;
    if (c.action == kSit) {
      bool taken = false;
      for (const HoiEdge& e : problem->hoi) taken = taken || (e.action == kSit && e.object == c.object);
      if (taken) continue;
    }
    problem->hoi.push_back({c.human, c.action, c.object});
    ++matched;
  }
  return matched;
}

std::vector<TopDownObject> sample_top_down(const InferOptions& options, const HoiPriors& priors,
                                           const CategoryTable& categories, SceneState* state,
                                           Problem* problem) {
  std::vector<TopDownObject> created;
  const int num_humans = problem->num_humans();
  for (int h = 0; h < num_humans; ++h) {
    for (int a = 0; a < kNumInteractions; ++a) {
      const Action action = static_cast<Action>(a);
      if (!priors.has(action) || priors[action].categories.empty()) continue;
      if (problem->humans[h].actions[a] < options.top_down_threshold) continue;
      if (matched_object(*problem, h, action) >= 0) continue;
      // A scene holds at most kMaxSceneObjects objects (scene/scene.h), so that its
      // document reads back; a full scene gets no more.
      if (problem->objects.size() >= static_cast<std::size_t>(kMaxSceneObjects)) continue;
      // Every category of the action reaches the same least energy at the mean offset;
      // the prior lists them most typical first, so the first one is created.
      const int cat = categories.find(priors[action].categories.front());
      const Category& c = categories[cat];
      const HumanGeometry& g = state->humans[h];
      ObjectObservation obs;
      obs.category = cat;
      set_category_priors(c, &obs);
      YawBox box;
      box.size = c.size_mean_m;
      box.center = priors[action].center_for_anchor(priors[action].best_anchor(g.joints, g.pose.yaw), box.size.z(),
                                                    obs.seat_height_fraction);
      box.yaw = g.pose.yaw;
      obs.score = problem->humans[h].actions[a];
      // Objects come before humans in the node numbering; appending an object shifts
      // the human nodes, which is why the caller rebinds and re-chooses support next.
      problem->objects.push_back(obs);
      state->objects.push_back(box);
      const int idx = problem->num_objects() - 1;
      problem->hoi.push_back({h, action, idx});
      created.push_back({idx, h, action});
    }
  }
  return created;
}

}  // namespace holistic
