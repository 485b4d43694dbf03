#include "inference/relations.h"

#include <algorithm>
#include <cmath>
#include <tuple>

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

}  // namespace

bool choose_support(const SceneState& state, const InferOptions& options,
                    const CategoryTable& categories, Problem* problem) {
  const StateView view(state);
  std::vector<SupportEdge> chosen;
  const int no = problem->num_objects();
  std::vector<bool> held(no, false);
  for (const HoiEdge& e : problem->hoi)
    if (e.action == kRead || e.action == kCall || e.action == kHold) held[e.object] = true;
  for (int i = 0; i < no; ++i) {
    // An object in a person's hands rests on neither furniture nor floor.
    if (held[i]) continue;
    const NodeId child = problem->object_node(i);
    const int cat = problem->objects[i].category;
    const YawBox& box = state.objects[i];
    SupportEdge best{child, ParentKind::kFloor, -1};
    double best_score = INFINITY;
    auto consider = [&](const SupportEdge& e, std::string_view parent_name) {
      const double p = categories.support_probability(cat, parent_name);
      const double score =
          SupportTerm::edge_energy(*problem, e, view) - options.support_lambda * std::log(p);
      if (score < best_score) {
        best_score = score;
        best = e;
      }
    };
    consider({child, ParentKind::kFloor, -1}, "floor");
    consider({child, ParentKind::kWall, -1}, "wall");
    for (int j = 0; j < no; ++j) {
      if (j == i) continue;
      const YawBox& other = state.objects[j];
      // A parent's centre lies below the child's: this keeps the support graph acyclic.
      // The rest only asks the parent to be near, not already right: a rough initial
      // state often has a cup's bottom a little below the table top or beside it, and a
      // cup handed to the floor slides down its ray and never comes back.
      if (other.center.z() >= box.center.z()) continue;
      if (std::abs(box.bottom_z() - other.top_z()) > kSupportReachM) continue;
      const double dx = box.center.x() - other.center.x(), dy = box.center.y() - other.center.y();
      const double reach = other.footprint_radius() + kSupportReachM;
      if (dx * dx + dy * dy > reach * reach) continue;
      consider({child, ParentKind::kObject, j}, categories[problem->objects[j].category].name);
    }
    chosen.push_back(best);
  }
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
      const Vec3 best = prior.best_center(g.joints, g.pose.yaw);
      for (int i = 0; i < problem->num_objects(); ++i) {
        if (!categories.takes_part_in(problem->objects[i].category, action_name(a))) continue;
        if ((state.objects[i].center - best).norm() > options.hoi_match_radius_m) continue;
        const double k = prior.energy(g.joints, g.pose.yaw, state.objects[i].center);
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
      // Every category of the action reaches the same least energy at the mean offset;
      // the prior lists them most typical first, so the first one is created.
      const int cat = categories.find(priors[action].categories.front());
      const Category& c = categories[cat];
      const HumanGeometry& g = state->humans[h];
      YawBox box;
      box.center = priors[action].best_center(g.joints, g.pose.yaw);
      box.size = c.size_mean_m;
      box.yaw = g.pose.yaw;
      ObjectObservation obs;
      obs.category = cat;
      set_category_priors(c, &obs);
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
