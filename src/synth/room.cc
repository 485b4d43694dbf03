// The room, the camera and the furniture of a synthetic scene (generator.h).
//
// Conventions of the generated furniture (local frame before yaw): tables, desks, sofas,
// benches, beds and storage pieces face their local +y (people sit or stand on that side,
// the back goes against a wall); chairs and stools face their local +x, as in the office
// scene of builder.cc, so a sitter's yaw equals the chair's.
#include <algorithm>
#include <cmath>

#include "energy/hoi_prior.h"
#include "synth/room.h"
#include "synth/world.h"

namespace holistic::synth_detail {

Vec3 rotate_z(const Vec3& v, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return Vec3(c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z());
}

double clipped_normal(Rng& rng, double limit) {
  return std::clamp(rng.normal(), -limit, limit);
}

RoomBuilder::RoomBuilder(const SynthOptions& options, std::uint64_t seed)
    : options_(options), cats_(CategoryTable::builtin()), rng_(seed) {}

void RoomBuilder::make_room() {
  // Intrinsics of SUN RGB-D's sensors: Kinect v2 (730x530), Kinect v1 / Xtion (640x480).
  struct Sensor {
    int w, h;
    double f;
  };
  static constexpr Sensor kSensors[] = {{730, 530, 529.5}, {640, 480, 518.9}, {640, 480, 570.3}};
  const Sensor& sensor = kSensors[rng_.index(3)];
  scene_.image = ImageInfo{"", sensor.w, sensor.h};
  const double cx = 0.5 * sensor.w + rng_.uniform(-6, 6), cy = 0.5 * sensor.h + rng_.uniform(-6, 6);
  scene_.camera.K << sensor.f, 0, cx, 0, sensor.f, cy, 0, 0, 1;
  double height, pitch, roll;
  if (options_.world == SynthWorld::kShifted) {
    const CameraDraw c = draw_shifted_camera(rng_);
    height = c.height_m, pitch = c.pitch_rad, roll = c.roll_rad;
  } else {
    height = rng_.uniform(1.0, 1.8);
    pitch = rng_.uniform(-30.0, 5.0) * M_PI / 180.0;
    roll = rng_.uniform(-5.0, 5.0) * M_PI / 180.0;
  }
  scene_.camera.cam_from_world = cam_from_world_from_pitch_roll(pitch, roll);
  scene_.has_rotation = true;
  floor_ = -height;

  // Room-size prior: SUN RGB-D rooms are mostly 3-7 m across and 2.4-3.2 m high. The
  // camera stands near the wall behind it, somewhere across the room's width; the room
  // may turn against the camera's heading.
  const double width = rng_.uniform(3.2, 6.5), depth = rng_.uniform(3.5, 7.5);
  const double ceiling = rng_.uniform(2.5, 3.2);
  const double yaw = rng_.uniform(-0.3, 0.3);
  const Vec3 camera_in_room(rng_.uniform(-0.3, 0.3) * width, -0.5 * depth + rng_.uniform(0.3, 1.2), 0);
  room_.yaw = yaw;
  room_.size = Vec3(width, depth, ceiling);
  room_.center = rotate_z(-camera_in_room, yaw);
  room_.center.z() = floor_ + 0.5 * ceiling;
  scene_.layout = room_;
}

Vec3 RoomBuilder::sample_size(const std::string& label) {
  if (options_.world == SynthWorld::kShifted) {
    // The generator's own table; a label it lacks falls back to the category table
    // (SynthWorld.ShiftedWorldHasItsOwnSizeForEveryCategoryItPlaces keeps that from happening).
    if (const ShiftedSize* row = shifted_size(label)) return draw_shifted_size(*row, rng_);
  }
  const Category& c = cats_[cats_.find(label)];
  Vec3 s;
  for (int k = 0; k < 3; ++k)
    s[k] = std::max(0.4 * c.size_mean_m[k], c.size_mean_m[k] + c.size_std_m[k] * clipped_normal(rng_));
  return s;
}

int RoomBuilder::add_object(const std::string& label, const YawBox& box, std::string parent) {
  SceneObject o;
  o.id = "o" + std::to_string(next_id_++);
  o.label = label;
  o.category = cats_.find(label);
  o.box3d = box;
  scene_.objects.push_back(o);
  if (!parent.empty()) scene_.support.push_back({o.id, parent});
  seat_taken.push_back(false);
  return static_cast<int>(scene_.objects.size()) - 1;
}

YawBox RoomBuilder::resting(Vec3 center, const Vec3& size, double yaw, double bottom_z) {
  YawBox b;
  b.size = size;
  b.yaw = yaw;
  center.z() = bottom_z + 0.5 * size.z();
  b.center = center;
  return b;
}

double RoomBuilder::visible_fraction(const YawBox& box) const {
  const Camera& cam = scene_.camera;
  Rect2 r{INFINITY, INFINITY, -INFINITY, -INFINITY};
  for (const Vec3& c : box.corners()) {
    const Vec3 x = cam.to_cam(c);
    if (x.z() < 0.5) return 0.0;
    const Vec2 uv = cam.project_cam(x);
    r.x1 = std::min(r.x1, uv.x());
    r.y1 = std::min(r.y1, uv.y());
    r.x2 = std::max(r.x2, uv.x());
    r.y2 = std::max(r.y2, uv.y());
  }
  const Rect2 frame{0, 0, static_cast<double>(scene_.image->width), static_cast<double>(scene_.image->height)};
  const Rect2 in{std::max(r.x1, frame.x1), std::max(r.y1, frame.y1), std::min(r.x2, frame.x2),
                 std::min(r.y2, frame.y2)};
  return r.area() > 0 ? in.area() / r.area() : 0.0;
}

bool RoomBuilder::inside_room(const YawBox& box, double margin) const {
  YawBox grown = box;
  grown.size += Vec3(2 * margin, 2 * margin, 0);
  YawBox room = room_;
  room.size.z() += 0.02;  // boxes resting on the floor touch it
  return volume_outside(grown, room) <= 1e-9;
}

bool RoomBuilder::collides(const YawBox& box, double margin, const std::vector<int>& ignore) const {
  YawBox grown = box;
  grown.size += Vec3(2 * margin, 2 * margin, 0);
  for (int i = 0; i < static_cast<int>(scene_.objects.size()); ++i) {
    if (std::find(ignore.begin(), ignore.end(), i) != ignore.end()) continue;
    if (intersection_volume(grown, *scene_.objects[i].box3d) > 1e-9) return true;
  }
  for (const SceneHuman& h : scene_.humans) {
    const HumanGeometry g = HumanGeometry::from_pose(*h.pose);
    for (const YawBox& p : g.parts)
      if (intersection_volume(grown, p) > 1e-9) return true;
  }
  return false;
}

bool RoomBuilder::sample_floor_point(Vec3* point, double margin) {
  const Camera& cam = scene_.camera;
  const double w = scene_.image->width, h = scene_.image->height;
  for (int t = 0; t < 40; ++t) {
    const Vec2 px(rng_.uniform(0.05, 0.95) * w, rng_.uniform(0.35, 1.0) * h);
    Vec3 hit;
    if (!intersect_ray_plane_z(Vec3::Zero(), cam.ray_in_world(px), floor_, &hit)) continue;
    if (hit.head<2>().norm() > 9.0) continue;
    YawBox probe = resting(hit, Vec3(0.1, 0.1, 0.1), 0, floor_);
    if (!inside_room(probe, margin)) continue;
    *point = hit;
    return true;
  }
  return false;
}

bool RoomBuilder::place_floor_piece(const std::string& label, int tries, int* index) {
  const Vec3 size = sample_size(label);
  for (int t = 0; t < tries; ++t) {
    Vec3 p;
    if (!sample_floor_point(&p, 0.1)) continue;
    // Mostly facing the camera (the local front, +y or +x for chairs, toward the origin).
    const double toward = std::atan2(-p.y(), -p.x());
    const bool chair_like = label == "chair" || label == "stool";
    const double yaw = toward - (chair_like ? 0.0 : M_PI / 2) + rng_.uniform(-1.2, 1.2);
    const YawBox b = resting(p, size, yaw, floor_);
    if (!inside_room(b) || collides(b, 0.05) || !in_view(b)) continue;
    *index = add_object(label, b, "floor");
    return true;
  }
  return false;
}

bool RoomBuilder::place_against_wall(const std::string& label, int* index) {
  const Vec3 size = sample_size(label);
  for (int t = 0; t < 30; ++t) {
    // The walls left, right and ahead of the camera (the one behind is never in view).
    const int wall = rng_.index(3);
    const double hx = 0.5 * room_.size.x(), hy = 0.5 * room_.size.y();
    Vec3 local;
    double yaw_local;
    const double gap = rng_.uniform(0.0, 0.03) + 0.5 * size.y();
    if (wall == 0) {
      local = Vec3(-hx + gap, rng_.uniform(-hy + 0.5, hy - 0.5), 0);
      yaw_local = -M_PI / 2;
    } else if (wall == 1) {
      local = Vec3(hx - gap, rng_.uniform(-hy + 0.5, hy - 0.5), 0);
      yaw_local = M_PI / 2;
    } else {
      local = Vec3(rng_.uniform(-hx + 0.5, hx - 0.5), hy - gap, 0);
      yaw_local = M_PI;
    }
    const Vec3 p = room_.center + rotate_z(local, room_.yaw);
    const YawBox b = resting(p, size, room_.yaw + yaw_local, floor_);
    if (!inside_room(b, 0.0) || collides(b, 0.05) || !in_view(b)) continue;
    *index = add_object(label, b, "floor");
    return true;
  }
  return false;
}

void RoomBuilder::place_on_top(int parent, int count) {
  // Children follow SUN RGB-D's support statistics: a category is put on this parent in
  // proportion to p(parent | child) from the category table, and never where that is
  // below kMinSupportP (the dataset hardly ever shows it, e.g. a dining table: its
  // objects are labelled as on a "table").
  constexpr double kMinSupportP = 0.03;
  static const char* kChildren[] = {"laptop", "monitor", "book", "cup", "phone", "keyboard", "paper", "notebook",
                                    "tablet", "bottle", "lamp", "tv", "box", "pillow"};
  const std::string plabel = scene_.objects[parent].label;  // a copy: adding reallocates
  std::vector<double> weight;
  double total = 0;
  for (const char* c : kChildren) {
    const double p = cats_.support_probability(cats_.find(c), plabel);
    weight.push_back(p >= kMinSupportP ? p : 0.0);
    total += weight.back();
  }
  if (total <= 0) return;
  for (int k = 0; k < count; ++k) {
    double u = rng_.uniform() * total;
    int pick = 0;
    while (pick + 1 < static_cast<int>(weight.size()) && u >= weight[pick]) u -= weight[pick++];
    const std::string label = kChildren[pick];
    const YawBox top = *scene_.objects[parent].box3d;
    Vec3 size = sample_size(label);
    for (int t = 0; t < 15; ++t) {
      const double yaw = top.yaw + M_PI / 2 * rng_.index(4) + 0.2 * clipped_normal(rng_);
      const double reach_x = 0.5 * top.size.x() - 0.5 * std::max(size.x(), size.y()) - 0.02;
      const double reach_y = 0.5 * top.size.y() - 0.5 * std::max(size.x(), size.y()) - 0.02;
      if (reach_x <= 0 || reach_y <= 0) break;
      const Vec3 local(rng_.uniform(-reach_x, reach_x), rng_.uniform(-reach_y, reach_y), 0);
      const YawBox b = resting(top.center + rotate_z(local, top.yaw), size, yaw, top.top_z());
      if (b.top_z() > room_.top_z() - 0.05 || collides(b, 0.02, {parent}) || !in_view(b)) continue;
      add_object(label, b, scene_.objects[parent].id);
      break;
    }
  }
}

void RoomBuilder::place_on_wall(const std::string& label) {
  const Vec3 size = sample_size(label);
  for (int t = 0; t < 20; ++t) {
    const int wall = rng_.index(3);
    const double hx = 0.5 * room_.size.x(), hy = 0.5 * room_.size.y(), d = 0.5 * size.y();
    Vec3 local = wall == 0   ? Vec3(-hx + d, rng_.uniform(-hy + 0.6, hy - 0.6), 0)
                 : wall == 1 ? Vec3(hx - d, rng_.uniform(-hy + 0.6, hy - 0.6), 0)
                             : Vec3(rng_.uniform(-hx + 0.6, hx - 0.6), hy - d, 0);
    const double yaw_local = wall == 0 ? -M_PI / 2 : wall == 1 ? M_PI / 2 : M_PI;
    const double bottom = floor_ + rng_.uniform(0.9, 1.5);
    const YawBox b = resting(room_.center + rotate_z(local, room_.yaw), size, room_.yaw + yaw_local, bottom);
    if (b.top_z() > room_.top_z() - 0.1 || collides(b, 0.02) || !in_view(b)) continue;
    add_object(label, b, "wall");
    return;
  }
}

bool RoomBuilder::place_chair_at(int table, double side_offset, bool front_side) {
  const YawBox t = *scene_.objects[table].box3d;
  // The sitter faces the table across its depth at a distance from its near edge drawn
  // from the sit_at prior (HoiPrior::Anchor::kTableEdge), the chair under them by the sit
  // prior; both then move back together until the chair clears the table top (the
  // physics part of the argmin).
  const HoiPriors& priors = HoiPriors::builtin();
  const double facing = t.yaw + (front_side ? -M_PI / 2 : M_PI / 2);
  const Vec3 f(std::cos(facing), std::sin(facing), 0);
  const Vec3 lateral = rotate_z(Vec3(1, 0, 0), t.yaw) * side_offset;
  const Vec3 size = sample_size("chair");
  const double yaw = facing + 0.1 * clipped_normal(rng_);
  const double d0 = options_.world == SynthWorld::kShifted
                        ? draw_shifted_table_gap_m(rng_)
                        : priors[kSitAt].mean_m.x() +
                              options_.hoi_spread * std::sqrt(priors[kSitAt].cov_m2(0, 0)) * clipped_normal(rng_);
  for (double d = d0; d < d0 + 0.6; d += 0.02) {
    const Vec3 pelvis = t.center + lateral - f * (0.5 * t.size.y() + d);
    // The sit prior's offset reaches the chair's front (HoiPrior::Anchor::kSeatFront),
    // its +x side, which faces the table.
    const Vec3 front = pelvis + f * priors[kSit].mean_m.x();
    const YawBox b = resting(front - 0.5 * size.x() * Vec3(std::cos(yaw), std::sin(yaw), 0), size, yaw, floor_);
    if (intersection_volume(b, t) > 1e-9) continue;
    if (!inside_room(b) || collides(b, 0.02, {table}) || !in_view(b)) return false;
    const int idx = add_object("chair", b, "floor");
    chair_table[idx] = table;
    return true;
  }
  return false;
}

bool RoomBuilder::place_workstation(const std::string& table_label, int chairs) {
  int table = -1;
  const bool against = table_label == "desk" && rng_.uniform() < 0.6;
  if (against ? !place_against_wall(table_label, &table) : !place_floor_piece(table_label, 30, &table))
    return false;
  const double half = 0.5 * scene_.objects[table].box3d->size.x();
  for (int k = 0; k < chairs; ++k) {
    const bool front = against || k % 2 == 0;
    const double offset = chairs <= 2 ? rng_.uniform(-0.15, 0.15) * half
                                      : (k / 2 == 0 ? -0.45 : 0.45) * half;
    place_chair_at(table, offset, front);
  }
  place_on_top(table, 1 + rng_.index(3));
  return true;
}

void RoomBuilder::furnish() {
  int idx = -1;
  auto maybe = [&](double p) { return rng_.uniform() < p; };
  switch (rng_.index(5)) {
    case 0:  // office
      place_workstation("desk", 1);
      if (maybe(0.5)) place_workstation("desk", 1);
      if (place_against_wall(maybe(0.5) ? "bookshelf" : "cabinet", &idx) && maybe(0.5)) place_on_top(idx, 1);
      if (maybe(0.5)) place_floor_piece("chair", 20, &idx);
      break;
    case 1: {  // living room
      if (place_against_wall("sofa", &idx) || place_floor_piece("sofa", 30, &idx)) {
        const YawBox s = *scene_.objects[idx].box3d;
        const Vec3 front = rotate_z(Vec3(0, 1, 0), s.yaw);
        const Vec3 size = sample_size("coffee_table");
        const YawBox t = resting(s.center + front * (0.5 * s.size.y() + 0.5 * size.y() + rng_.uniform(0.35, 0.6)),
                                 size, s.yaw, floor_);
        if (inside_room(t) && !collides(t, 0.05) && in_view(t)) place_on_top(add_object("coffee_table", t, "floor"), 2);
      }
      if (place_against_wall(maybe(0.5) ? "cabinet" : "dresser", &idx)) place_on_top(idx, 1);
      if (maybe(0.6)) place_floor_piece(maybe(0.5) ? "chair" : "stool", 20, &idx);
      if (maybe(0.4)) place_floor_piece("night_stand", 20, &idx);
      break;
    }
    case 2:  // bedroom
      if (place_against_wall("bed", &idx)) place_on_top(idx, 1);
      if (place_against_wall("night_stand", &idx)) place_on_top(idx, 1);
      if (place_against_wall("dresser", &idx) && maybe(0.5)) place_on_top(idx, 1);
      if (maybe(0.5)) place_floor_piece("chair", 20, &idx);
      break;
    case 3:  // dining room
      place_workstation("dining_table", 2 + rng_.index(3));
      if (place_against_wall(maybe(0.5) ? "cabinet" : "counter", &idx)) place_on_top(idx, 1);
      if (maybe(0.3)) place_floor_piece("stool", 20, &idx);
      break;
    default:  // study room
      place_workstation("table", 1 + rng_.index(2));
      if (place_against_wall(maybe(0.5) ? "bookshelf" : "shelf", &idx) && maybe(0.4)) place_on_top(idx, 1);
      if (maybe(0.5)) place_floor_piece(maybe(0.5) ? "bench" : "chair", 20, &idx);
      break;
  }
  if (maybe(0.5)) place_on_wall(maybe(0.6) ? "picture" : "window");
}

}  // namespace holistic::synth_detail
