// Interaction priors (paper eq. 4-5): per action, a 3D Gaussian over the offset from the
// person's key joint to the object's centre (sit: to its seat, see Anchor), expressed in
// the person's own frame (+x forward, +y left, +z up; metres), so it does not change when
// the person turns.
// Shipped as data/hoi_priors.json (compiled in); `holistic learn` can refit it.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "geometry/box.h"
#include "geometry/types.h"
#include "scene/actions.h"
#include "scene/skeleton.h"

namespace holistic {

struct HoiPrior {
  Action action = kSit;
  std::vector<int> key_joints;  // H36M joint indices
  bool nearest = false;         // true: the nearest key joint counts; false: their mean
  Vec3 mean_m = Vec3::Zero();   // offset object anchor - key point, person frame
  // The object's point the offset measures to ("anchor" in the JSON). kCenter: the box
  // centre. kSeat: where one sits, the centre raised or lowered to the seat surface
  // (bottom + ObjectObservation::seat_height_fraction x height), so that one offset fits
  // chairs, stools, benches and beds alike: a sitter's pelvis is a fixed 0.1 m above the
  // seat, while the box centre lies anywhere from 0.1 m (a chair, whose box holds the
  // backrest) to 0.5 m (a bar stool) below it. kSeatFront ("seat_front"): that seat
  // point moved to the middle of the box's side the sitter faces (see seat_front): a
  // sitter's knees are at a seat's front, so the pelvis sits about a thigh behind it,
  // whatever the box holds behind the sitter (a backrest, cushions: i3DB's couch sitters
  // sit 0.18-0.29 m ahead of its centre, its armchair sitter 0.09 m behind).
  // kTableEdge ("table_edge"): the middle of the table top's edge nearest the person (see
  // table_edge), moved along that edge to the place sat at: one sits at a desk, a dining
  // table or a counter with the belly a hand from its edge and the top at elbow height,
  // however deep the table, where its centre lies 0.3 m further for every 0.6 m of depth.
  enum class Anchor { kCenter, kSeat, kSeatFront, kTableEdge };
  Anchor anchor = Anchor::kCenter;
  Mat3 cov_m2 = Mat3::Identity() * 0.01;
  std::vector<std::string> categories;  // object categories the action pairs with

  // Derived from cov_m2 by finalize().
  Mat3 information = Mat3::Identity() * 100.0;
  double log_normalizer = 0.0;  // log((2 pi)^3 det cov) / 2
  void finalize();

  // The anchor point of a box (world frame, metres) before any person is considered:
  // the centre (kCenter, kTableEdge) or the seat's middle (the seat anchors);
  // seat_height_fraction as in ObjectObservation.
  Vec3 anchor_of(const YawBox& box, double seat_height_fraction) const {
    if (anchor == Anchor::kCenter || anchor == Anchor::kTableEdge) return box.center;
    return Vec3(box.center.x(), box.center.y(), box.bottom_z() + seat_height_fraction * box.size.z());
  }
  // The anchor point for one person (world frame, metres): for kSeat, anchor_of's point
  // moved along the seat's long axis, within seat_reach of its middle, to where this
  // person's energy is least (a sofa seats three, a bench a row: a sitter at one end is
  // not pulled to the middle, nor the sofa to the sitter); for kSeatFront the same from
  // seat_front's point; for kTableEdge, table_edge's point moved along that edge within
  // its reach. These priors take the mean of their key joints. For kCenter, the box
  // centre.
  Vec3 anchor_for(const YawBox& box, double seat_height_fraction, const Joints3& joints_in_world,
                  double person_yaw) const;
  // The seat's long horizontal axis (world frame, unit) and how far along it from the
  // middle one may sit: half the length less kSeatHalfWidthM on a seat of two places or
  // more (at least 4 kSeatHalfWidthM long), 0 on a seat of one.
  static double seat_reach(const YawBox& box, Vec3* axis_in_world);
  // The place on the seat nearest to `point` (world frame): `middle` (the seat's middle,
  // at whatever height the caller takes) moved along the long axis toward it, within
  // seat_reach.
  static Vec3 seat_place_toward(const YawBox& box, const Vec3& middle, const Vec3& point);
  // The middle of the side of `box` that a person facing `person_yaw` (world, rad) faces,
  // at the height of `middle` (a point on the box's vertical axis, world frame): on a seat
  // of several places (seat_reach > 0) the long side nearer the facing, since one sits
  // across a sofa; on a seat of one place, of the four sides the one whose outward normal
  // is nearest the facing.
  static Vec3 seat_front(const YawBox& box, const Vec3& middle, double person_yaw);
  // The middle of the edge of `box`'s top (world frame) nearest a person facing
  // `person_yaw` toward it: of the four sides, the one whose outward normal is most
  // opposed to the facing. *along: that edge's direction (unit); *reach: how far along it
  // from its middle one may sit, half its length less kSeatHalfWidthM (at least 0).
  static Vec3 table_edge(const YawBox& box, double person_yaw, Vec3* along, double* reach);
  // Half the width of one place on a seat (m): a sofa cushion is 0.5-0.65 m wide.
  static constexpr double kSeatHalfWidthM = 0.3;
  // `box` moved so that its anchor point for this person (anchor_for) is `anchor_point`
  // (world frame): how a box made top-down is put where the prior wants it.
  YawBox placed_at_anchor(YawBox box, const Vec3& anchor_point, double seat_height_fraction,
                          const Joints3& joints_in_world, double person_yaw) const;

  // -log N(offset; mean, cov) for an offset in the person frame.
  double energy(const Vec3& offset_in_person) const;
  // The interaction energy K of a person (world joints, yaw) with an object's anchor point.
  double energy(const Joints3& joints_in_world, double person_yaw,
                const Vec3& object_anchor_in_world) const;
  // The anchor point (world frame) that minimises the energy: the mean offset placed in
  // the world; placed_at_anchor puts a box there.
  Vec3 best_anchor(const Joints3& joints_in_world, double person_yaw) const;
};

class HoiPriors {
 public:
  static const HoiPriors& builtin();
  // Throws std::runtime_error naming the JSON path on malformed text.
  static HoiPriors from_json_text(std::string_view text);
  // The same from a parsed document.
  static HoiPriors from_json(const nlohmann::json& doc);
  std::string to_json_text() const;

  bool has(Action a) const { return present_[a]; }
  const HoiPrior& operator[](Action a) const { return priors_[a]; }
  HoiPrior& mutable_prior(Action a) { present_[a] = true; return priors_[a]; }
  std::string provenance;
  // The people's size: the mean of the stature prior (energy/prior.h) and of the
  // stature init assumes, as a person's leg and trunk length (scene/skeleton.h) over the
  // pose library template's (kReferenceLegAndTrunkM). The table's "stature" entry
  // ("leg_and_trunk_ratio"), measured on real skeletons by `holistic train priors`; 1
  // (the template's size) for a table without one.
  double stature_ratio = 1.0;

 private:
  std::array<HoiPrior, kNumInteractions> priors_{};
  std::array<bool, kNumInteractions> present_{};
};

}  // namespace holistic
