// People of a synthetic scene: an action set per person, a pose from the pose library
// with variation (in the shifted world one from joint angles, posture.cc), and a
// placement <t*, r*, s*> = argmin E_phy + E_hoi relative to the interaction objects (the
// paper's Synthetic SUN RGB-D recipe), adding the interaction object when the room has
// none (a laptop on the desk, a phone in the hand).
//
// People do not all sit exactly at the prior's mean: each placement targets an offset
// drawn from the HOI prior with its std scaled by options.hoi_spread, then a small grid
// search trades that target against collisions.
#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "energy/hoi_prior.h"
#include "init/pose_library.h"
#include "synth/room.h"
#include "synth/world.h"

namespace holistic::synth_detail {
namespace {

constexpr Action kNoHands = kStand;  // pose_template's arms-hanging choice

struct Activity {
  Body body = Body::kStand;
  Action hands = kNoHands;
};

Action pick(Rng& rng, std::initializer_list<std::pair<Action, double>> choices) {
  double u = rng.uniform();
  for (const auto& [a, p] : choices) {
    if (u < p) return a;
    u -= p;
  }
  return kNoHands;
}

Activity draw_activity(Rng& rng) {
  const double u = rng.uniform();
  Activity a;
  if (u < 0.3) {
    a.body = Body::kSitAt;
    a.hands = pick(rng, {{kUseLaptop, 0.4}, {kRead, 0.2}, {kHold, 0.1}, {kCall, 0.05}});
  } else if (u < 0.5) {
    a.body = Body::kSit;
    a.hands = pick(rng, {{kRead, 0.25}, {kCall, 0.15}, {kHold, 0.2}});
  } else if (u < 0.75) {
    a.body = Body::kStand;
    a.hands = pick(rng, {{kCall, 0.25}, {kRead, 0.15}, {kHold, 0.2}});
  } else if (u < 0.9) {
    a.body = Body::kWalk;
    a.hands = pick(rng, {{kCall, 0.2}, {kHold, 0.2}});
  } else {
    a.body = Body::kBend;
  }
  return a;
}

// A leg from the hip at thigh angle a and shin angle b from the vertical (forward +).
void set_leg(Joints3& j, int hip, int knee, int ankle, double a, double b) {
  j[knee] = j[hip] + Vec3(0.43 * std::sin(a), 0, -0.43 * std::cos(a));
  j[ankle] = j[knee] + Vec3(0.44 * std::sin(b), 0, -0.44 * std::cos(b));
}

Joints3 local_pose(const Activity& act, Rng& rng) {
  const bool sitting = act.body == Body::kSit || act.body == Body::kSitAt;
  Joints3 j = pose_variation(sitting, act.hands, 0.012, rng);
  if (act.body == Body::kWalk) {
    const double stride = rng.uniform(0.6, 1.0);
    const bool right_first = rng.uniform() < 0.5;
    const double fa = 0.32 * stride, fb = 0.12 * stride, ba = -0.25 * stride, bb = -0.5 * stride;
    set_leg(j, kRightHip, kRightKnee, kRightAnkle, right_first ? fa : ba, right_first ? fb : bb);
    set_leg(j, kLeftHip, kLeftKnee, kLeftAnkle, right_first ? ba : fa, right_first ? bb : fb);
    if (act.hands == kNoHands) {  // arms swing against the legs
      const double s = right_first ? 1.0 : -1.0;
      j[kLeftWrist].x() += 0.15 * s * stride;
      j[kRightWrist].x() -= 0.15 * s * stride;
      j[kLeftElbow].x() += 0.07 * s * stride;
      j[kRightElbow].x() -= 0.07 * s * stride;
    }
  } else if (act.body == Body::kBend) {
    const double t = rng.uniform(0.6, 1.1), c = std::cos(t), s = std::sin(t);
    for (int k : {kSpine, kThorax, kNeck, kHeadTop, kLeftShoulder, kRightShoulder}) {
      const Vec3 p = j[k];
      j[k] = Vec3(p.x() * c + p.z() * s, p.y(), -p.x() * s + p.z() * c);
    }
    // Arms hang from the shoulders toward the floor.
    for (auto [sh, el, wr] : {std::array<int, 3>{kLeftShoulder, kLeftElbow, kLeftWrist},
                              std::array<int, 3>{kRightShoulder, kRightElbow, kRightWrist}}) {
      j[el] = j[sh] + Vec3(0.04, 0, -0.28);
      j[wr] = j[el] + Vec3(0.06, 0, -0.26);
    }
    // Hips go back as the chest goes forward; knees bend a little.
    set_leg(j, kRightHip, kRightKnee, kRightAnkle, 0.25, -0.05);
    set_leg(j, kLeftHip, kLeftKnee, kLeftAnkle, 0.25, -0.05);
  }
  j[kPelvis] = Vec3::Zero();
  return j;
}

// Height of the surface one sits on, above the seat's bottom: the category table's seat
// fraction (a chair's or sofa's box includes its backrest; a stool or bench is sat on at
// its top).
double seat_height(const SceneObject& seat) {
  const CategoryTable& cats = CategoryTable::builtin();
  return cats[seat.category >= 0 ? seat.category : cats.find(seat.label)].seat_height_fraction * seat.box3d->size.z();
}

Vec3 person_offset(const HumanPose& p, int key_a, int key_b, const Vec3& target_world) {
  const Joints3 j = p.joints_in_world();
  const Vec3 key = key_b < 0 ? j[key_a] : 0.5 * (j[key_a] + j[key_b]);
  return rotate_z(target_world - key, -p.yaw);
}

// An offset drawn from the prior N(mean, (spread * std)^2) in the person frame.
Vec3 draw_offset(const HoiPrior& prior, double spread, Rng& rng) {
  const Mat3 L = prior.cov_m2.llt().matrixL();
  const double x = clipped_normal(rng), y = clipped_normal(rng), z = clipped_normal(rng);
  return prior.mean_m + spread * (L * Vec3(x, y, z));
}

// Key joints of the hand actions: `hold` takes the right wrist, the hand the pose
// library's hold template reaches forward with (the prior scores the nearest wrist).
std::pair<int, int> hand_keys(Action a) {
  if (a == kCall) return {kNeck, kHeadTop};
  if (a == kHold) return {kRightWrist, -1};
  return {kLeftWrist, kRightWrist};
}

const char* hand_object(Action a, Rng& rng) {
  if (a == kCall) return "phone";
  if (a == kUseLaptop) return "laptop";
  if (a == kRead) {
    static const char* kRead_[] = {"book", "book", "tablet", "phone", "notebook", "paper"};
    return kRead_[rng.index(6)];
  }
  static const char* kHold_[] = {"cup", "cup", "bottle", "bottle", "book", "phone", "bag"};
  return kHold_[rng.index(7)];
}

// `box` moved by the least horizontal shift that puts its footprint on `top`'s.
YawBox shifted_onto(YawBox box, const YawBox& top) {
  Vec3 d = rotate_z(box.center - top.center, -top.yaw);
  const double c = std::abs(std::cos(box.yaw - top.yaw)), s = std::abs(std::sin(box.yaw - top.yaw));
  const double hx = 0.5 * (c * box.size.x() + s * box.size.y()), hy = 0.5 * (s * box.size.x() + c * box.size.y());
  const double lx = std::max(0.0, 0.5 * top.size.x() - hx - 0.01), ly = std::max(0.0, 0.5 * top.size.y() - hy - 0.01);
  d.x() = std::clamp(d.x(), -lx, lx);
  d.y() = std::clamp(d.y(), -ly, ly);
  const double z = box.center.z();
  box.center = top.center + rotate_z(d, top.yaw);
  box.center.z() = z;
  return box;
}

}  // namespace

void RoomBuilder::add_people() {
  const int n = options_.min_humans + rng_.index(options_.max_humans - options_.min_humans + 1);
  for (int k = 0; k < n; ++k) {
    if (!add_person(k)) {
      // No room for that activity: try a standing person once more.
      add_person(-1 - k);
    }
  }
  // Drop objects a new laptop replaced, with their relations.
  removed_.resize(scene_.objects.size(), false);
  std::vector<SceneObject> kept;
  for (int i = 0; i < static_cast<int>(scene_.objects.size()); ++i)
    if (!removed_[i]) kept.push_back(scene_.objects[i]);
  std::erase_if(scene_.support, [&](const SupportRelation& r) {
    const int i = scene_.find_object(r.child);
    return i >= 0 && removed_[i];
  });
  scene_.objects = std::move(kept);
}

bool RoomBuilder::add_person(int k) {
  const HoiPriors& priors = HoiPriors::builtin();
  const bool retry = k < 0;
  const int number = retry ? -1 - k : k;
  Activity act = draw_activity(rng_);
  if (retry) act = {Body::kStand, kNoHands};
  removed_.resize(scene_.objects.size(), false);

  // The seat (and table) of a sitting person.
  int seat = -1, table = -1;
  if (act.body == Body::kSitAt || act.body == Body::kSit) {
    std::vector<int> free;
    for (int i = 0; i < static_cast<int>(scene_.objects.size()); ++i) {
      const std::string& l = scene_.objects[i].label;
      const bool at_table = chair_table.count(i) > 0;
      if (seat_taken[i] || removed_[i]) continue;
      if (act.body == Body::kSitAt ? at_table
                                   : (!at_table && (l == "chair" || l == "stool" || l == "sofa" || l == "bench")))
        free.push_back(i);
    }
    if (free.empty() && act.body == Body::kSit) {  // the room lacks a seat: add one
      int idx;
      if (place_floor_piece(rng_.uniform() < 0.7 ? "chair" : "stool", 20, &idx)) free.push_back(idx);
      removed_.resize(scene_.objects.size(), false);
    }
    if (free.empty()) return false;
    seat = free[rng_.index(static_cast<int>(free.size()))];
    if (act.body == Body::kSitAt) table = chair_table.at(seat);
  }
  // A laptop only where SUN RGB-D puts laptops (not on a dining table, see place_on_top).
  if (act.hands == kUseLaptop &&
      (table < 0 || cats_.support_probability(cats_.find("laptop"), scene_.objects[table].label) < 0.03))
    act.hands = table < 0 ? kNoHands : kRead;

  HumanPose pose;
  const bool sitting = seat >= 0;
  const bool shifted = options_.world == SynthWorld::kShifted;
  // Where the sitter sits, above the seat's bottom; and the pelvis above the seat.
  double seat_surface = 0, pelvis_above_seat = kSeatDropM;
  if (!shifted) {
    pose.joint_local = local_pose(act, rng_);
    // The model's own stature (the prior table's), as this world's sizes are its own.
    pose.scale = priors.stature_ratio * (1.0 + 0.05 * clipped_normal(rng_));
    if (sitting) seat_surface = seat_height(scene_.objects[seat]);
  } else {
    // The shifted world's people (world.h): a stature of their own, the seat's real
    // height, and a posture from joint angles that fits both.
    pose.scale = draw_stature_m(rng_) / kReferenceStatureM;
    PostureContext context;
    context.scale = pose.scale;
    if (sitting) {
      const SceneObject& s = scene_.objects[seat];
      seat_surface = draw_shifted_seat_height(s.label, s.box3d->size.z(), rng_);
      pelvis_above_seat = kSeatDropM * pose.scale * (1.0 + 0.1 * clipped_normal(rng_));
      context.pelvis_above_floor_m = s.box3d->bottom_z() - floor_ + seat_surface + pelvis_above_seat;
      if (table >= 0)
        context.table_above_pelvis_m = scene_.objects[table].box3d->top_z() - floor_ - context.pelvis_above_floor_m;
    }
    pose.joint_local = shifted_posture(act.body, act.hands, context, rng_);
  }

  // Targets in the person frame for the furniture interactions.
  Vec3 sit_target = Vec3::Zero(), at_target = Vec3::Zero();
  double base_yaw = 0;
  Vec3 base_pelvis = Vec3::Zero();
  Vec3 seat_place = Vec3::Zero();  // the seat's front, at the place sat on
  if (sitting) {
    const YawBox& s = *scene_.objects[seat].box3d;
    const std::string& l = scene_.objects[seat].label;
    // On a seat of several places (a sofa, a bench) the sitter takes any of them, as on
    // i3DB's couches, where people sat 0.4-0.9 m from the middle (docs/priors.md); at a
    // table, the place in front of it.
    Vec3 axis;
    const double reach = HoiPrior::seat_reach(s, &axis);
    if (table >= 0) seat_place = HoiPrior::seat_place_toward(s, s.center, scene_.objects[table].box3d->center);
    else seat_place = s.center + (reach > 0 ? rng_.uniform(-reach, reach) : 0.0) * axis;
    base_yaw = s.yaw + ((l == "chair" || l == "stool") ? 0.0 : M_PI / 2);
    if (table >= 0) {
      // Face the table: the chair's yaw already does, up to its placement noise.
      const YawBox& t = *scene_.objects[table].box3d;
      const Vec3 d = t.center - seat_place;
      base_yaw = std::atan2(d.y(), d.x());
      at_target = draw_offset(priors[kSitAt], options_.hoi_spread, rng_);
      if (shifted) at_target.x() = draw_shifted_table_gap_m(rng_);
    }
    base_yaw += 0.05 * clipped_normal(rng_);
    // The sit prior measures to the front of the seat (HoiPrior::Anchor::kSeatFront).
    seat_place = HoiPrior::seat_front(s, seat_place, base_yaw);
    sit_target = draw_offset(priors[kSit], options_.hoi_spread, rng_);
    if (shifted) sit_target.x() = draw_shifted_seat_depth_m(rng_);
    base_pelvis = seat_place - rotate_z(sit_target, base_yaw);
    // Default world: unscaled offsets, as a document keeps world joints only and reads
    // back with scale 1, so the seat drop and ankle height are what the scale-1 reading of
    // the truth sees. The shifted world's drop grows with the body (and varies).
    base_pelvis.z() = s.bottom_z() + seat_surface + pelvis_above_seat;
  }

  // The grid search: collisions with everything the person does not interact with, the
  // room, and the deviation from the interaction targets (Mahalanobis, in nats).
  auto hoi_cost = [&](const HumanPose& p) {
    double c = 0;
    if (seat >= 0) {
      const Vec3 d = person_offset(p, kPelvis, -1, seat_place) - sit_target;
      c += 0.5 * d.dot(priors[kSit].information * d);
    }
    if (table >= 0) {
      const Vec3 anchor = priors[kSitAt].anchor_for(*scene_.objects[table].box3d, 1.0, p.joints_in_world(), p.yaw);
      const Vec3 d = person_offset(p, kPelvis, -1, anchor) - at_target;
      c += 0.5 * d.dot(priors[kSitAt].information * d);
    }
    return c;
  };
  auto phy_cost = [&](const HumanPose& p) {
    const HumanGeometry g = HumanGeometry::from_pose(p);
    double v = 0;
    for (const YawBox& part : g.parts) {
      v += volume_outside(part, room_);
      for (int i = 0; i < static_cast<int>(scene_.objects.size()); ++i) {
        if (i == seat || i == table || removed_[i]) continue;
        YawBox grown = *scene_.objects[i].box3d;
        grown.size += Vec3(0.1, 0.1, 0);  // keep a hand's breadth from furniture
        v += intersection_volume(part, grown);
      }
      for (const SceneHuman& other : scene_.humans)
        for (const YawBox& q : HumanGeometry::from_pose(*other.pose).parts) v += intersection_volume(part, q);
    }
    return v;
  };
  auto in_view = [&](const HumanPose& p) {  // 14 of 17 joints in the image, none behind
    int inside = 0;
    for (const Vec3& j : p.joints_in_world()) {
      Vec2 uv;
      if (scene_.camera.to_cam(j).z() < 0.8) return false;
      if (scene_.camera.project(j, &uv) && uv.x() >= 0 && uv.y() >= 0 && uv.x() < scene_.image->width &&
          uv.y() < scene_.image->height)
        ++inside;
    }
    return inside >= 14;
  };
  HumanPose best = pose;
  double best_cost = INFINITY, best_phy = INFINITY;
  auto consider = [&](const HumanPose& p) {
    const double phy = phy_cost(p);
    const double cost = 1000.0 * phy + hoi_cost(p);
    if (cost < best_cost) {
      best_cost = cost;
      best_phy = phy;
      best = p;
    }
  };
  if (sitting) {
    for (double dx = -0.06; dx <= 0.06 + 1e-9; dx += 0.03)
      for (double dy = -0.06; dy <= 0.06 + 1e-9; dy += 0.03)
        for (double dyaw : {0.0, -0.1, 0.1}) {
          HumanPose p = pose;
          p.pelvis_in_world = base_pelvis + Vec3(dx, dy, 0);
          p.yaw = base_yaw + dyaw;
          consider(p);
        }
    if (!in_view(best)) return false;
  } else {
    // Standing: E_hoi has no furniture term, so any free floor spot is a minimiser.
    double lowest = 0;
    for (int j : {kLeftAnkle, kRightAnkle}) lowest = std::min(lowest, pose.joint_local[j].z());
    for (int t = 0; t < 20 && best_phy > 0; ++t) {
      Vec3 p;
      if (!sample_floor_point(&p, 0.3)) continue;
      HumanPose q = pose;
      q.pelvis_in_world = Vec3(p.x(), p.y(), floor_ + kAnkleHeightM - q.scale * lowest);
      q.yaw = rng_.uniform(-M_PI, M_PI);
      if (!in_view(q)) continue;
      best_cost = INFINITY;
      consider(q);
    }
  }
  if (best_phy > 1e-3) return false;  // wedged between furniture

  SceneHuman h;
  h.id = "h" + std::to_string(number + 1);
  h.pose = best;
  static const char* kBodyLabel[] = {"sit", "sit", "stand", "walk", "bend"};
  h.actions[kBodyLabel[static_cast<int>(act.body)]] = 1.0;
  if (act.body == Body::kSitAt) h.actions["sit_at"] = 1.0;
  if (act.hands != kNoHands) h.actions[std::string(action_name(act.hands))] = 1.0;
  scene_.support.push_back({h.id, sitting ? scene_.objects[seat].id : "floor"});
  if (sitting) {
    seat_taken[seat] = true;
    scene_.hoi.push_back({h.id, "sit", scene_.objects[seat].id});
  }
  if (table >= 0) scene_.hoi.push_back({h.id, "sit_at", scene_.objects[table].id});
  if (act.hands == kNoHands) {
    scene_.humans.push_back(h);
    return true;
  }

  // The hand object, added: held in the hands, or a laptop on the table in front.
  const std::string label = hand_object(act.hands, rng_);
  const auto [ka, kb] = hand_keys(act.hands);
  const Joints3 joints = best.joints_in_world();
  const Vec3 key = kb < 0 ? joints[ka] : 0.5 * (joints[ka] + joints[kb]);
  YawBox box;
  box.size = sample_size(label);
  box.yaw = best.yaw + M_PI / 2 + 0.15 * clipped_normal(rng_);
  std::vector<int> ignore = {seat, table};
  for (int t = 0; t < 10; ++t) {
    box.center = key + rotate_z(draw_offset(priors[act.hands], options_.hoi_spread, rng_), best.yaw);
    if (act.hands == kUseLaptop) {
      const YawBox& top = *scene_.objects[table].box3d;
      box.center.z() = top.top_z() + 0.5 * box.size.z();
      // Onto the table top by the least shift (a person reaching a little further).
      box = shifted_onto(box, top);
    }
    if (!collides(box, 0.0, ignore) || act.hands == kUseLaptop) break;
  }
  if (act.hands == kUseLaptop) {
    // What lay where the laptop goes is cleared away (the person uses this laptop).
    for (int i = 0; i < static_cast<int>(scene_.objects.size()); ++i) {
      if (i == table || i == seat || removed_[i]) continue;
      if (intersection_volume(box, *scene_.objects[i].box3d) > 1e-9) {
        const bool on_table = std::any_of(scene_.support.begin(), scene_.support.end(), [&](const SupportRelation& r) {
          return r.child == scene_.objects[i].id && r.parent == scene_.objects[table].id;
        });
        if (on_table) removed_[i] = true;
      }
    }
  }
  scene_.humans.push_back(h);
  const int obj = add_object(label, box, act.hands == kUseLaptop ? scene_.objects[table].id : "");
  removed_.resize(scene_.objects.size(), false);
  scene_.hoi.push_back({h.id, std::string(action_name(act.hands)), scene_.objects[obj].id});
  return true;
}

}  // namespace holistic::synth_detail
