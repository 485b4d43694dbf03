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

// Whether a person's posture is one of sitting: thighs within 45 degrees of the
// horizontal (the mean over both legs of the hip-to-knee drop over the thigh's length at
// most sin 45). Real sitters' thighs slope 6-20 degrees (i3DB's, on sofas, chairs and
// a stool), a stander's or walker's 45-90. The sampler moves, turns and scales a person
// but keeps the posture, so a sit edge for someone standing (labelled `sit` as they are
// about to) can never be met: matched to a sofa, the edge and the sitter's support on
// the seat carried them onto its footprint; unmatched, top-down sampling made a chair
// at the standing pelvis (i3DB Scene04).
bool sitting_posture(const HumanGeometry& g) {
  double slope = 0.0;
  for (const auto& [hip, knee] : {std::pair{kRightHip, kRightKnee}, std::pair{kLeftHip, kLeftKnee}}) {
    const Vec3 thigh = g.joints[hip] - g.joints[knee];
    const double length = thigh.norm();
    slope += length > 0.0 ? thigh.z() / length : 1.0;
  }
  return 0.5 * slope <= std::sqrt(0.5);
}

// The object a person is matched to for `action`, or -1.
int matched_object(const Problem& problem, int human, Action action) {
  for (const HoiEdge& e : problem.hoi)
    if (e.human == human && e.action == action) return e.object;
  return -1;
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

bool slide_in_reach(double factor, const InferOptions& options) {
  return factor <= options.max_slide_factor && factor >= 1.0 / options.max_slide_factor;
}

std::vector<bool> held_objects(const Problem& problem) {
  std::vector<bool> held(problem.num_objects(), false);
  for (const HoiEdge& e : problem.hoi)
    if (e.action == kRead || e.action == kCall || e.action == kHold) held[e.object] = true;
  return held;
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
    const double size_now = PriorTerm::size_energy(box.size, obs.size_mean_m, obs.size_std_m, problem->size_prior_nu);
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
        const double size_then =
            PriorTerm::size_energy(moved.box.size, obs.size_mean_m, obs.size_std_m, problem->size_prior_nu);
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

namespace {

constexpr double kTopDownOverlapFraction = 0.1;

}  // namespace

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
      if (action == kSit && !sitting_posture(g)) continue;
      const HoiPrior& prior = priors[action];
      // The gate is a distance, not an energy: before inference the state is off by
      // decimetres, many standard deviations of a hand-held object's prior.
      const Vec3 best = prior.best_anchor(g.joints, g.pose.yaw);
      for (int i = 0; i < problem->num_objects(); ++i) {
        if (!categories.takes_part_in(problem->objects[i].category, action_name(a))) continue;
        const Vec3 anchor =
            prior.anchor_for(state.objects[i], problem->objects[i].seat_height_fraction, g.joints, g.pose.yaw);
        // A seat or a table is near when the prior's point lies near its footprint: their
        // anchors move with their yaw (the side one faces), which a start from 2D may
        // have wrong.
        const double gap = prior.anchor == HoiPrior::Anchor::kCenter
                               ? (anchor - best).norm()
                               : state.objects[i].footprint_distance(best);
        if (gap > options.hoi_match_radius_m) continue;
        const double k = prior.energy(g.joints, g.pose.yaw, anchor);
        // A table one could not sit at (its top at knee height, a coffee table's, where a
        // desk's is at the elbow) scores beyond the robust factor's cap: matched, it would
        // still pull near the cap, raising the top toward the elbow (and, to keep its
        // image, the whole box away from the camera).
        if (prior.anchor == HoiPrior::Anchor::kTableEdge && problem->hoi_outlier_nats > 0 &&
            k - prior.log_normalizer > problem->hoi_outlier_nats)
          continue;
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
      const HumanGeometry& g = state->humans[h];
      if (action == kSit && !sitting_posture(g)) continue;
      // Every category of the action reaches the same least energy at the mean offset;
      // the prior lists them most typical first, so the first one is created.
      const int cat = categories.find(priors[action].categories.front());
      const Category& c = categories[cat];
      ObjectObservation obs;
      obs.category = cat;
      set_category_priors(c, &obs);
      YawBox box;
      box.size = c.size_mean_m;
      box.yaw = g.pose.yaw;
      box = priors[action].placed_at_anchor(box, priors[action].best_anchor(g.joints, g.pose.yaw),
                                            obs.seat_height_fraction, g.joints, g.pose.yaw);
      // Where a detected object already stands the detector saw what is there: a made
      // object taking a tenth of its volume from one would be a second thing in one place
      // (a desk made in front of a sofa's sitter, inside the coffee table the sitter does
      // not sit at).
      bool taken = false;
      const double volume = box.size.prod();
      for (int i = 0; i < problem->num_objects() && !taken; ++i)
        taken = intersection_volume(box, state->objects[i]) > kTopDownOverlapFraction * volume;
      if (taken) continue;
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
