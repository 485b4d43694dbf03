// Internals of the scene generator (generator.h): the room under construction with its
// placement tests, shared by the furniture (room.cc), the people (people.cc) and the
// detector model (detector.cc). Not a public header.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "energy/human_volume.h"
#include "inference/rng.h"
#include "scene/categories.h"
#include "scene/scene.h"
#include "synth/generator.h"

namespace holistic::synth_detail {

Vec3 rotate_z(const Vec3& v, double yaw);
// A draw from N(0, 1) clipped to [-limit, limit], so sizes and offsets stay plausible.
double clipped_normal(Rng& rng, double limit = 2.0);

class RoomBuilder {
 public:
  RoomBuilder(const SynthOptions& options, std::uint64_t seed);

  // Camera, intrinsics and the room box (the room-size prior).
  void make_room();
  // Furniture groups for a room type drawn at random, with small objects on tops and
  // pictures on walls.
  void furnish();
  // People with action sets, placed against their interaction objects (people.cc).
  void add_people();

  Scene& scene() { return scene_; }
  Rng& rng() { return rng_; }
  const CategoryTable& categories() const { return cats_; }
  double floor_z() const { return floor_; }

  // --- placement helpers (room.cc) ---
  // A size drawn from the category's prior (clipped to 2 std and 40 % of the mean), or in
  // the shifted world from the generator's own table (world.h).
  Vec3 sample_size(const std::string& label);
  // Adds an object and its support relation; returns its index in scene().objects.
  int add_object(const std::string& label, const YawBox& box, std::string parent);
  // The box with its bottom at z.
  static YawBox resting(Vec3 center_xy, const Vec3& size, double yaw, double bottom_z);
  // The fraction of the box's projection inside the image, 0 when any corner is behind
  // or nearer than 0.5 m to the camera.
  double visible_fraction(const YawBox& box) const;
  bool in_view(const YawBox& box) const { return visible_fraction(box) >= options_.min_visible; }
  // Inside the room with a margin (metres) from the walls.
  bool inside_room(const YawBox& box, double margin = 0.02) const;
  // Overlaps (grown by `margin`) any object other than those in `ignore`, or a person.
  bool collides(const YawBox& box, double margin, const std::vector<int>& ignore = {}) const;
  // A floor point seen through a random pixel of the lower image, inside the room.
  bool sample_floor_point(Vec3* point, double margin);
  double room_yaw() const { return room_.yaw; }
  const YawBox& room() const { return room_; }
  // Per object: a person sits on it already.
  std::vector<bool> seat_taken;
  // Chairs placed at a table (chair index -> table index).
  std::map<int, int> chair_table;

 private:
  // Furniture (room.cc).
  bool place_floor_piece(const std::string& label, int tries, int* index);
  bool place_against_wall(const std::string& label, int* index);
  void place_on_top(int parent, int count);
  void place_on_wall(const std::string& label);
  bool place_workstation(const std::string& table_label, int chairs);
  bool place_chair_at(int table, double side_offset, bool front_side);
  // People (people.cc).
  bool add_person(int k);

  const SynthOptions& options_;
  const CategoryTable& cats_;
  Rng rng_;
  Scene scene_;
  YawBox room_;
  double floor_ = -1.4;
  int next_id_ = 1;
  std::vector<bool> removed_;  // per object: cleared away for a laptop, dropped at the end
};

// Observations (obs.json) and the rough 3D state (init.json) from the truth (detector.cc).
void make_observations(const Scene& truth, const SynthOptions& options, std::uint64_t seed,
                       Scene* observations, Scene* initial);

}  // namespace holistic::synth_detail
