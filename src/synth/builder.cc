#include "synth/builder.h"

#include <algorithm>
#include <cmath>

#include "energy/hoi_prior.h"
#include "energy/human_volume.h"
#include "inference/rng.h"
#include "scene/categories.h"
#include "init/pose_library.h"

namespace holistic {
namespace {

Vec3 rotate_z(const Vec3& v, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return Vec3(c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z());
}

SceneObject make_object(const std::string& id, const std::string& label, const Vec3& center,
                        double yaw, const Vec3* size = nullptr) {
  const CategoryTable& cats = CategoryTable::builtin();
  SceneObject o;
  o.id = id;
  o.label = label;
  o.category = cats.find(label);
  YawBox b;
  b.size = size ? *size : cats[o.category].size_mean_m;
  b.center = center;
  b.yaw = yaw;
  o.box3d = b;
  return o;
}

// A stander's pelvis above the floor at the model's stature.
double standing_pelvis_m() { return HoiPriors::builtin().stature_ratio * kStandingPelvisHeightM; }

// Places a box so that its bottom rests at z.
void rest_on(SceneObject* o, double z) { o->box3d->center.z() = z + 0.5 * o->box3d->size.z(); }

SceneHuman make_human(const std::string& id, bool sitting, Action hands, const Vec3& pelvis, double yaw,
                      std::map<std::string, double> actions) {
  SceneHuman h;
  h.id = id;
  HumanPose p;
  p.joint_local = pose_template(sitting, hands);
  p.scale = HoiPriors::builtin().stature_ratio;  // the model's own people
  p.pelvis_in_world = pelvis;
  p.yaw = yaw;
  h.pose = p;
  h.actions = std::move(actions);
  return h;
}

Camera make_camera(double focal, int w, int h, double pitch) {
  Camera c;
  c.K << focal, 0, 0.5 * w, 0, focal, 0.5 * h, 0, 0, 1;
  c.cam_from_world = cam_from_world_from_pitch_roll(pitch, 0.0);
  return c;
}

// The pelvis of a person sitting on `seat` facing along the seat's +x, from the sit prior
// (its offset reaches the seat's front, HoiPrior::seat_front).
Vec3 pelvis_on(const YawBox& seat, const std::string& label) {
  const HoiPrior& sit = HoiPriors::builtin()[kSit];
  const CategoryTable& cats = CategoryTable::builtin();
  Vec3 pelvis = HoiPrior::seat_front(seat, seat.center, seat.yaw) - rotate_z(sit.mean_m, seat.yaw);
  pelvis.z() = seat.bottom_z() + cats[cats.find(label)].seat_height_fraction * seat.size.z() +
               kSeatDropM;
  return pelvis;
}

}  // namespace

Scene make_office_scene(const OfficeSceneOptions& opt) {
  Scene s;
  s.image = ImageInfo{"", opt.image_width, opt.image_height};
  s.camera = make_camera(opt.focal_px, opt.image_width, opt.image_height, opt.pitch_rad);
  s.has_rotation = true;
  const double floor = -opt.camera_height_m;
  const HoiPriors& priors = HoiPriors::builtin();

  const double yaw = 0.35;  // the sitter faces mostly along +x: a side view
  SceneObject chair = make_object("chair1", "chair", Vec3(-0.55, 2.9, 0), yaw);
  rest_on(&chair, floor);
  SceneHuman sitter = make_human("h1", true, kUseLaptop, pelvis_on(*chair.box3d, chair.label), yaw,
                                 {{"sit", 0.95}, {"sit_at", 0.8}, {"use_laptop", 0.9}});
  const Joints3 j = sitter.pose->joints_in_world();
  // The sit_at prior's offset reaches the desk top's near edge (HoiPrior::table_edge).
  SceneObject desk = make_object("desk1", "desk",
                                 sitter.pose->pelvis_in_world + rotate_z(priors[kSitAt].mean_m, yaw),
                                 yaw + M_PI / 2);
  desk.box3d->center += 0.5 * desk.box3d->size.y() * Vec3(std::cos(yaw), std::sin(yaw), 0);
  rest_on(&desk, floor);
  const Vec3 wrists = 0.5 * (j[kLeftWrist] + j[kRightWrist]);
  SceneObject laptop = make_object("laptop1", "laptop", wrists + rotate_z(priors[kUseLaptop].mean_m, yaw),
                                   yaw + M_PI / 2);
  rest_on(&laptop, desk.box3d->top_z());
  s.objects = {desk, chair, laptop};
  s.humans = {sitter};
  s.support = {{"desk1", "floor"}, {"chair1", "floor"}, {"laptop1", "desk1"}, {"h1", "chair1"}};
  s.hoi = {{"h1", "sit", "chair1"}, {"h1", "sit_at", "desk1"}, {"h1", "use_laptop", "laptop1"}};
  if (opt.with_second_chair) {
    SceneObject chair2 = make_object("chair2", "chair", Vec3(-0.9, 4.3, 0), yaw - 0.4);
    rest_on(&chair2, floor);
    s.objects.push_back(chair2);
    s.support.push_back({"chair2", "floor"});
  }
  if (opt.with_standing_person) {
    SceneHuman stander = make_human("h2", false, kCall,
                                    Vec3(1.3, 3.8, floor + standing_pelvis_m()), -M_PI / 2 - 0.3,
                                    {{"stand", 0.9}, {"call", 0.85}});
    const Joints3 js = stander.pose->joints_in_world();
    const Vec3 head = 0.5 * (js[kNeck] + js[kHeadTop]);
    SceneObject phone = make_object("phone1", "phone", head + rotate_z(priors[kCall].mean_m, stander.pose->yaw),
                                    stander.pose->yaw);
    s.objects.push_back(phone);
    s.humans.push_back(stander);
    s.support.push_back({"h2", "floor"});
    s.hoi.push_back({"h2", "call", "phone1"});
  }
  YawBox room;
  room.center = Vec3(0.0, 2.6, floor + 1.4);
  room.size = Vec3(5.0, 6.0, 2.8);
  s.layout = room;
  project_observations(&s);
  return s;
}

Scene make_random_scene(int num_objects, int num_humans, std::uint64_t seed) {
  Rng rng(seed);
  const CategoryTable& cats = CategoryTable::builtin();
  Scene s;
  const int w = 640, h = 480;
  s.image = ImageInfo{"", w, h};
  s.camera = make_camera(520.0, w, h, -0.35);
  s.has_rotation = true;
  const double floor = -1.4, cell = 1.6;
  const int side = std::max(3, static_cast<int>(std::ceil(std::sqrt(1.3 * (0.8 * num_objects + num_humans)))));
  const double x0 = -0.5 * side * cell, y0 = 0.8;
  std::vector<int> cells(side * side);
  for (int k = 0; k < side * side; ++k) cells[k] = k;
  for (int k = side * side - 1; k > 0; --k) std::swap(cells[k], cells[rng.index(k + 1)]);
  auto cell_center = [&](int k) { return Vec3(x0 + (k % side + 0.5) * cell, y0 + (k / side + 0.5) * cell, 0); };

  static const char* furniture[] = {"chair", "table", "desk", "cabinet", "bookshelf", "night_stand", "chair", "dresser"};
  static const char* small[] = {"book", "laptop", "cup", "phone", "bottle"};
  int next_cell = 0, id = 1;
  std::vector<int> free_chairs;
  while (static_cast<int>(s.objects.size()) < num_objects && next_cell < static_cast<int>(cells.size())) {
    const std::string label = furniture[rng.index(8)];
    const double yaw = M_PI / 2 * rng.index(4) + 0.1 * rng.normal();
    SceneObject f = make_object("o" + std::to_string(id++), label, cell_center(cells[next_cell++]), yaw);
    rest_on(&f, floor);
    s.support.push_back({f.id, "floor"});
    s.objects.push_back(f);
    if (label == "chair") free_chairs.push_back(static_cast<int>(s.objects.size()) - 1);
    const bool top = label == "table" || label == "desk" || label == "cabinet" || label == "night_stand" || label == "dresser";
    if (top && static_cast<int>(s.objects.size()) < num_objects && rng.uniform() < 0.7) {
      const YawBox parent = *s.objects.back().box3d;
      const std::string sl = small[rng.index(5)];
      const double ox = rng.uniform(-0.2, 0.2) * parent.size.x();
      const double oy = rng.uniform(-0.2, 0.2) * parent.size.y();
      const Vec3 offset = rotate_z(Vec3(ox, oy, 0), parent.yaw);
      SceneObject o = make_object("o" + std::to_string(id++), sl, parent.center + offset, parent.yaw + 0.3 * rng.normal());
      rest_on(&o, parent.top_z());
      s.support.push_back({o.id, s.objects.back().id});
      s.objects.push_back(o);
    }
  }
  for (int k = 0; k < num_humans; ++k) {
    const std::string hid = "h" + std::to_string(k + 1);
    if (k % 2 == 0 && !free_chairs.empty()) {
      const int c = free_chairs.back();
      free_chairs.pop_back();
      const YawBox& seat = *s.objects[c].box3d;
      s.humans.push_back(make_human(hid, true, kRead, pelvis_on(seat, s.objects[c].label), seat.yaw, {{"sit", 0.9}}));
      s.support.push_back({hid, s.objects[c].id});
      s.hoi.push_back({hid, "sit", s.objects[c].id});
    } else {
      const Vec3 c = next_cell < static_cast<int>(cells.size()) ? cell_center(cells[next_cell++])
                                                               : Vec3(rng.uniform(-1, 1), 1.0, 0);
      s.humans.push_back(make_human(hid, false, kStand, Vec3(c.x(), c.y(), floor + standing_pelvis_m()),
                                    rng.uniform(-M_PI, M_PI), {{"stand", 0.9}}));
      s.support.push_back({hid, "floor"});
    }
  }
  (void)cats;
  YawBox room;
  room.center = Vec3(0.0, 0.5 * (y0 + side * cell) - 0.2, floor + 1.5);
  room.size = Vec3(side * cell + 0.4, y0 + side * cell + 0.8, 3.0);
  s.layout = room;
  project_observations(&s);
  return s;
}

void project_observations(Scene* s) {
  const int w = s->image ? s->image->width : 640, h = s->image ? s->image->height : 480;
  if (!s->image) s->image = ImageInfo{"", w, h};
  const Rect2 frame{0, 0, static_cast<double>(w), static_cast<double>(h)};
  for (SceneObject& o : s->objects) {
    o.bbox2d.reset();
    if (!o.box3d) continue;
    ConvexPolygon hull;
    projected_hull(*o.box3d, s->camera, &hull);
    if (hull.empty()) continue;
    Rect2 r = bounding_rect(hull);
    r = {std::max(r.x1, frame.x1), std::max(r.y1, frame.y1), std::min(r.x2, frame.x2), std::min(r.y2, frame.y2)};
    if (r.width() > 1.0 && r.height() > 1.0) o.bbox2d = r;
  }
  for (SceneHuman& hu : s->humans) {
    if (!hu.pose) continue;
    const Joints3 joints = hu.pose->joints_in_world();
    hu.keypoint_layout = KeypointLayout::kH36m17;
    hu.keypoints_raw.assign(kNumJoints, Vec3::Zero());
    for (int j = 0; j < kNumJoints; ++j) {
      Vec2 uv;
      if (s->camera.project(joints[j], &uv) && uv.x() >= 0 && uv.y() >= 0 && uv.x() < w && uv.y() < h)
        hu.keypoints_raw[j] = Vec3(uv.x(), uv.y(), 1.0);
    }
    hu.keypoints = map_keypoints(KeypointLayout::kH36m17, hu.keypoints_raw);
  }
}

Scene observations_only(const Scene& truth) {
  Scene s = truth;
  std::erase_if(s.objects, [](const SceneObject& o) { return !o.bbox2d; });
  for (SceneObject& o : s.objects) o.box3d.reset();
  for (SceneHuman& h : s.humans) h.pose.reset();
  s.layout.reset();
  s.support.clear();
  s.hoi.clear();
  s.has_rotation = false;
  s.camera.cam_from_world = level_cam_from_world();
  return s;
}

Scene perturb_scene(const Scene& truth, const PerturbOptions& o) {
  Rng rng(o.seed);
  Scene s = truth;
  auto along = [](const Vec3& p) { return p.norm() > 1e-9 ? Vec3(p.normalized()) : Vec3(0, 1, 0); };
  // Returns a Vec3, not the Eigen expression: that would refer to the temporary vector
  // after it is gone (found by AddressSanitizer, stack-use-after-scope).
  auto jitter = [&](double sd) -> Vec3 { return normal_vector<Vec3>(rng) * sd; };
  for (SceneObject& obj : s.objects) {
    if (!obj.box3d) continue;
    YawBox& b = *obj.box3d;
    b.center += jitter(o.object_translate_m) + along(b.center) * (o.object_depth_m * rng.normal());
    b.yaw += o.object_yaw_rad * rng.normal();
    b.size *= std::exp(o.object_scale_log * rng.normal());
  }
  for (SceneHuman& hu : s.humans) {
    if (!hu.pose) continue;
    HumanPose& p = *hu.pose;
    p.pelvis_in_world += jitter(o.human_translate_m) + along(p.pelvis_in_world) * (o.human_depth_m * rng.normal());
    p.yaw += o.human_yaw_rad * rng.normal();
    p.scale *= std::exp(o.human_scale_log * rng.normal());
  }
  if (s.layout) {
    const double dh = o.camera_height_m * rng.normal();
    s.layout->size.z() += dh;
    s.layout->center.z() -= 0.5 * dh;
  }
  double pitch, roll;
  pitch_roll_from_cam_from_world(s.camera.cam_from_world, &pitch, &roll);
  s.camera.cam_from_world = cam_from_world_from_pitch_roll(pitch + o.camera_angle_rad * rng.normal(),
                                                           roll + o.camera_angle_rad * rng.normal());
  if (!o.keep_relations) {
    s.support.clear();
    s.hoi.clear();
  }
  s.energy_terms.clear();
  s.energy_total.reset();
  return s;
}

}  // namespace holistic
