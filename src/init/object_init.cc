#include "init/object_init.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include <Eigen/Dense>

#include "energy/prior.h"

namespace holistic {

namespace {

struct Hypothesis {
  BoxFit fit;
  double cost = INFINITY;  // fit_cost plus the support's
  std::string parent;
  int parent_index = -1;
  bool bottom_hidden = false;
  // The yaw profile's vote for the room direction: sum over the yaw hypotheses of
  // softmin(cost) * (cos 4 yaw, sin 4 yaw). Long when one yaw (modulo 90) fits best.
  Vec2 vote = Vec2::Zero();
};

class ObjectPlacer {
 public:
  ObjectPlacer(Scene* scene, double floor_z, const ObjectInitOptions& o)
      : s_(*scene), floor_z_(floor_z), o_(o), table_(CategoryTable::builtin()) {
    const int n = static_cast<int>(s_.objects.size());
    cat_.resize(n);
    boxes_.resize(n);
    fit_.assign(n, false);
    best_.resize(n);
    for (int i = 0; i < n; ++i) {
      const SceneObject& obj = s_.objects[i];
      cat_[i] = obj.category >= 0 ? obj.category : table_.find(obj.label);
      if (obj.box3d && (o.keep_given_boxes || !obj.bbox2d)) boxes_[i] = obj.box3d;
      else if (obj.bbox2d) fit_[i] = true;
    }
    for (const SupportRelation& r : s_.support) given_parent_[r.child] = r.parent;
    if (std::isfinite(o.room_yaw_rad) && o.manhattan_weight > 0) room_yaw_ = o.room_yaw_rad;
  }

  void run(ObjectInitReport* report) {
    const int n = static_cast<int>(s_.objects.size());
    for (int i = 0; i < n; ++i)
      if (fit_[i]) place_on_room(i);
    for (int pass = 0; pass < o_.support_passes; ++pass)
      for (int i = 0; i < n; ++i)
        if (fit_[i]) place_on_objects(i);
    // Nothing explains it (its bottom above the horizon, no parent under it): the box
    // goes where its size puts it, unsupported.
    for (int i = 0; i < n; ++i) {
      if (!fit_[i] || best_[i].fit.ok) continue;
      best_[i] = best_over_yaws(i, std::nullopt, "", -1, [](const YawBox&) { return 0.0; });
      boxes_[i] = best_[i].fit.box;
      report->warnings.push_back("/objects/" + std::to_string(i) + " (" + s_.objects[i].id +
                                 "): no support explains the detection; placed where its size puts it");
    }
    // Rooms are Manhattan: once the furniture agrees on a direction, yaws the 2D box
    // cannot tell apart are settled in its favour.
    double alignment = 0;
    const double yaw = dominant_yaw(&alignment);
    if (o_.manhattan_weight > 0 && (room_yaw_ || alignment >= o_.min_alignment)) {
      if (!std::isfinite(o_.room_yaw_rad)) room_yaw_ = yaw;
      for (int i = 0; i < n; ++i)
        if (fit_[i]) realign(i);
    }
    for (int i = 0; i < n; ++i)
      if (fit_[i]) refine(i);
    for (int i = 0; i < n; ++i)
      if (fit_[i] && (best_[i].parent == "wall" || best_[i].parent.empty())) lift_above_floor(i);
    for (int i = 0; i < n; ++i) {
      SceneObject& obj = s_.objects[i];
      ObjectInitEntry e;
      e.id = obj.id;
      e.label = obj.label;
      e.category = table_[cat_[i]].name;
      e.known_category = cat_[i] != table_.unknown_index();
      e.given = !fit_[i] && obj.box3d.has_value();
      e.fits = fits_[i];
      e.placed = fit_[i];
      if (fit_[i]) {
        best_[i].fit.box.yaw = std::remainder(best_[i].fit.box.yaw, 2.0 * M_PI);  // the free-yaw refine may wind
        obj.box3d = best_[i].fit.box;
        e.parent = best_[i].parent;
        e.bottom_hidden = best_[i].bottom_hidden;
        e.yaw_rad = best_[i].fit.box.yaw;
        e.iou = best_[i].fit.iou;
        e.size_energy = best_[i].fit.size_energy;
        e.cost = best_[i].cost;
      } else if (obj.box3d) {
        e.yaw_rad = obj.box3d->yaw;
      }
      report->objects.push_back(e);
    }
  }

 private:
  FitRequest request(int i, std::optional<double> support_z, double yaw, bool free_yaw,
                     bool bottom_hidden = false) const {
    FitRequest q;
    q.bottom_hidden = bottom_hidden;
    q.camera = &s_.camera;
    if (s_.image) {
      q.image_width = s_.image->width;
      q.image_height = s_.image->height;
    }
    q.detection = *s_.objects[i].bbox2d;
    q.size_mean_m = table_[cat_[i]].size_mean_m;
    q.size_std_m = table_[cat_[i]].size_std_m;
    q.support_z = support_z;
    q.yaw = yaw;
    q.free_yaw = free_yaw;
    return q;
  }

  double support_penalty(int i, const std::string& parent_name) const {
    const double p = table_.support_probability(cat_[i], parent_name);
    return -o_.weights.support * o_.support_lambda * std::log(p);
  }

  // The best yaw hypothesis under one support; extra(box) adds what depends on the fit.
  Hypothesis best_over_yaws(int i, std::optional<double> support_z, const std::string& parent,
                            int parent_index, const std::function<double(const YawBox&)>& extra,
                            bool bottom_hidden = false) {
    Hypothesis best;
    std::vector<double> yaws;
    for (int k = 0; k < o_.yaw_hypotheses; ++k) yaws.push_back(M_PI * k / o_.yaw_hypotheses);
    if (room_yaw_) {
      yaws.push_back(*room_yaw_);
      yaws.push_back(*room_yaw_ + M_PI / 2);
    }
    std::vector<double> costs(yaws.size(), INFINITY);
    for (size_t k = 0; k < yaws.size(); ++k) {
      const BoxFit f = fit_box(request(i, support_z, yaws[k], false, bottom_hidden), o_);
      ++fits_[i];
      if (!f.ok) continue;
      costs[k] = f.fit_cost + extra(f.box) + align_cost(f.box.yaw) +
                 (parent_index < 0 && !bottom_hidden ? occlusion_cost(i, f.box) : 0.0);
      if (costs[k] < best.cost) best = {f, costs[k], parent, parent_index, bottom_hidden};
    }
    if (best.fit.ok) {
      double sum = 0;
      for (int k = 0; k < o_.yaw_hypotheses; ++k) {  // the even grid only, so no bias
        const double w = std::exp(-(costs[k] - best.cost) / o_.yaw_vote_temperature);
        best.vote += w * Vec2(std::cos(4 * yaws[k]), std::sin(4 * yaws[k]));
        sum += w;
      }
      if (sum > 0) best.vote /= sum;
    }
    return best;
  }

  // The bottom of a detection, seen inside another object's image, cannot rest on the
  // floor (or hang on a wall) wholly behind that object: it would be hidden. A book on a
  // night stand, seen over the night stand's top, would otherwise be as happy on the
  // floor behind it, farther and larger: the size prior of small things is loose.
  double occlusion_cost(int i, const YawBox& box) const {
    if (!(o_.occlusion_penalty > 0)) return 0.0;
    const Rect2& d = *s_.objects[i].bbox2d;
    const Vec2 foot(0.5 * (d.x1 + d.x2), d.y2);
    double near = INFINITY;
    for (const Vec3& c : box.corners()) near = std::min(near, (s_.camera.cam_from_world * c).z());
    for (size_t j = 0; j < boxes_.size(); ++j) {
      if (static_cast<int>(j) == i || !boxes_[j] || !s_.objects[j].bbox2d) continue;
      const Rect2& e = *s_.objects[j].bbox2d;
      if (!(foot.x() > e.x1 && foot.x() < e.x2 && foot.y() > e.y1 && foot.y() < e.y2)) continue;
      double far = -INFINITY;
      for (const Vec3& c : boxes_[j]->corners()) far = std::max(far, (s_.camera.cam_from_world * c).z());
      if (near > far) return o_.occlusion_penalty;
    }
    return 0.0;
  }

  // The Manhattan term: 0 square to the room, manhattan_weight at 45 degrees.
  double align_cost(double yaw) const {
    if (!room_yaw_) return 0.0;
    const double s = std::sin(2.0 * (yaw - *room_yaw_));
    return o_.manhattan_weight * s * s;
  }

  // Dominant direction modulo 90 degrees: the fitted objects' yaw votes and the given
  // boxes' yaws, weighted by footprint area and elongation (a square footprint says
  // nothing about its yaw).
  double dominant_yaw(double* alignment) const {
    Vec2 sum = Vec2::Zero();
    double sw = 0;
    for (size_t i = 0; i < boxes_.size(); ++i) {
      if (!boxes_[i]) continue;
      const Vec3& sz = boxes_[i]->size;
      const double w = sz.x() * sz.y() * std::abs(sz.x() - sz.y()) / std::max(sz.x(), sz.y());
      const Vec2 vote = fit_[i] ? best_[i].vote
                                : Vec2(std::cos(4 * boxes_[i]->yaw), std::sin(4 * boxes_[i]->yaw));
      sum += w * vote;
      sw += w;
    }
    *alignment = sw > 0 ? sum.norm() / sw : 0.0;
    return std::atan2(sum.y(), sum.x()) / 4.0;
  }

  // The yaw hypotheses again, on the support already chosen, with the Manhattan term.
  void realign(int i) {
    const Hypothesis h = best_[i];
    if (!h.fit.ok) return;
    std::optional<double> z;
    if (h.parent == "floor") z = floor_z_;
    else if (h.parent_index >= 0) z = boxes_[h.parent_index]->top_z();
    const double pen = h.parent.empty() ? 0.0 : support_penalty(i, h.parent_index >= 0 ? table_[cat_[h.parent_index]].name : h.parent);
    const double ws = o_.weights.support;
    const std::optional<YawBox> parent = h.parent_index >= 0 ? boxes_[h.parent_index] : std::nullopt;
    const double hidden = h.bottom_hidden ? o_.hidden_bottom_penalty : 0.0;
    best_[i] = best_over_yaws(
        i, z, h.parent, h.parent_index,
        [&](const YawBox& b) { return pen + hidden + (parent ? ws * (1.0 - xy_overlap_ratio(b, *parent)) : 0.0); },
        h.bottom_hidden);
    if (!best_[i].fit.ok) best_[i] = h;
    boxes_[i] = best_[i].fit.box;
  }

  bool allowed(int i, const std::string& parent) const {
    auto it = given_parent_.find(s_.objects[i].id);
    return it == given_parent_.end() || it->second == parent;
  }

  void consider(int i, const Hypothesis& h) {
    // A placement must explain its detection: far enough away, any box projects to
    // nothing and costs no more than a poor fit.
    if (h.fit.iou < o_.min_fit_iou) return;
    if (h.cost < best_[i].cost) {
      best_[i] = h;
      boxes_[i] = h.fit.box;
    }
  }

  // Floor, and a wall for categories that hang on walls.
  void place_on_room(int i) {
    const bool forced_object = !allowed(i, "floor") && !allowed(i, "wall");
    if (allowed(i, "floor") || forced_object) {
      const double pen = support_penalty(i, "floor");
      consider(i, best_over_yaws(i, floor_z_, "floor", -1, [&](const YawBox&) { return pen; }));
    }
    const int occluder = o_.hidden_bottoms ? occluder_of(i) : -1;
    if (occluder >= 0 && (allowed(i, "floor") || forced_object)) {
      const double pen = support_penalty(i, "floor") + o_.hidden_bottom_penalty;
      consider(i, best_over_yaws(
                      i, floor_z_, "floor", -1,
                      [&](const YawBox& b) { return pen + (in_front_of(i, b, occluder) ? o_.occlusion_penalty : 0.0); },
                      true));
    }
    const double p_wall = table_.support_probability(cat_[i], "wall");
    if (allowed(i, "wall") && (p_wall >= o_.wall_min_probability || !allowed(i, "floor"))) {
      // Where the walls are is not known yet: the depth comes from the size prior, and
      // the layout step puts a wall behind the object.
      const double pen = support_penalty(i, "wall");
      consider(i, best_over_yaws(i, std::nullopt, "wall", -1, [&](const YawBox&) { return pen; }));
    }
  }

  // Another detection containing i's bottom edge and reaching lower in the image (so
  // nearer, standing in front), or -1.
  int occluder_of(int i) const {
    const Rect2& d = *s_.objects[i].bbox2d;
    const Vec2 foot(0.5 * (d.x1 + d.x2), d.y2);
    int best = -1;
    for (size_t j = 0; j < s_.objects.size(); ++j) {
      if (static_cast<int>(j) == i || !s_.objects[j].bbox2d) continue;
      const Rect2& e = *s_.objects[j].bbox2d;
      if (foot.x() > e.x1 && foot.x() < e.x2 && foot.y() > e.y1 && e.y2 > d.y2 + 2.0 &&
          (best < 0 || e.area() > s_.objects[best].bbox2d->area()))
        best = static_cast<int>(j);
    }
    return best;
  }

  // True when box b of object i would stand nearer the camera than its occluder j.
  bool in_front_of(int i, const YawBox& b, int j) const {
    if (!boxes_[j]) return false;
    return (s_.camera.cam_from_world * b.center).z() < (s_.camera.cam_from_world * boxes_[j]->center).z();
  }

  bool ray_meets_top(const Vec2& pixel, const YawBox& parent, double reach_m) const {
    Vec3 hit;
    if (!intersect_ray_plane_z(Vec3::Zero(), s_.camera.ray_in_world(pixel), parent.top_z(), &hit)) return false;
    YawBox grown = parent;
    grown.size.x() += 2 * reach_m;
    grown.size.y() += 2 * reach_m;
    grown.center.z() = hit.z();
    return grown.contains(hit);
  }

  bool would_cycle(int child, int parent) const {
    for (int j = parent, hops = 0; j >= 0 && hops <= static_cast<int>(best_.size()); ++hops) {
      if (j == child) return true;
      j = fit_[j] ? best_[j].parent_index : -1;
    }
    return false;
  }

  Rect2 image_rect_of(int j) const {
    if (s_.objects[j].bbox2d) return *s_.objects[j].bbox2d;
    Rect2 r;
    if (boxes_[j] && projected_rect(*boxes_[j], s_.camera, 0, 0, &r)) return r;
    return Rect2{};
  }

  void place_on_objects(int i) {
    const Rect2& d = *s_.objects[i].bbox2d;
    const Vec2 foot(0.5 * (d.x1 + d.x2), d.y2);
    for (int j = 0; j < static_cast<int>(s_.objects.size()); ++j) {
      if (j == i || !boxes_[j] || table_[cat_[j]].small) continue;
      const std::string& name = table_[cat_[j]].name;
      const std::string& id = s_.objects[j].id;
      if (!allowed(i, id)) continue;
      const bool forced = given_parent_.count(s_.objects[i].id) > 0;
      const double p = table_.support_probability(cat_[i], name);
      if (!forced && p < o_.min_parent_probability) continue;
      const YawBox parent = *boxes_[j];
      if (parent.top_z() < floor_z_ + 0.1 || would_cycle(i, j)) continue;
      // In the image, the child's bottom edge lies on the parent's box.
      const Rect2 pr = image_rect_of(j);
      const double mx = 0.1 * pr.width(), my = 0.1 * pr.height();
      if (!forced && (foot.x() < pr.x1 - mx || foot.x() > pr.x2 + mx || foot.y() < pr.y1 - my ||
                      foot.y() > pr.y2 + my))
        continue;
      // The bottom edge's ray meets the parent's top within reach of its footprint, or
      // the child cannot stand on it (this prunes most furniture pairs before any fit).
      if (!forced && !ray_meets_top(foot, parent, o_.parent_reach_m))
        continue;
      const double pen = support_penalty(i, name);
      const double ws = o_.weights.support;
      const Hypothesis h = best_over_yaws(i, parent.top_z(), id, j, [&](const YawBox& b) {
        return pen + ws * (1.0 - xy_overlap_ratio(b, parent));
      });
      // A parent the input names replaces the provisional floor fit whatever it costs.
      if (forced && h.fit.ok) {
        best_[i] = h;
        boxes_[i] = h.fit.box;
      } else {
        consider(i, h);
      }
    }
  }

  void refine(int i) {
    Hypothesis& h = best_[i];
    if (!h.fit.ok) return;
    std::optional<double> z;
    double extra = 0.0;
    if (h.parent == "floor") z = floor_z_;
    else if (h.parent_index >= 0) z = boxes_[h.parent_index]->top_z();
    const BoxFit f = fit_box(request(i, z, h.fit.box.yaw, true, h.bottom_hidden), o_);
    ++fits_[i];
    if (!f.ok) return;
    if (h.bottom_hidden) extra += o_.hidden_bottom_penalty;
    if (h.parent_index >= 0) extra += o_.weights.support * (1.0 - xy_overlap_ratio(f.box, *boxes_[h.parent_index]));
    const double pen = h.parent.empty() ? 0.0 : support_penalty(i, h.parent_index >= 0 ? table_[cat_[h.parent_index]].name : h.parent);
    const double cost = f.fit_cost + extra + pen + align_cost(f.box.yaw);
    // A parent refined before its child may have changed height: the child's old fit then
    // no longer rests on it, and its cost, scored on the old top, compares nothing.
    const bool parent_moved = h.parent_index >= 0 && std::abs(h.fit.box.bottom_z() - *z) > 1e-9;
    if (cost < h.cost || parent_moved) {
      h.fit = f;
      h.cost = cost;
      boxes_[i] = f.box;
    }
  }

  // A free-depth box that dips below the floor is brought nearer and shrunk about the
  // camera until it rests on it: scaling about the camera leaves its image unchanged.
  void lift_above_floor(int i) {
    YawBox& b = best_[i].fit.box;
    if (!(b.bottom_z() < floor_z_) || !(floor_z_ < 0.0)) return;
    const double k = floor_z_ / b.bottom_z();
    b.center *= k;
    b.size *= k;
    best_[i].fit.size_energy = PriorTerm::size_energy(b.size, table_[cat_[i]].size_mean_m, table_[cat_[i]].size_std_m);
    boxes_[i] = b;
  }

  Scene& s_;
  double floor_z_;
  const ObjectInitOptions& o_;
  const CategoryTable& table_;
  std::vector<int> cat_;
  std::vector<std::optional<YawBox>> boxes_;
  std::vector<bool> fit_;
  std::vector<Hypothesis> best_;
  std::map<int, int> fits_;
  std::optional<double> room_yaw_;  // set once the furniture agrees on a direction
  std::map<std::string, std::string> given_parent_;
};

}  // namespace

ObjectInitReport init_objects(Scene* scene, double floor_z, const ObjectInitOptions& options) {
  ObjectInitReport report;
  ObjectPlacer placer(scene, floor_z, options);
  placer.run(&report);
  const CategoryTable& table = CategoryTable::builtin();
  for (size_t i = 0; i < scene->objects.size(); ++i) {
    const SceneObject& o = scene->objects[i];
    if (!o.box3d)
      report.warnings.push_back("/objects/" + std::to_string(i) + " (" + o.id +
                                "): neither bbox2d nor box3d; left without a 3D box");
    const int cat = o.category >= 0 ? o.category : table.find(o.label);
    if (cat == table.unknown_index() && o.label != "unknown")
      report.warnings.push_back("/objects/" + std::to_string(i) + " (" + o.id + "): unknown category \"" +
                                o.label + "\"; using the generic size and support prior");
  }
  return report;
}

}  // namespace holistic
