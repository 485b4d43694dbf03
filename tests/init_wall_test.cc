// Wall-hung categories from 2D alone (init, then run): a picture, a mirror and a
// whiteboard seen on the office's back wall end with the wall as their parent, thin,
// square to the room and flat against the wall.
#include <gtest/gtest.h>

#include <cmath>

#include "init/scene_init.h"
#include "scene/categories.h"
#include "synth/builder.h"

namespace holistic {
namespace {

// The office with `label` hung on its back wall (the layout's +y side in the room's
// frame), `height_m` above the floor to its centre.
Scene office_with(const std::string& label, const Vec3& size_m, double height_m, double across_m) {
  Scene s = make_office_scene();
  const YawBox& room = *s.layout;
  const Vec2 x(std::cos(room.yaw), std::sin(room.yaw)), n(-std::sin(room.yaw), std::cos(room.yaw));
  const Vec2 at = room.center.head<2>() + n * (0.5 * room.size.y() - 0.5 * size_m.y()) + x * across_m;
  SceneObject o;
  o.id = "wall1";
  o.label = label;
  o.category = CategoryTable::builtin().find(label);
  o.box3d = YawBox{Vec3(at.x(), at.y(), room.bottom_z() + height_m), size_m, room.yaw};
  s.objects.push_back(o);
  s.support.push_back({"wall1", "wall"});
  project_observations(&s);
  return s;
}

// Distance (m) from the box's far side to the nearest wall of `room`.
double gap_to_wall(const YawBox& box, const YawBox& room) {
  const ConvexPolygon fp = box.footprint();
  double best = INFINITY;
  for (int axis = 0; axis < 2; ++axis)
    for (double sign : {-1.0, 1.0}) {
      const double a = room.yaw + (axis == 0 ? 0.0 : M_PI / 2);
      const Vec2 n = Vec2(std::cos(a), std::sin(a)) * sign;
      const double wall = n.dot(room.center.head<2>()) + 0.5 * room.size[axis];
      double reach = -INFINITY;
      for (int k = 0; k < fp.n; ++k) reach = std::max(reach, n.dot(fp.v[k]));
      best = std::min(best, std::abs(wall - reach));
    }
  return best;
}

TEST(WallHung, PictureMirrorAndWhiteboardHangFlatOnTheWall) {
  struct Case {
    const char* label;
    Vec3 size;
    double height, across;
  };
  for (const Case& c : {Case{"picture", Vec3(0.6, 0.04, 0.5), 1.6, -0.4}, Case{"mirror", Vec3(0.6, 0.05, 0.9), 1.4, 0.3},
                        Case{"whiteboard", Vec3(1.5, 0.05, 1.0), 1.5, 0.0}}) {
    const Scene truth = office_with(c.label, c.size, c.height, c.across);
    const int k = truth.find_object("wall1");
    ASSERT_TRUE(truth.objects[k].bbox2d) << c.label << ": not in view";
    const RunResult r = init_and_infer(observations_only(truth), SceneInitOptions{}, InferOptions{});
    for (const Scene* s : {&r.initial, &r.scene}) {
      const int i = s->find_object("wall1");
      ASSERT_GE(i, 0);
      std::string parent;
      for (const SupportRelation& rel : s->support)
        if (rel.child == "wall1") parent = rel.parent;
      EXPECT_EQ(parent, "wall") << c.label << (s == &r.scene ? " after run" : " after init");
      const YawBox& b = *s->objects[i].box3d;
      EXPECT_LT(b.size.y(), 0.15) << c.label;  // thin: the category's depth
      // Square to the room: its face along one of the room's axes.
      EXPECT_LT(std::abs(std::sin(2.0 * (b.yaw - s->layout->yaw))), std::sin(2.0 * 5.0 * M_PI / 180.0))
          << c.label << (s == &r.scene ? " after run" : " after init") << ": yaw " << b.yaw << ", room " << s->layout->yaw;
      EXPECT_LT(gap_to_wall(b, *s->layout), 0.05) << c.label << (s == &r.scene ? " after run" : " after init");
    }
  }
}

}  // namespace
}  // namespace holistic
