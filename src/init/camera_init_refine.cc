// The second pass of step 1 (camera_init.h refine_camera). The first pass scores a
// camera by the heights it implies, with a mean footprint standing in for each object's
// depth; here the objects already have a yaw, so each candidate camera re-fits their
// boxes on its floor and is scored by how well they fit (2D sides and all three sizes).
#include <algorithm>
#include <cmath>

#include "geometry/camera.h"
#include "init/camera_init.h"
#include "init/camera_init_internal.h"
#include "init/object_init.h"
#include "scene/categories.h"

namespace holistic {
namespace {

struct FloorItem {
  Rect2 detection;
  Vec3 mean, std;
  YawBox box;  // the first pass' fit: its yaw is kept, it warm-starts every re-fit
  double weight = 1.0;
};

class RefineObjective {
 public:
  RefineObjective(const Scene& s, std::vector<FloorItem> items, std::vector<HeightEvidence> people,
                  const CameraInitOptions& o, const ObjectInitOptions& oo)
      : s_(s), items_(std::move(items)), people_(std::move(people)), o_(o), oo_(oo) {}

  double operator()(double pitch, double roll, double log_h) const {
    const double h = std::exp(log_h);
    if (!(h >= o_.min_height_m && h <= o_.max_height_m)) return INFINITY;
    Camera cam;
    cam.K = s_.camera.K;
    cam.cam_from_world = cam_from_world_from_pitch_roll(pitch, roll);
    double sum = 0;
    for (const FloorItem& it : items_) {
      FitRequest q;
      q.camera = &cam;
      if (s_.image) {
        q.image_width = s_.image->width;
        q.image_height = s_.image->height;
      }
      q.detection = it.detection;
      q.size_mean_m = it.mean;
      q.size_std_m = it.std;
      q.support_z = -h;
      q.yaw = it.box.yaw;
      YawBox start = it.box;
      start.center.z() = -h + 0.5 * start.size.z();
      q.start = start;
      const BoxFit f = fit_box(q, oo_);
      const double e = std::isfinite(f.ls_cost) ? std::sqrt(2.0 * f.ls_cost) : 1e3;
      sum += it.weight * camera_detail::cauchy(e, o_.refine_robust_scale);
    }
    for (const HeightEvidence& p : people_) {
      const double z = camera_detail::unit_height(p, cam.K, cam.cam_from_world);
      const double r = camera_detail::height_residual(p, z, h);
      sum += p.weight * camera_detail::cauchy(std::isfinite(r) ? r : 3.0 * o_.robust_scale, o_.robust_scale);
    }
    const double dp = (pitch - o_.pitch_prior_mean_rad) / o_.pitch_prior_std_rad;
    const double dr = (roll - o_.roll_prior_mean_rad) / o_.roll_prior_std_rad;
    const double dh = (h - o_.height_prior_mean_m) / o_.height_prior_std_m;
    return sum + 0.5 * (dp * dp + dr * dr + dh * dh);
  }

 private:
  const Scene& s_;
  std::vector<FloorItem> items_;
  std::vector<HeightEvidence> people_;
  const CameraInitOptions& o_;
  const ObjectInitOptions& oo_;
};

}  // namespace

CameraEstimate refine_camera(const Scene& scene, const CameraEstimate& first,
                             const std::vector<int>& floor_objects, const CameraInitOptions& o,
                             const ObjectInitOptions& oo) {
  if (!o.refine_with_objects || first.source != "estimated") return first;
  const CategoryTable& table = CategoryTable::builtin();
  std::vector<FloorItem> items;
  std::vector<int> categories;
  for (int i : floor_objects) {
    if (i < 0 || i >= static_cast<int>(scene.objects.size())) continue;
    const SceneObject& obj = scene.objects[i];
    if (!obj.bbox2d || !obj.box3d) continue;
    const int cat = obj.category >= 0 ? obj.category : table.find(obj.label);
    if (cat == table.unknown_index()) continue;  // a generic prior says nothing
    const Category& c = table[cat];
    const double p_floor = table.support_probability(cat, "floor");
    if (c.small || p_floor < o.min_floor_probability) continue;
    items.push_back({*obj.bbox2d, c.size_mean_m, c.size_std_m, *obj.box3d, obj.score * p_floor});
    categories.push_back(cat);
  }
  if (items.empty()) return first;
  std::vector<double*> weights;
  for (FloorItem& it : items) weights.push_back(&it.weight);
  camera_detail::share_category_weights(categories, o.same_category_correlation, &weights);
  std::vector<HeightEvidence> people;
  for (const HeightEvidence& e : first.evidence)
    if (e.human) people.push_back(e);
  const RefineObjective f(scene, std::move(items), std::move(people), o, oo);

  double x[3] = {first.pitch_rad, first.roll_rad, std::log(first.height_m)};
  double best = f(x[0], x[1], x[2]);
  double step[3] = {0.5 * M_PI / 180, 0.5 * M_PI / 180, 0.02};
  const double min_step[3] = {o.fine_step_rad, o.fine_step_rad, 5e-4};
  const double lo[3] = {o.pitch_min_rad, -o.roll_max_rad, std::log(o.min_height_m)};
  const double hi[3] = {o.pitch_max_rad, o.roll_max_rad, std::log(o.max_height_m)};
  // A known height (a layout in the input, or known_height_m) stays as it is.
  const int dims = (scene.layout || o.known_height_m > 0) ? 2 : 3;
  int evaluations = 1;
  while (evaluations < o.refine_max_evaluations) {
    bool moved = false;
    for (int k = 0; k < dims && evaluations < o.refine_max_evaluations; ++k) {
      for (double sign : {1.0, -1.0}) {
        double y[3] = {x[0], x[1], x[2]};
        y[k] = std::clamp(y[k] + sign * step[k], lo[k], hi[k]);
        const double v = f(y[0], y[1], y[2]);
        ++evaluations;
        if (v < best - 1e-12) {
          best = v;
          std::copy(y, y + 3, x);
          moved = true;
          break;
        }
      }
    }
    if (!moved) {
      bool any = false;
      for (int k = 0; k < dims; ++k) {
        step[k] *= 0.5;
        any = any || step[k] >= min_step[k];
      }
      if (!any) break;
    }
  }
  CameraEstimate out = first;
  out.pitch_rad = x[0];
  out.roll_rad = x[1];
  out.height_m = std::exp(x[2]);
  out.energy = best;
  out.refined = true;
  out.refine_evaluations = evaluations;
  const Mat3 R = cam_from_world_from_pitch_roll(out.pitch_rad, out.roll_rad);
  out.implied_height_m.clear();
  for (const HeightEvidence& e : out.evidence)
    out.implied_height_m.push_back(implied_height(e, scene.camera.K, R, out.height_m));
  return out;
}

}  // namespace holistic
