#include "init/layout_init.h"

#include <algorithm>
#include <cmath>

#include "energy/human_volume.h"
#include "geometry/camera.h"

namespace holistic {
namespace {

struct Bounds {
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  void add(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  bool empty() const { return !(lo.x() <= hi.x()); }
};

// World point in the room frame (turned by -yaw about z).
Vec3 to_room(const Vec3& p, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return Vec3(c * p.x() + s * p.y(), -s * p.x() + c * p.y(), p.z());
}
Vec3 from_room(const Vec3& p, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return Vec3(c * p.x() - s * p.y(), s * p.x() + c * p.y(), p.z());
}

// Dominant direction of the furniture modulo 90 degrees, weighted by footprint area.
double dominant_yaw(const Scene& scene, double* alignment) {
  double sx = 0, sy = 0, sw = 0;
  for (const SceneObject& o : scene.objects) {
    if (!o.box3d) continue;
    const double w = o.box3d->size.x() * o.box3d->size.y();
    sx += w * std::cos(4.0 * o.box3d->yaw);
    sy += w * std::sin(4.0 * o.box3d->yaw);
    sw += w;
  }
  if (!(sw > 0)) {
    *alignment = 0;
    return 0;
  }
  *alignment = std::hypot(sx, sy) / sw;
  return std::atan2(sy, sx) / 4.0;
}

}  // namespace

bool LayoutInitOptions::validate(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = std::string("layout init: ") + m;
    return false;
  };
  if (!(margin_m >= 0 && ceiling_clearance_m >= 0 && behind_camera_m >= 0))
    return fail("margins must be non-negative");
  if (!(min_side_m > 0 && height_m > 0)) return fail("room sizes must be positive");
  if (!(max_view_floor_m >= 0)) return fail("max_view_floor_m must be non-negative");
  if (!(min_alignment >= 0 && min_alignment <= 1)) return fail("min_alignment must be in [0, 1]");
  if (std::isinf(room_yaw_rad)) return fail("room_yaw_rad must be finite (or NaN: none)");
  return true;
}

YawBox init_layout(const Scene& scene, double floor_z, const std::vector<int>& wall_supported,
                   const LayoutInitOptions& o, LayoutInitReport* report) {
  LayoutInitReport rep;
  if (scene.layout) {
    rep.given = true;
    rep.yaw_rad = scene.layout->yaw;
    if (report) *report = rep;
    return *scene.layout;
  }
  double alignment = 0;
  double yaw = dominant_yaw(scene, &alignment);
  if (alignment < o.min_alignment) yaw = 0.0;
  if (std::isfinite(o.room_yaw_rad)) yaw = o.room_yaw_rad;
  rep.yaw_rad = yaw;
  rep.alignment = alignment;

  // Content that keeps its distance from the walls, and wall objects that touch them.
  Bounds keep, touch;
  std::vector<bool> on_wall(scene.objects.size(), false);
  for (int i : wall_supported)
    if (i >= 0 && i < static_cast<int>(on_wall.size())) on_wall[i] = true;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& obj = scene.objects[i];
    if (!obj.box3d) continue;
    for (const Vec3& c : obj.box3d->corners()) (on_wall[i] ? touch : keep).add(to_room(c, yaw));
    rep.wall_objects += on_wall[i];
  }
  for (const SceneHuman& h : scene.humans) {
    if (!h.pose) continue;
    const HumanGeometry g = HumanGeometry::from_pose(*h.pose);
    for (const YawBox& b : g.parts)
      for (const Vec3& c : b.corners()) keep.add(to_room(c, yaw));
    for (const Vec3& j : g.joints) keep.add(to_room(j, yaw));
  }
  // What the bottom corners of the image see is floor, so inside the room.
  if (scene.image) {
    const double w = scene.image->width, h = scene.image->height;
    for (const Vec2& px : {Vec2(0, h), Vec2(w, h), Vec2(0.5 * w, h)}) {
      Vec3 hit;
      if (intersect_ray_plane_z(Vec3::Zero(), scene.camera.ray_in_world(px), floor_z, &hit) &&
          hit.head<2>().norm() < o.max_view_floor_m)
        keep.add(to_room(hit, yaw));
    }
  }
  const Vec3 cam = Vec3::Zero();
  Vec3 lo = cam - Vec3::Constant(o.behind_camera_m), hi = cam + Vec3::Constant(o.behind_camera_m);
  if (!keep.empty()) {
    lo = lo.cwiseMin(keep.lo - Vec3::Constant(o.margin_m));
    hi = hi.cwiseMax(keep.hi + Vec3::Constant(o.margin_m));
  }
  if (!touch.empty()) {
    lo = lo.cwiseMin(touch.lo);
    hi = hi.cwiseMax(touch.hi);
  }
  // Too small a room grows away from the camera, where the unseen part of it lies.
  for (int k = 0; k < 2; ++k) {
    const double short_by = o.min_side_m - (hi[k] - lo[k]);
    if (short_by <= 0) continue;
    if (hi[k] - cam[k] >= cam[k] - lo[k]) hi[k] += short_by;
    else lo[k] -= short_by;
  }
  const double top = std::max({floor_z + o.height_m, hi.z() + o.ceiling_clearance_m,
                               cam.z() + o.ceiling_clearance_m});
  YawBox room;
  const Vec3 mid_room(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), 0.0);
  room.center = from_room(mid_room, yaw);
  room.center.z() = 0.5 * (floor_z + top);
  room.size = Vec3(hi.x() - lo.x(), hi.y() - lo.y(), top - floor_z);
  room.yaw = yaw;
  if (report) *report = rep;
  return room;
}

}  // namespace holistic
