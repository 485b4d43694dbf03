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

// The office's furniture stands turned to its room (its chairs and desk at 0.35 rad), so
// init's room, which their yaws vote for, is turned too (the whiteboard's case: 0.24
// rad), and a panel laid flat on that wall no longer fits its image; the chain then turns
// it back toward its image, and the contact step lays it flat only within the image cap.
// Which of the two ends depends on the chain: over 20 seeds the whiteboard ended more than
// 5 degrees off its wall in 1 with the Gaussian size prior and in 2 with the Student-t
// (2026-12-25). So run is held to flat in 4 of 5 seeds, init (deterministic) in all.
TEST(WallHung, PictureMirrorAndWhiteboardHangFlatOnTheWall) {
  struct Case {
    const char* label;
    Vec3 size;
    double height, across;
  };
  constexpr int kSeeds = 5;
  for (const Case& c : {Case{"picture", Vec3(0.6, 0.04, 0.5), 1.6, -0.4}, Case{"mirror", Vec3(0.6, 0.05, 0.9), 1.4, 0.3},
                        Case{"whiteboard", Vec3(1.5, 0.05, 1.0), 1.5, 0.0}}) {
    const Scene truth = office_with(c.label, c.size, c.height, c.across);
    const int k = truth.find_object("wall1");
    ASSERT_TRUE(truth.objects[k].bbox2d) << c.label << ": not in view";
    int flat_after_run = 0;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      InferOptions options;
      options.seed = seed;
      const RunResult r = init_and_infer(observations_only(truth), SceneInitOptions{}, options);
      for (const Scene* s : {&r.initial, &r.scene}) {
        const std::string when = std::string(c.label) + (s == &r.scene ? " after run" : " after init") +
                                 ", seed " + std::to_string(seed);
        const int i = s->find_object("wall1");
        ASSERT_GE(i, 0);
        std::string parent;
        for (const SupportRelation& rel : s->support)
          if (rel.child == "wall1") parent = rel.parent;
        EXPECT_EQ(parent, "wall") << when;
        const YawBox& b = *s->objects[i].box3d;
        EXPECT_LT(b.size.y(), 0.15) << when;  // thin: the category's depth
        EXPECT_LT(gap_to_wall(b, *s->layout), 0.05) << when;
        // Square to the room: its face along one of the room's axes.
        const bool flat = std::abs(std::sin(2.0 * (b.yaw - s->layout->yaw))) < std::sin(2.0 * 5.0 * M_PI / 180.0);
        if (s == &r.scene)
          flat_after_run += flat;
        else
          EXPECT_TRUE(flat) << when << ": yaw " << b.yaw << ", room " << s->layout->yaw;
      }
    }
    EXPECT_GE(flat_after_run, kSeeds - 1) << c.label;
  }
}

}  // namespace
}  // namespace holistic
