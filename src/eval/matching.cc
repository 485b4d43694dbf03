// Matching predicted objects and people to the truth (metrics.h says the rules).
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>

#include "eval/metrics.h"
#include "geometry/box.h"
#include "scene/categories.h"

namespace holistic {
namespace {

// Minimum-cost assignment of rows to columns (Hungarian algorithm, O(n^2 m)); returns
// the column of each row, -1 when there are more rows than columns and a row is left.
std::vector<int> hungarian(const std::vector<std::vector<double>>& cost) {
  const int n = static_cast<int>(cost.size());
  if (n == 0) return {};
  const int m = static_cast<int>(cost[0].size());
  if (m == 0) return std::vector<int>(n, -1);
  if (n > m) {  // solve the transpose, so rows never outnumber columns
    std::vector<std::vector<double>> t(m, std::vector<double>(n));
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j) t[j][i] = cost[i][j];
    const std::vector<int> col_row = hungarian(t);
    std::vector<int> out(n, -1);
    for (int j = 0; j < m; ++j)
      if (col_row[j] >= 0) out[col_row[j]] = j;
    return out;
  }
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0), v(m + 1, 0);
  std::vector<int> p(m + 1, 0), way(m + 1, 0);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(m + 1, inf);
    std::vector<bool> used(m + 1, false);
    do {
      used[j0] = true;
      const int i0 = p[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = cost[i0 - 1][j - 1] - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0);
  }
  std::vector<int> out(n, -1);
  for (int j = 1; j <= m; ++j)
    if (p[j] > 0) out[p[j] - 1] = j - 1;
  return out;
}

double mean_joint_distance(const HumanPose& a, const HumanPose& b) {
  const Joints3 ja = a.joints_in_world(), jb = b.joints_in_world();
  double s = 0;
  for (int k = 0; k < kNumJoints; ++k) s += (ja[k] - jb[k]).norm();
  return s / kNumJoints;
}

// Pairs the unmatched rows and columns by an assignment on `score` (higher is better);
// pairs scoring `floor` or less stay unmatched.
template <typename Score>
void assign(int rows, int cols, std::vector<int>* row_match, std::vector<bool>* col_used, Score score,
            double floor, std::vector<MatchKind>* kinds, MatchKind kind) {
  std::vector<int> r_idx, c_idx;
  for (int i = 0; i < rows; ++i)
    if ((*row_match)[i] < 0) r_idx.push_back(i);
  for (int j = 0; j < cols; ++j)
    if (!(*col_used)[j]) c_idx.push_back(j);
  if (r_idx.empty() || c_idx.empty()) return;
  std::vector<std::vector<double>> cost(r_idx.size(), std::vector<double>(c_idx.size()));
  for (size_t a = 0; a < r_idx.size(); ++a)
    for (size_t b = 0; b < c_idx.size(); ++b) cost[a][b] = -std::max(score(r_idx[a], c_idx[b]), floor);
  const std::vector<int> pick = hungarian(cost);
  for (size_t a = 0; a < r_idx.size(); ++a) {
    if (pick[a] < 0) continue;
    const int i = r_idx[a], j = c_idx[pick[a]];
    if (!(score(i, j) > floor)) continue;
    (*row_match)[i] = j;
    (*col_used)[j] = true;
    (*kinds)[i] = kind;
  }
}

}  // namespace

bool EvalOptions::validate(std::string* error) const {
  if (!(match_radius_m >= 0 && std::isfinite(match_radius_m) && human_match_m > 0 && std::isfinite(human_match_m))) {
    if (error) *error = "match_radius_m must be >= 0 and human_match_m > 0 (metres)";
    return false;
  }
  return true;
}

SceneMatching match_scenes(const Scene& pred, const Scene& truth, const EvalOptions& options) {
  // The assignment is cubic in the counts: the documented limits (scene/scene.h) keep it
  // under about 1e8 steps.
  for (const Scene* s : {&pred, &truth})
    if (s->objects.size() > static_cast<std::size_t>(kMaxSceneObjects) ||
        s->humans.size() > static_cast<std::size_t>(kMaxSceneHumans))
      throw std::invalid_argument(std::string(s == &pred ? "prediction" : "truth") + " has more than " +
                                  std::to_string(kMaxSceneObjects) + " objects or " +
                                  std::to_string(kMaxSceneHumans) + " people");
  const CategoryTable& cats = CategoryTable::builtin();
  SceneMatching m;
  const int nt = static_cast<int>(truth.objects.size()), np = static_cast<int>(pred.objects.size());
  m.object_of_truth.assign(nt, -1);
  m.object_kind.assign(nt, MatchKind::kNone);
  std::vector<bool> used(np, false);
  for (int i = 0; i < nt; ++i) {
    const int j = pred.find_object(truth.objects[i].id);
    if (j < 0 || used[j]) continue;
    m.object_of_truth[i] = j;
    m.object_kind[i] = MatchKind::kId;
    used[j] = true;
  }
  auto iou = [&](int i, int j) {
    const auto& a = truth.objects[i].box3d;
    const auto& b = pred.objects[j].box3d;
    return a && b ? iou3d(*a, *b) : 0.0;
  };
  assign(nt, np, &m.object_of_truth, &used, iou, 1e-9, &m.object_kind, MatchKind::kIou);
  // Centre distance for what overlaps nothing; nearest pairs first.
  auto category = [&](const SceneObject& o) { return o.category >= 0 ? o.category : cats.find(o.label); };
  std::vector<std::tuple<double, int, int>> near;
  for (int i = 0; i < nt; ++i) {
    if (m.object_of_truth[i] >= 0 || !truth.objects[i].box3d) continue;
    const int ct = category(truth.objects[i]);
    for (int j = 0; j < np; ++j) {
      if (used[j] || !pred.objects[j].box3d) continue;
      const int cp = category(pred.objects[j]);
      if (ct != cp && !(cats[ct].small && cats[cp].small)) continue;
      const double d = (pred.objects[j].box3d->center - truth.objects[i].box3d->center).norm();
      if (d <= options.match_radius_m) near.emplace_back(d, i, j);
    }
  }
  std::sort(near.begin(), near.end());
  for (const auto& [d, i, j] : near) {
    if (m.object_of_truth[i] >= 0 || used[j]) continue;
    m.object_of_truth[i] = j;
    m.object_kind[i] = MatchKind::kDistance;
    used[j] = true;
  }

  const int ht = static_cast<int>(truth.humans.size()), hp = static_cast<int>(pred.humans.size());
  m.human_of_truth.assign(ht, -1);
  m.human_kind.assign(ht, MatchKind::kNone);
  std::vector<bool> hused(hp, false);
  for (int i = 0; i < ht; ++i) {
    const int j = pred.find_human(truth.humans[i].id);
    if (j < 0 || hused[j]) continue;
    m.human_of_truth[i] = j;
    m.human_kind[i] = MatchKind::kId;
    hused[j] = true;
  }
  // People: closeness (human_match_m minus the mean joint distance) as the score.
  auto closeness = [&](int i, int j) {
    const auto& a = truth.humans[i].pose;
    const auto& b = pred.humans[j].pose;
    return a && b ? options.human_match_m - mean_joint_distance(*a, *b) : 0.0;
  };
  assign(ht, hp, &m.human_of_truth, &hused, closeness, 0.0, &m.human_kind, MatchKind::kDistance);
  return m;
}

}  // namespace holistic
